reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: colour, values: [1.0], cases: [soft]}
