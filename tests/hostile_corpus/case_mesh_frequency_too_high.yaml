reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  fast: {operating: {mesh_frequency_Hz: 60000.0}}
