reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: mesh_frequency_Hz, start: 100.0, step: 0.01, stop: 40000.0, cases: [soft]}
