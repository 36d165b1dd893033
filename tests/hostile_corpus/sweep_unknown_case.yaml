reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: mesh_frequency_Hz, values: [1000.0], cases: [nosuch]}
