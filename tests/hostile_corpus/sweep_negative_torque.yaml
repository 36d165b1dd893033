reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: torque_pinion_Nm, values: [-60.0, 60.0], cases: [soft]}
