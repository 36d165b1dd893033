reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
stiffness: {fe: {contact_size_um: .inf}}
