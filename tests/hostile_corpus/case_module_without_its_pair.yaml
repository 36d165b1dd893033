reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  small: {gear_pair: {module_mm: 1.0}}
