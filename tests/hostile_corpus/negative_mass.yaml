reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
dynamics: {mass_gear_kg: -1.0}
