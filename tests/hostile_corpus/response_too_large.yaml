reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
solver: {span_mesh_periods: 10000000}
