reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {method: continuation, parameter: torque_pinion_Nm, start: 50.0, stop: 9000.0, cases: [soft]}
