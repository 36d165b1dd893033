reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
stiffness: {model: fe, fe: {max_elements: 1000}}
