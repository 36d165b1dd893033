gear_pair: {module_mm: 1.0, centre_distance_mm: 20.3333, tip_diameter_pinion_mm: 19.7267, tip_diameter_gear_mm: 25.0, face_width_mm: 4.4444, bore_diameter_pinion_mm: 10.0, bore_diameter_gear_mm: 14.4444}
reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
sweeps:
  s: {parameter: coating_thickness_um, values: [50.0, 100.0, 150.0], cases: [soft]}
