reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  thick: {coating: {thickness_um: 600.0}}
