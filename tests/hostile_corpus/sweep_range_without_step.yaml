reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: mesh_frequency_Hz, cases: [soft], start: 500.0, stop: 900.0}
