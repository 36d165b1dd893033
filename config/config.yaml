# coatgear configuration: the paper's parameters once (Xiao et al., Coatings 2020,
# Tables 1-3), then the coating cases. Every key is documented in config/README.md.
gear_pair:            # Table 1: FZG type A test gears
  z_pinion: 16
  z_gear: 24
  module_mm: 4.5
  pressure_angle_deg: 20.0
  shift_pinion: 0.853
  shift_gear: -0.5
  centre_distance_mm: 91.5
  tip_diameter_pinion_mm: 88.77
  tip_diameter_gear_mm: 112.50
  face_width_mm: 20.0
  bore_diameter_pinion_mm: 45.0
  bore_diameter_gear_mm: 65.0

substrate:            # Table 2: 20CrMnTi
  E_GPa: 210.0
  poisson: 0.3

coating:              # Table 2: DLC, 55 um (section 3)
  thickness_um: 55.0
  E_GPa: 210.0
  poisson: 0.3

operating:            # Table 3
  speed_pinion_rad_per_s: 157.07963267948966   # 50 pi
  torque_pinion_Nm: 60.0
  torque_gear_Nm: 90.0

dynamics:             # Table 3
  support_stiffness_N_per_m: 6.56e+7
  support_damping_N_s_per_m: 1.8e+5
  ste_amplitude_um: 10.0
  backlash_total_um: 20.0
  damping_ratio: 0.07
  friction_coefficient: 0.067

solver:
  rtol: 1.0e-6
  span_mesh_periods: null      # the paper's 100 pi / omega_p = 800 mesh periods
  samples_per_mesh_period: 256

analysis:
  transient_fraction: 0.5

reference_case: uncoated

cases:
  soft:
    label: "E_c = 105 GPa"
    coating: {E_GPa: 105.0}
  uncoated:
    label: "E_c = E_s = 210 GPa"
    coating: {E_GPa: 210.0}
  stiff:
    label: "E_c = 420 GPa"
    coating: {E_GPa: 420.0}
  # Beyond the paper: the same pair as manufactured, with 0.2 mm tip roundings and 10 um of linear tip
  # relief over the last 3 mm of the path on both gears, and each tooth pair's own contact, separation and
  # friction (the per-pair mesh force, docs/model.md section 7): the excitation comes from the geometry.
  modified_soft:
    label: "modified, E_c = 105 GPa"
    coating: {E_GPa: 105.0}
    gear_pair: &modified_pair
      modifications:
        pinion: &modified_flank
          tip_rounding_radius_mm: 0.2
          tip_relief: {amount_um: 10.0, shape: linear, start: {length_mm: 3.0}}
        gear: *modified_flank
    dynamics: &per_pair {mesh_model: per_pair}
  modified_uncoated:
    label: "modified, E_c = E_s = 210 GPa"
    coating: {E_GPa: 210.0}
    gear_pair: *modified_pair
    dynamics: *per_pair
  modified_stiff:
    label: "modified, E_c = 420 GPa"
    coating: {E_GPa: 420.0}
    gear_pair: *modified_pair
    dynamics: *per_pair
  # A case of your own names only what differs from the parameters above, e.g. a 650 GPa
  # coating 30 um thick (uncomment, then `coatgear run hard_thin`):
  # hard_thin:
  #   label: "E_c = 650 GPa, 30 um"
  #   coating: {E_GPa: 650.0, thickness_um: 30.0}

# Beyond the paper (small enough for `snakemake -j2 all`; see config/README.md).
sweeps:
  speed:              # mesh-frequency sweep up and down: resonances, contact loss, jumps
    parameter: mesh_frequency_Hz
    start: 500.0
    step: 250.0
    stop: 10000.0
    cases: [uncoated, stiff]
    continuation: true
    lyapunov: true
    span_mesh_periods: 200
    transient_mesh_periods: 120
    batch_size: 40            # one job per branch (case x direction)
  coating_map:        # design map: coating modulus x mesh frequency (210 GPa = uncoated is on the grid)
    parameter: coating_E_GPa
    start: 100.0
    step: 110.0
    stop: 650.0
    parameter_y: mesh_frequency_Hz  # even, 0.4 kHz steps: the jump region 3.75-5.5 kHz gets five rows
    start_y: 400.0
    step_y: 400.0
    stop_y: 8000.0
    cases: [uncoated]
    batch_size: 60

# Full-size sweeps: `snakemake -j2 sweeps_full` (not part of `all`).
sweeps_full:
  speed_full:         # 1,000 points, 200 Hz - 10.19 kHz
    parameter: mesh_frequency_Hz
    start: 200.0
    step: 10.0
    stop: 10190.0
    cases: [uncoated]
    continuation: false
    span_mesh_periods: 200
    transient_mesh_periods: 120
    batch_size: 50
  speed_full_continuation:
    parameter: mesh_frequency_Hz
    start: 2000.0
    step: 20.0
    stop: 9980.0
    cases: [uncoated]
    continuation: true
    lyapunov: true
    batch_size: 50
  coating_map_full:
    parameter: coating_E_GPa
    start: 50.0
    step: 20.0
    stop: 650.0
    parameter_y: mesh_frequency_Hz
    start_y: 250.0
    step_y: 250.0
    stop_y: 9000.0
    cases: [uncoated]
    batch_size: 60
  thickness_map_full:
    parameter: coating_thickness_um
    start: 5.0
    step: 5.0
    stop: 150.0
    parameter_y: coating_E_GPa
    start_y: 60.0
    step_y: 30.0
    stop_y: 660.0
    cases: [uncoated]
    batch_size: 60
  torque:             # pinion torque at the paper's speed (400 Hz): the coating stresses and the vibration against load
    parameter: torque_pinion_Nm
    values: [20.0, 40.0, 60.0, 90.0, 120.0, 160.0, 200.0]  # 60: the paper's
    cases: [uncoated, stiff]
    batch_size: 7             # one job per case
  friction:           # friction level at the paper's operating point (400 Hz, 60 N m): modulus or friction?
    parameter: friction_coefficient
    values: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.067, 0.07, 0.08, 0.09, 0.10]  # 0.067: the paper's
    cases: [uncoated, stiff]
    samples_per_mesh_period: 256  # the friction power is a sample mean, first order in the spacing
    batch_size: 11            # one job per case
  friction_lubricated:  # the coating's own friction under a lubricated model at the same point: modulus or friction?
    parameter: friction_coating_factor  # mu of the coated pair / mu of steel under the same oil (coated points only)
    values: [0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    cases: [uncoated, stiff]
    friction:                 # Xu et al. 2007, the oil and flanks of config/examples/dlc_friction.yaml
      model: xu2007
      lubricant: {viscosity_mPa_s: 23.2}  # mineral ISO VG 100 at 70 C
      roughness_um: 0.4                   # ground flanks, RMS
    samples_per_mesh_period: 256
    batch_size: 7             # one job per case
  # Periodic orbits by pseudo-arclength continuation (docs/orbits.md): stable and unstable
  # branches, Floquet multipliers, located folds, period doublings and grazings.
  speed_continuation:       # about 4 s per case; the brute-force `speed` sweep overlaid
    method: continuation
    parameter: mesh_frequency_Hz
    start: 500.0
    stop: 10000.0
    cases: [uncoated, stiff, soft]
    compare_with: speed
  coating_bifurcation_map:  # one continuation per coating modulus: where the folds and PDs move with E_c
    method: continuation
    parameter: mesh_frequency_Hz
    start: 500.0
    stop: 10000.0
    cases: [uncoated]
    coating_E_GPa_values: [45.0, 75.0, 105.0, 160.0, 210.0, 260.0, 315.0, 420.0, 525.0, 650.0]
