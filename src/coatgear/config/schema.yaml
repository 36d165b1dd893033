$schema: "https://json-schema.org/draft/2020-12/schema"
title: coatgear configuration
description: >
  Base parameters (paper Tables 1-3) and the coating cases. A case overrides only
  the sections it names; every value is validated after the merge. Engineering
  units are stated in each key's name (mm, um, GPa).
type: object
additionalProperties: false
properties:
  gear_pair:
    type: object
    description: Spur gear pair geometry (paper Table 1; FZG type A).
    additionalProperties: false
    default: {}
    properties:
      z_pinion: {type: integer, minimum: 6, maximum: 400, default: 16, description: pinion tooth number}
      z_gear: {type: integer, minimum: 6, maximum: 400, default: 24, description: gear tooth number}
      module_mm: {type: number, exclusiveMinimum: 0, maximum: 100, default: 4.5, description: "normal module, mm"}
      pressure_angle_deg: {type: number, minimum: 10, maximum: 35, default: 20.0, description: "reference pressure angle, deg"}
      shift_pinion: {type: number, minimum: -2, maximum: 2, default: 0.853, description: profile-shift coefficient of the pinion}
      shift_gear: {type: number, minimum: -2, maximum: 2, default: -0.5, description: profile-shift coefficient of the gear}
      centre_distance_mm: {type: number, exclusiveMinimum: 0, default: 91.5, description: "working centre distance, mm"}
      tip_diameter_pinion_mm: {type: number, exclusiveMinimum: 0, default: 88.77, description: "pinion tip diameter, mm"}
      tip_diameter_gear_mm: {type: number, exclusiveMinimum: 0, default: 112.5, description: "gear tip diameter, mm"}
      face_width_mm: {type: number, exclusiveMinimum: 0, default: 20.0, description: "face width, mm; at most 30 module_mm (b/m <= 30): the model takes the load as spread evenly across the face, which a spur gear's face carries only up to some 10-20 modules (ISO 6336 face load factors grow beyond); 30 leaves room for unusual pairs and refuses a typo such as 20000"}
      bore_diameter_pinion_mm: {type: number, exclusiveMinimum: 0, default: 45.0, description: "pinion bore, mm (paper section 3)"}
      bore_diameter_gear_mm: {type: number, exclusiveMinimum: 0, default: 65.0, description: "gear bore, mm"}
      rack_addendum_coeff: {type: number, exclusiveMinimum: 0, default: 1.0, description: "basic rack h_aP/m (ISO 53 A)"}
      rack_dedendum_coeff: {type: number, exclusiveMinimum: 0, default: 1.25, description: "basic rack h_fP/m"}
      rack_tip_radius_coeff: {type: number, minimum: 0, default: 0.38, description: "basic rack tip radius rho_fP/m"}
      modifications:
        type: object
        description: "Tooth tip edges and profile modifications of each gear's loaded flank (docs/modifications.md). Absent (the default) = the paper's sharp, unmodified teeth. They enter the loaded tooth contact analysis (coatgear.stiffness.ltca), the FE stiffness table (stiffness.model fe) and, with dynamics.mesh_model per_pair, the dynamics (each pair's no-load separation); they are checked at plan time. The built-in stiffness table is still that of the sharp pair."
        additionalProperties: false
        properties:
          pinion: &flank_modifications
            type: object
            description: "One gear's modifications; every item optional. A tip rounding and a tip chamfer exclude each other."
            additionalProperties: false
            not: {required: [tip_rounding_radius_mm, tip_chamfer]}
            properties:
              tip_rounding_radius_mm: {type: number, exclusiveMinimum: 0, description: "tip edge rounding radius, mm, tangent to the involute and the tip circle; its start diameter becomes the end of the involute"}
              tip_chamfer:
                type: object
                description: "tip edge chamfer: a straight cut from `start` to the tip circle at `angle_deg` (both required)"
                additionalProperties: false
                properties:
                  start: &profile_start
                    type: object
                    description: "where a relief or chamfer starts: exactly one of roll_angle_deg, diameter_mm, length_mm (along the path of contact, from the end of the involute for a tip relief or chamfer, from the start of the active profile for a root relief)"
                    additionalProperties: false
                    maxProperties: 1
                    properties:
                      roll_angle_deg: {type: number, exclusiveMinimum: 0}
                      diameter_mm: {type: number, exclusiveMinimum: 0}
                      length_mm: {type: number, exclusiveMinimum: 0}
                  angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, description: "angle between the chamfer and the involute's tangent at its start, deg"}
              tip_relief: &profile_relief
                type: object
                description: "tip or root relief (ISO 21771): amount at the end of the involute (tip) or at the start of the active profile (root), zero at `start`; linear or parabolic in roll length; amount_um, start and shape are required"
                additionalProperties: false
                properties:
                  amount_um: {type: number, minimum: 0, description: "relief amount, um, normal to the involute"}
                  start: *profile_start
                  shape: {enum: [linear, parabolic], description: "linear or parabolic (slope-continuous at the start) in roll length"}
              root_relief: *profile_relief
              deviation:
                type: object
                description: "measured profile deviation, um (+ = material removed), at roll angles (deg) or diameters (mm): give deviation_um and one of roll_angle_deg, diameter_mm; it must cover the active flank"
                additionalProperties: false
                maxProperties: 2
                properties:
                  roll_angle_deg: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2}
                  diameter_mm: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2}
                  deviation_um: {type: array, items: {type: number}, minItems: 2}
          gear: *flank_modifications
  substrate:
    type: object
    description: Gear steel (paper Table 2, 20CrMnTi).
    additionalProperties: false
    default: {}
    properties:
      E_GPa: {type: number, exclusiveMinimum: 0, maximum: 2000, default: 210.0, description: "Young's modulus, GPa"}
      poisson: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.3, description: Poisson's ratio}
  coating:
    type: object
    description: Surface coating on the flanks of both gears (DLC, paper Table 2). E_GPa equal to the substrate's is the uncoated pair.
    additionalProperties: false
    default: {}
    properties:
      thickness_um: {type: number, minimum: 0, maximum: 500, default: 55.0, description: "coating thickness, um; at most 5 % of the thinner tooth's thickness at the root circle (checked at plan time for every case and sweep point; 579 um on the paper's pair, 129 um at module 1 mm): the stiffness model carries the layer as a thin skin on both flanks of a substrate core, and its contact as a layer on a half-plane of substrate (docs/stiffness.md, section 3), which FE confirms up to 150 um here, 1.3 % of the root thickness; at 5 % the layers of the two flanks take a tenth of the root section already"}
      E_GPa: {type: number, exclusiveMinimum: 0, maximum: 2000, default: 210.0, description: "coating Young's modulus, GPa"}
      poisson: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.3, description: coating Poisson's ratio}
      strength:
        type: object
        description: "Optional strengths of the coating, MPa, with no default: where given, the report and the stress tables show a safety factor (strength over peak stress, static and dynamic) per case and speed-sweep point. Literature ranges for DLC are in docs/stresses.md; measure your own. Not on a case whose stiffness comes from an ingested table (it has no stress model)."
        additionalProperties: false
        minProperties: 1
        properties:
          interface_shear_MPa: {type: number, exclusiveMinimum: 0, maximum: 100000, description: "interface shear strength of the bond, MPa (compared with the peak interface |tau_xz|)"}
          layer_von_mises_MPa: {type: number, exclusiveMinimum: 0, maximum: 100000, description: "strength of the layer as a von Mises stress, MPa (compared with the peak von Mises in the layer)"}
  stiffness:
    type: object
    description: Settings of the built-in stiffness model.
    additionalProperties: false
    default: {}
    properties:
      model: {enum: [builtin, fe], default: builtin, description: "builtin: the analytical potential-energy model; fe: the 2-D finite-element model (docs/fe.md; about 20 s per table)"}
      n_phase: {type: integer, minimum: 200, maximum: 20000, default: 360, description: mesh phases per mesh period (built-in model and ingested tables)}
      plane: {enum: [strain, stress], default: strain, description: plane strain or plane stress for the tooth slices}
      foundation: {enum: [ring, sainsot], default: ring, description: "fillet-foundation (gear body) term of the built-in model: ring, the exact solution of the body as an elastic ring clamped on the bore (docs/stiffness.md, section 2.1); sainsot, the polynomial fit of Sainsot et al. 2004 (the built-in model before version 3, 8-14 % softer per pair than FE here)"}
      body_coupling: {type: boolean, default: true, description: "built-in model: a pair's root also deflects under its neighbour's load, through the ring (docs/stiffness.md, section 2.1); false = independent pairs"}
      fe:
        type: object
        description: Settings of the FE model (stiffness.model = fe).
        additionalProperties: false
        default: {}
        properties:
          n_positions: {type: integer, minimum: 8, maximum: 400, default: 40, description: mesh positions per mesh period (the paper used 20)}
          element_order: {enum: [1, 2], default: 2, description: polynomial order of the displacement}
          teeth_per_gear: {type: integer, minimum: 3, maximum: 9, default: 4, description: modelled teeth per gear on the full 360 degree rim}
          contact_size_um: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 12.0, description: "element size on the active flank band, um"}
          elements_through_layer: {type: integer, minimum: 1, maximum: 20, default: 3, description: elements through the coating under the contact band}
          max_elements: {type: integer, minimum: 1000, default: 400000, description: refuse a band mesh larger than this}
  stiffness_table:
    description: "Bring your own stiffness table instead of the built-in model (see docs/ingest.md); null = built-in."
    oneOf:
      - type: "null"
      - type: object
        required: [path]
    default: null
  operating:
    type: object
    description: "Operating point (paper Table 3). Give the pinion speed once, in one unit: `speed_pinion_rad_per_s`, `speed_pinion_rpm` or `mesh_frequency_Hz` (f_m = z_p n_p/60); with none, the paper's 50 pi rad/s = 1500 rpm (a 400 Hz mesh frequency for z_p = 16). A case that gives a speed replaces the base's, whatever its unit. Every unit is resolved to rad/s before the content key is computed, so `speed_pinion_rpm: 1500`, `speed_pinion_rad_per_s: 157.07963267948966` and `mesh_frequency_Hz: 400` share one result. `torque_gear_Nm` defaults to the torque balance of steady running, T_g = T_p z_g/z_p (90 N m for the paper's pair); an explicit value is kept and must equal it to 1e-6. A case that sets `torque_pinion_Nm` without `torque_gear_Nm` gets the balanced brake torque of its own drive torque, not the base's brake torque."
    additionalProperties: false
    default: {}
    properties:
      speed_pinion_rad_per_s: {type: number, exclusiveMinimum: 0, description: "pinion speed, rad/s; 50 pi (157.08) when no speed is given"}
      speed_pinion_rpm: {type: number, exclusiveMinimum: 0, description: "pinion speed, rev/min (instead of rad/s): omega_p = 2 pi n_p/60"}
      mesh_frequency_Hz: {type: number, exclusiveMinimum: 0, description: "mesh frequency, Hz (instead of a speed): omega_p = 2 pi f_m/z_p"}
      torque_pinion_Nm: {type: number, exclusiveMinimum: 0, default: 60.0, description: "driving torque, N m"}
      torque_gear_Nm: {type: number, exclusiveMinimum: 0, description: "brake torque on the gear, N m; T_p z_g/z_p when not given"}
  dynamics:
    type: object
    description: Parameters of the 6-DOF model (paper Table 3, Eqs. 5-9).
    additionalProperties: false
    default: {}
    properties:
      mass_pinion_kg: {type: number, exclusiveMinimum: 0, default: 0.676, description: "pinion mass m_p, kg"}
      mass_gear_kg: {type: number, exclusiveMinimum: 0, default: 1.084, description: "gear mass m_g, kg"}
      inertia_pinion_kg_m2: {type: number, exclusiveMinimum: 0, default: 4.07e-4, description: "pinion polar moment of inertia I_p, kg m^2"}
      inertia_gear_kg_m2: {type: number, exclusiveMinimum: 0, default: 1.168e-3, description: "gear polar moment of inertia I_g, kg m^2"}
      support_stiffness_N_per_m: {type: number, exclusiveMinimum: 0, default: 6.56e+7, description: "bearing stiffness, all four directions, N/m"}
      support_damping_N_s_per_m: {type: number, minimum: 0, default: 1.8e+5, description: "bearing damping, N s/m"}
      ste_amplitude_um: {type: number, minimum: 0, default: 10.0, description: "STE amplitude e_a, um (Eq. 9)"}
      ste_phase_deg: {type: number, default: 0.0, description: "STE phase, deg"}
      backlash_total_um: {type: number, minimum: 0, default: 20.0, description: "total backlash 2b, um (Table 3 read as 20 um)"}
      damping_ratio: {type: number, minimum: 0, maximum: 1, default: 0.07, description: "mesh damping ratio xi (Eq. 6)"}
      friction_coefficient: {type: number, minimum: 0, maximum: 0.5, default: 0.067, description: "Coulomb friction coefficient mu of the constant model (the paper's 0.067)"}
      friction:
        type: object
        x-reference-rows: true
        description: "Friction model of the tooth pairs (docs/friction.md). Absent (the default), or `model: constant`: one Coulomb mu = friction_coefficient for every pair and instant, its sign reversing at the pitch point (the paper's Eq. 1-2). `benedict_kelley` (Benedict & Kelley 1961) and `xu2007` (Xu, Kahraman, Anderson & Maddock 2007) give each pair's mu from its sliding and entraining velocities, load, radius of curvature, the lubricant's viscosity and the surface roughness; coating_factor scales mu of a coated pair. The kernel evaluates a lubricated model per pair at every right-hand side, from the pair's normal load and its kinematics at the nominal rotation, in both mesh models (paper and per_pair). A constant model with a coating factor on a coated case is that case's friction_coefficient times the factor. CLI: coatgear run CASE --friction-model xu2007 [--viscosity-mPa-s V --roughness-um S]; example: config/examples/dlc_friction.yaml."
        additionalProperties: false
        properties:
          model: {enum: [constant, benedict_kelley, xu2007], description: "required in a friction block. constant: mu = friction_coefficient; benedict_kelley: Benedict & Kelley (1961), ASLE Trans. 4:59-70, in SI; xu2007: the EHL-based regression of Xu et al. (2007), ASME J. Mech. Des. 129:58-68, with its published coefficients"}
          lubricant:
            type: object
            description: "The lubricant (benedict_kelley and xu2007 need it)."
            additionalProperties: false
            properties:
              viscosity_mPa_s: {type: number, exclusiveMinimum: 0, maximum: 10000, description: "dynamic viscosity at the operating (oil inlet) temperature and ambient pressure, mPa s = cP; e.g. about 23 for a mineral ISO VG 100 gear oil at 70 C (docs/friction.md). Neither regression takes a pressure-viscosity coefficient: Xu's absorbs that of the oil it was fitted on"}
          roughness_um:
            type: number
            exclusiveMinimum: 0
            maximum: 1.2
            description: "surface roughness of the flanks, um (benedict_kelley and xu2007 need it): xu2007's S (RMS), benedict_kelley's average roughness S_avg in its factor C_R = 1.27/(1.27 - S); ground gears about 0.2-0.5. At most 1.2: C_R diverges at 1.27 um (50 uin)"
          coating_factor: {type: number, exclusiveMinimum: 0, maximum: 2, default: 1.0, description: "mu of a coated pair over mu of the same uncoated steel pair under the same lubricant (an uncoated case ignores it); DLC is reported below steel in boundary and mixed lubrication; the factor belongs to a coating-oil pair: measure yours (about 0.5-0.9 is a plausible guide, docs/friction.md)"}
      mesh_damping_mass: {enum: [translational, torsional], default: translational, description: masses used in Eq. 6}
      mesh_model: {enum: [paper, per_pair], description: "mesh force model (docs/model.md section 7); absent = paper: the paper's Eqs. 5 and 7, W = k(t) f(delta) + c_m delta_dot with one contact mode for the mesh and the sine STE of Eq. 9; per_pair: every tooth pair with its own no-load separation from gear_pair.modifications (tip edges, reliefs, deviation tables; the sharp pair's is zero on the path of contact), its own stiffness from the stiffness table, contact state, backlash and friction, and no sine STE unless per_pair_sine_ste: the excitation comes from the geometry"}
      per_pair_sine_ste: {type: boolean, description: "with mesh_model per_pair: add the paper's sine STE (ste_amplitude_um, ste_phase_deg) to every pair's separation, as a common rigid transmission error; absent = false. With zero modifications and true, per_pair reproduces the paper model"}
  solver:
    type: object
    description: Integration and output grid.
    additionalProperties: false
    default: {}
    properties:
      rtol: {type: number, minimum: 1.0e-13, maximum: 1.0e-3, default: 1.0e-6, description: relative tolerance of the Dormand-Prince pair}
      span_mesh_periods: {type: [integer, "null"], minimum: 4, maximum: 10000000, default: null, description: "simulated mesh periods; null = the paper's 100 pi/omega_p"}
      samples_per_mesh_period: {type: integer, minimum: 8, maximum: 4096, default: 64, description: output samples per mesh period}
      initial_state: {enum: [static, zero], default: static, description: start from the static-equilibrium estimate or from rest}
      max_steps: {type: integer, minimum: 100, default: 50000000, description: step budget; exhausting it ends the run as diverged}
      max_abs_delta_m: {type: number, exclusiveMinimum: 0, default: 1.0e-3, description: "|delta| beyond this ends the run as diverged, m"}
  analysis:
    type: object
    description: Steady-state analysis.
    additionalProperties: false
    default: {}
    properties:
      transient_fraction: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.5, description: fraction of the run discarded as transient (rounded up to whole mesh periods)}
  sweeps:
    description: "Parameter sweeps run by `snakemake -j2 all` (keep them small); see config/README.md."
    type: object
    default: {}
    additionalProperties: {$ref: "#/$defs/sweep"}
  sweeps_full:
    description: "Full-size sweeps, run only by the named target `snakemake -j2 sweeps_full`."
    type: object
    default: {}
    additionalProperties: {$ref: "#/$defs/sweep"}
  limits:
    type: object
    description: "Budgets the planner enforces before any job runs, so a typo cannot ask for terabytes; raise them deliberately."
    additionalProperties: false
    default: {}
    properties:
      max_response_MB: {type: number, exclusiveMinimum: 0, default: 4000.0, description: "largest response table of one case (rows x columns x 8 bytes), MB"}
      max_sweep_points: {type: integer, minimum: 1, default: 200000, description: points of one sweep (all cases and directions)}
      max_jobs: {type: integer, minimum: 1, default: 20000, description: jobs of the whole workflow}
  fe_validation:
    type: object
    description: "FE against the built-in model (docs/fe.md), run only by the named target `snakemake -j2 fe_validation`: the reference case's pair, substrate, torque, coating Poisson ratio and FE settings (stiffness.fe)."
    additionalProperties: false
    default: {}
    properties:
      thickness_um: {type: number, exclusiveMinimum: 0, maximum: 500, default: 55.0, description: "coating thickness of the modulus sweep and of the TVMS curves, um"}
      moduli_GPa: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 2000}, minItems: 1, default: [50.0, 105.0, 300.0, 420.0, 650.0], description: "coating moduli of the modulus sweep, GPa (E_c = E_s is always computed: the reference)"}
      tvms_moduli_GPa: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 2000}, default: [105.0, 210.0, 420.0], description: "coating moduli whose TVMS against phase is drawn (the paper's cases), GPa; also computed"}
      thicknesses_um: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 500}, default: [5.0, 15.0, 55.0, 150.0], description: "coating thicknesses of the thickness sweep, um"}
      thickness_moduli_GPa: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 2000}, minItems: 1, default: [105.0, 420.0], description: "coating moduli of the thickness sweep, GPa"}
      report: {type: boolean, default: false, description: "true: `all` computes the FE validation and the report shows it; false: the report shows it only when the FE tables of the current code and config exist (built by `snakemake -j2 fe_validation`)"}
  reference_case: {type: string, default: uncoated, description: "the case of the paper's Figs. 7, 9, 11 (E_c = E_s); the paper's claims are judged on the cases that differ from it only in E_c. Cases that differ from it in more but from one another only in E_c, with an uncoated member, form a further coating series (the shipped modified_* cases: the pair as made): that member is their reference, they get figures of their own (figures/series_<reference>_*), a report section and FE twins, and the paper's figures leave them out"}
  cases:
    type: object
    description: "Named coating cases: each overrides sections of the base (coating, operating, dynamics, solver, stiffness, stiffness_table, analysis)."
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        label: {type: string}
        coating: {type: object}
        substrate: {type: object}
        gear_pair: {type: object}
        operating: {type: object}
        dynamics: {type: object}
        solver: {type: object}
        stiffness: {type: object}
        stiffness_table: {type: ["object", "null"]}
        analysis: {type: object}
required: [cases]
$defs:
  sweep:
    type: object
    additionalProperties: false
    required: [parameter, cases]
    properties:
      parameter: {enum: [mesh_frequency_Hz, torque_pinion_Nm, coating_E_GPa, coating_thickness_um, friction_coefficient, friction_coating_factor], description: "swept parameter (its unit is in the name; friction_coefficient is the dimensionless Coulomb mu of dynamics.friction_coefficient, swept in (0, 0.3]; friction_coating_factor is dynamics.friction.coating_factor of the case's or the sweep's friction block, which applies to coated points only)"}
      start: {type: number}
      step: {type: number, exclusiveMinimum: 0}
      stop: {type: number}
      values: {type: array, items: {type: number}, minItems: 1}
      parameter_y: {enum: [mesh_frequency_Hz, torque_pinion_Nm, coating_E_GPa, coating_thickness_um, friction_coefficient, friction_coating_factor], description: second parameter of a 2-D design map}
      friction: {$ref: "#/properties/dynamics/properties/friction", description: "the sweep's own friction model for its cases, in place of theirs (the keys of dynamics.friction); resolved per point: its coating_factor applies to the coated points only"}
      start_y: {type: number}
      step_y: {type: number, exclusiveMinimum: 0}
      stop_y: {type: number}
      values_y: {type: array, items: {type: number}, minItems: 1}
      cases: {type: array, items: {type: string}, minItems: 1, description: base cases the sweep starts from}
      continuation: {type: boolean, default: false, description: "run up and down, each point from the previous point's final state"}
      span_mesh_periods: {type: integer, minimum: 20, default: 200}
      transient_mesh_periods: {type: integer, minimum: 0, default: 120}
      samples_per_mesh_period: {type: integer, minimum: 8, default: 64, description: "output samples per mesh period; maxima (dynamic factor) are taken over samples and read a few per cent low in the impact regime at 64"}
      rtol: {type: number, minimum: 1.0e-13, maximum: 1.0e-3, default: 1.0e-6, description: "relative tolerance of the integration; a continuation sweep defaults to 1.0e-9 (its Newton tolerance needs it)"}
      lyapunov: {type: boolean, default: false, description: largest Lyapunov exponent per point (doubles the cost)}
      lyapunov_periods: {type: integer, minimum: 10, default: 60}
      batch_size: {type: integer, minimum: 1, default: 25, description: points per job}
      method: {enum: [brute_force, continuation], default: brute_force, description: "brute_force: simulate every point of a grid (up and down with `continuation: true`); continuation: pseudo-arclength continuation of the periodic orbits from start to stop, with Floquet stability, located bifurcations and period-doubling branch switching (docs/orbits.md); the keys below marked continuation are for it only"}
      period: {type: integer, minimum: 1, maximum: 64, default: 1, description: "continuation: period of the orbit sought at start, mesh periods"}
      max_period: {type: integer, minimum: 1, maximum: 64, default: 8, description: "continuation: longest period followed through period-doubling branch switches, mesh periods"}
      branch_switch: {type: boolean, default: true, description: "continuation: follow the period-2n branch born at each located period doubling"}
      settle_mesh_periods: {type: integer, minimum: 0, maximum: 100000, default: 200, description: "continuation: mesh periods integrated from the static state at start before the first orbit is sought"}
      arclength_step: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.05, description: "continuation: first arclength step, scaled (states over their scales, the parameter over 1 kHz, 10 N m or 100 GPa)"}
      arclength_step_min: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0e-5, description: "continuation: smallest arclength step (scaled); a branch ends where the corrector fails below it"}
      arclength_step_max: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: "continuation: largest arclength step (scaled); sets the density of points on smooth stretches"}
      newton_tol: {type: number, minimum: 1.0e-14, maximum: 1.0e-2, default: 1.0e-7, description: "continuation: the corrector has converged when its scaled Newton step is below this (dimensionless)"}
      max_newton: {type: integer, minimum: 1, maximum: 50, default: 6, description: "continuation: Newton iterations per corrector before the step is shrunk"}
      max_points: {type: integer, minimum: 1, maximum: 100000, default: 2000, description: "continuation: points per branch"}
      nodes: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, description: "continuation: increasing parameter values (GPa, or N m) at which stiffness tables are built and spline-interpolated; required for coating_E_GPa, optional for torque_pinion_Nm (without them the case's table is held fixed); must cover start..stop"}
      coating_E_GPa_values: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, description: "continuation: coating moduli, GPa; one run per case and value, drawn as a map of the located bifurcations over E_c"}
      compare_with: {type: string, description: "continuation: a brute-force sweep of the same parameter and a common case, whose up/down points are overlaid on the bifurcation diagram (a sweep in `sweeps` may name only sweeps in `sweeps`)"}
    if: {properties: {method: {const: continuation}}, required: [method]}
    then: {required: [start, stop]}
    else:
      oneOf:
        - required: [values]
        - required: [start, step, stop]
