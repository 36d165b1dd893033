reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
dynamics: {support_stiffness_N_per_m: .nan}
