reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  coating_map: {parameter: coating_E_GPa, values: [105.0, 210.0, -100.0], cases: [soft]}
