reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
solver: {samples_per_mesh_period: 1e400}
