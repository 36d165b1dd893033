reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
  x: {gear_pair: {shift_pinion: -1.0}}
