reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: coating_E_GPa, start: 105.0, step: 50.0, stop: 405.0, parameter_y: mesh_frequency_Hz, values_y: [1000.0, 2000.0], cases: [soft]}
