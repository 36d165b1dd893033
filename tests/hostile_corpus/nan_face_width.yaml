reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
gear_pair: {face_width_mm: .nan}
