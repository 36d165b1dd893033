reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: mesh_frequency_Hz, start: 5.0, step: 5.0, stop: 100.0, cases: [soft]}
