reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps_full:
  f: {parameter: mesh_frequency_Hz, values: [.nan], cases: [soft]}
