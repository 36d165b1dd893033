reference_case: 1
cases:
  soft: {}
