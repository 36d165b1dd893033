reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: coating_E_GPa, start: 100.0, step: 1000.0, stop: 3100.0, cases: [soft]}
