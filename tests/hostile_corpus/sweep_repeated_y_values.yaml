reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: coating_E_GPa, values: [105.0, 210.0], parameter_y: mesh_frequency_Hz, values_y: [1000.0, 2000.0, 1000.0], cases: [soft]}
