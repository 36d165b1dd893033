reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
analysis: {transient_fraction: 0.99}
solver: {span_mesh_periods: 4}
