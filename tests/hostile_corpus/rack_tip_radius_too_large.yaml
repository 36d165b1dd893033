reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
gear_pair: {rack_tip_radius_coeff: 5.0}
