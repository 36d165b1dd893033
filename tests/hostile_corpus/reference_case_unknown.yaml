reference_case: nosuch
cases:
  soft: {}
