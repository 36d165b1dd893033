reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  fe: {stiffness: {model: fe}, coating: {E_GPa: 420.0, thickness_um: 2.0}}
