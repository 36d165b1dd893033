reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: torque_pinion_Nm, values: [50.0, 50.0000000000001], cases: [soft]}
