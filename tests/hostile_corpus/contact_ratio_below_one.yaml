reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
gear_pair: {tip_diameter_pinion_mm: 86.0, tip_diameter_gear_mm: 108.0}
