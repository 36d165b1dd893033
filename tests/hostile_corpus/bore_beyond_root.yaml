reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
gear_pair: {bore_diameter_pinion_mm: 80.0}
