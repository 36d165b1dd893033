reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
stiffness: {model: fe}
coating: {thickness_um: 2.0}
