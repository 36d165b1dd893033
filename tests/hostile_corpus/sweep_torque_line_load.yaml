reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: torque_pinion_Nm, start: 1000.0, step: 1000.0, stop: 6000.0, cases: [soft]}
