reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: mesh_frequency_Hz, start: 2000.0, step: 100.0, stop: 1000.0, cases: [soft]}
