reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: coating_E_GPa, values: [105.0, .nan, 420.0], cases: [soft]}
