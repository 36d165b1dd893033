reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  'soft copy': {}
