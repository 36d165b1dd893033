reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
operating: {speed_pinion_rpm: 1500.0, mesh_frequency_Hz: 400.0}
