reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: torque_pinion_Nm, start: 50.0, step: 1.0e-13, stop: 50.0000000001, cases: [soft]}
