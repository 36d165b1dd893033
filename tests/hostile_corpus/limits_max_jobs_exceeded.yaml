reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
limits: {max_jobs: 3}
