reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: coating_thickness_um, start: -10.0, step: 10.0, stop: 50.0, cases: [soft]}
