reference_case: [soft]
cases:
  soft: {}
