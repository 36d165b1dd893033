reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  fe: {stiffness_table: {path: t.csv, theta_column: theta_p_deg, k_column: k_mesh_N_per_mm, scale: .nan}}
