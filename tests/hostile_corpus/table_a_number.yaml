reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  fe: {stiffness_table: 5}
