"""Coating-stress stages: the layered Hertz stresses of each case, of the points of a speed sweep, and the
thickness/modulus design chart (docs/stresses.md, "The pipeline stage").

Per case (:func:`run_case_stresses`, part of `all`): :func:`coatgear.stiffness.flank_stresses.
case_flank_stresses` at the case's torque and ``dynamics.friction_coefficient``, the LTCA of the
sharp pair on the built-in compliances (whatever ``stiffness.model`` the case selects), the
dynamic load from the case's steady table (max of W_N per mesh phase over the steady periods), and
the stress field at the worst mesh position.  Per speed-sweep point (:func:`run_sweep_stresses`): the
same peaks under the point's own W_N per mesh phase, re-simulated for a few mesh periods from the
final state the sweep stored.  The design chart (:func:`run_design_chart`, `sweeps_full`): peak
interface shear over coating thickness and modulus at the reference case's load.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Mapping

from .. import io
from ._spec import as_params
from .job import logger

#: phases of the LTCA grid evaluated (the grid of ``stiffness.n_phase`` is subsampled to about this many;
#: 360 = the whole default grid: the normalised-peak tables make a row cheap, ≈ 1–2 s per coated case)
STRESS_N_PHASE = 360

STRESS_UNITS = {"mesh_phase": "1", "pair": "1 (offset from pair 0: -1, 0, 1)", "gear": "pinion | gear",
                "s_m": "m (LOA position from N_p)", "roll_angle_rad": "rad (of the flank's own involute)",
                "diameter_m": "m (of the contact point on the flank)", "radius_of_curvature_*_m": "m",
                "load_share": "1", "normal_force_*_N": "N", "half_width_*_m": "m", "p0_*_Pa": "Pa",
                "friction_coefficient_*_signed": "1 (traction along +x = rolling direction when > 0)",
                "*_Pa": "Pa", "*_depth_*_m": "m (below the surface)",
                "surface_tension_x_*_over_a": "1 (x of the surface tension peak / a, x along the rolling direction)"}


#: mesh periods re-simulated from a sweep point's final state for its W_N per mesh phase: at least this many,
#: and a whole number of the point's period (a period-6 orbit gets 12); a point's own run is 200 or more
SWEEP_STRESS_PERIODS = 8
#: ... and for a point without a period (unsettled, chaotic, quasi-periodic: no orbit converged), a record this
#: long, so that the largest load of its attractor is seen rather than that of 8 of its periods
UNSETTLED_STRESS_PERIODS = 64


def stress_record_periods(period) -> int:
    """The mesh periods a sweep point's dynamic load is taken over: a whole number of its ``period`` (the
    points table's, in mesh periods), at least :data:`SWEEP_STRESS_PERIODS`; no period (NaN, None, ≤ 0):
    :data:`UNSETTLED_STRESS_PERIODS`."""
    import math

    try:
        n = float(period)
    except (TypeError, ValueError):
        return UNSETTLED_STRESS_PERIODS
    if not math.isfinite(n) or n < 1 or n != int(n):
        return UNSETTLED_STRESS_PERIODS
    n = int(n)
    return n * math.ceil(SWEEP_STRESS_PERIODS / n)


def stress_case_spec(name: str, stiffness_params: Mapping, friction_coefficient: float,
                     strength_Pa: Mapping | None = None, friction: Mapping | None = None,
                     speed_pinion_rad_per_s: float | None = None) -> dict:
    """The inputs of one case's stresses: the LTCA's (:func:`.ltca.ltca_case_spec`), μ and, if the case gives
    one, the coating's strength in Pa (``interface_shear_Pa``, ``layer_von_mises_Pa``). ``load_split``:
    "stiffness_table" where the case's own stiffness table is the built-in model's of the sharp pair, whose
    per-pair split is the LTCA's (the stage reads it instead of solving the LTCA again), else "ltca".
    ``friction``: the case's resolved lubricated model (``dynamics.friction``, :func:`coatgear.config.
    convert_friction.resolve_friction`), with ``speed_pinion_rad_per_s``: the traction of each row is then
    that model's μ at the row's load and kinematics, as the kernel's (docs/stresses.md)."""
    from .ltca import ltca_case_spec

    sharp_builtin = (stiffness_params["stiffness"]["model"] == "builtin" and stiffness_params.get("table") is None
                     and not stiffness_params["gear_pair"].get("modifications"))
    spec = {**ltca_case_spec(name, stiffness_params), "friction_coefficient": float(friction_coefficient),
            "n_phase_stress": STRESS_N_PHASE, "load_split": "stiffness_table" if sharp_builtin else "ltca"}
    if strength_Pa:
        spec["strength_Pa"] = dict(strength_Pa)
    if friction is not None:
        if speed_pinion_rad_per_s is None:
            raise ValueError(f"case {name!r}: a lubricated friction model's stresses need the pinion speed")
        spec["lubricated_friction"] = {"friction": dict(friction), "speed_pinion_rad_per_s": float(speed_pinion_rad_per_s)}
    return spec


def stress_friction(spec: Mapping, geom):
    """The traction of a stress spec: its constant μ, or (a lubricated model) a function (s_m, normal force N)
    → |μ| per row: :func:`coatgear.dynamics.friction.pair_mu` at the row's load per unit face width, sliding
    and entraining velocities and radius of curvature at the pinion speed (:func:`~coatgear.dynamics.
    friction.path_kinematics`), coating factor included: the μ the kernel gives that pair at that load."""
    lub = spec.get("lubricated_friction")
    if lub is None:
        return float(spec["friction_coefficient"])
    import numpy as np

    from ..config.convert_friction import friction_settings
    from ..dynamics import friction as fr

    dyn = {"friction": lub["friction"], "friction_coefficient": spec["friction_coefficient"]}
    c = fr.pack(friction_settings(dyn, coated=True), lub["friction"]["contact_modulus_GPa"] * 1e9)
    b = geom.spec.face_width_m

    def mu(s_m, force_N):
        k = fr.path_kinematics(geom, lub["speed_pinion_rad_per_s"], s_m)
        w = np.asarray(force_N, dtype=float) / b
        return np.array([abs(fr.pair_mu(c, wi, vs, ve, r)) if wi > 0 else 0.0 for wi, vs, ve, r in
                         zip(w, k["sliding_m_per_s"], k["entraining_m_per_s"], k["radius_m"])])

    return mu


def run_case_stresses(spec: str | Mapping, steady_path: str | Path | None, out_path: str | Path,
                      field_path: str | Path | None = None, stiffness_path: str | Path | None = None) -> Path:
    """One case's stress table (docs/stresses.md) with its per-gear summary (dynamic stress factors, safety
    factors where the case gives a strength) in the metadata; ``field_path``: the stress field of the
    pinion flank at the worst mesh position under the dynamic load; ``stiffness_path``: the case's stiffness
    table, whose load split a spec with ``load_split: stiffness_table`` uses (:func:`stress_case_spec`)."""
    from ..stiffness.flank_stresses import case_flank_stresses, safety_factors, stress_field, worst_row
    from ..stiffness.builtin import _build_model
    from .ltca import _inputs

    spec = as_params(spec)
    geom, substrate, coating, modifications, settings = _inputs(spec)
    split_table = _load_split_table(spec, stiffness_path)
    steady = None
    if steady_path is not None:
        import pyarrow.parquet as pq

        # the force columns only: the steady table has 25 (a tenth of a case's stress cost to read them all);
        # a per-pair case's each pair's own force too
        names = pq.read_schema(steady_path).names
        pairs = [f"W_{t}_N" for t in ("pair0", "pair1", "pairm1")]
        steady = pq.read_table(steady_path, columns=["mesh_phase", "W_N"] + (
            pairs if "W_pairm1_N" in names else [])).to_pandas()
    t0 = time.perf_counter()
    table, meta = case_flank_stresses(geom, substrate, coating, spec["torque_pinion_Nm"], stress_friction(spec, geom),
                                      settings, n_phase=spec.get("n_phase_stress", STRESS_N_PHASE), steady=steady,
                                      modifications=modifications, table=split_table)
    strength = spec.get("strength_Pa")
    for gear, d in meta["summary"].items():
        for which in ("static", "dynamic"):
            sf = safety_factors({q: d.get(f"{q}_{which}_Pa") for q in ("interface_shear_max", "von_mises_layer_max")},
                                strength)
            d.update({f"safety_factor_{k}_{which}": v for k, v in sf.items()})
    elapsed = time.perf_counter() - t0
    s = meta["summary"]["pinion"]
    fmt = lambda v: "n/a" if v is None else f"{v / 1e6:.4g}"  # noqa: E731
    logger.info(f"  {spec['case']}: pinion layer von Mises {fmt(s['von_mises_layer_max_static_Pa'])} / "
                f"{fmt(s['von_mises_layer_max_dynamic_Pa'])} MPa (static / dynamic), interface shear "
                f"{fmt(s['interface_shear_max_static_Pa'])} / {fmt(s['interface_shear_max_dynamic_Pa'])} MPa; "
                f"{len(table)} rows in {elapsed:.2g} s ({meta['dynamic_load']})")
    meta = {"stage": "coating_stresses", "params": spec, "units": STRESS_UNITS, **meta,
            "model": "coatgear.flank_stresses (layered Hertz half-plane, built-in LTCA load shares)"}
    out = io.write_table(table, out_path, meta)
    if field_path is not None:
        row, col = worst_row(table[table["gear"] == "pinion"])
        body = _build_model(geom, substrate, coating, spec["torque_pinion_Nm"], settings).bodies[0]
        field = stress_field(body, float(row["half_width_dynamic_m"]), float(row["p0_dynamic_Pa"]),
                             float(row["friction_coefficient_dynamic_signed"]))
        where = {"mesh_phase": float(row["mesh_phase"]), "roll_angle_rad": float(row["roll_angle_rad"]),
                 "diameter_m": float(row["diameter_m"]), "half_width_m": float(row["half_width_dynamic_m"]),
                 "p0_Pa": float(row["p0_dynamic_Pa"]), "friction_coefficient_signed":
                 float(row["friction_coefficient_dynamic_signed"]), "thickness_m": float(body[4]),
                 "worst_by": col}
        io.write_table(field, field_path, {"stage": "coating_stresses", "product": "field", "params": spec,
                                           "gear": "pinion", "load": "dynamic", "position": where,
                                           "units": {"x_m": "m (along the rolling direction)", "depth_m": "m",
                                                     "*_Pa": "Pa"}})
        logger.info(f"  field at the worst position: roll angle {where['roll_angle_rad']:.4f} rad ({col})")
    return out


def _load_split_table(spec: Mapping, stiffness_path: str | Path | None):
    """The stiffness table whose load split the stresses use (a sharp built-in case), or None (the LTCA's)."""
    if spec.get("load_split", "ltca") != "stiffness_table":
        return None
    if stiffness_path is None:
        raise ValueError(f"case {spec.get('case')!r}: load_split = stiffness_table needs the case's stiffness table")
    table, meta = io.read_table(stiffness_path)
    if meta.get("source") != "builtin":
        raise ValueError(f"{stiffness_path}: the load split is read from a built-in stiffness table, this one's "
                         f"source is {meta.get('source')!r}")
    return table


def point_dynamic_force(table, geom, dynamics: Mapping, final_state, n_phase: int, periods: int = SWEEP_STRESS_PERIODS,
                        pair_curve: tuple | None = None):
    """W_dyn per mesh phase of a sweep point: the max of W_N per phase over ``periods`` mesh periods integrated
    from the point's final state (its steady orbit: the point's own run ended there at a whole period).

    The kernel and its response frame directly (:func:`coatgear.dynamics.simulate.run_kernel`,
    :func:`~coatgear.dynamics.simulate.response_frame`): the table was validated by its own stage, and the
    per-period statistics and sections that :func:`~coatgear.dynamics.simulate.run` also builds would cost
    more than the integration of these few periods. ``pair_curve``: the table's pair curve
    (:func:`coatgear.dynamics.params.pair_curve_from_table`), built once for the points of one table.
    """
    import numpy as np

    from ..config.convert_dynamics import dynamics_params, solver_settings
    from ..dynamics import kernel
    from ..dynamics.params import pack
    from ..dynamics.simulate import response_frame, run_kernel
    from ..stiffness.flank_stresses import dynamic_force_by_phase
    from ..stiffness.table import phase_grid

    params = dynamics_params(dynamics["operating"], dynamics["dynamics"], dynamics.get("gear_pair"))
    solver = solver_settings(dynamics["solver"])
    p, curve = pack(geom, params, solver, table, pair_curve)
    status, states, modes, _, t_reached = run_kernel(p, curve, np.asarray(final_state, float), int(periods),
                                                     int(n_phase), solver.max_steps)
    if status != kernel.STATUS_OK:
        raise RuntimeError(f"re-simulation of a sweep point stopped at t = {t_reached:.6g} s (status {status})")
    response = response_frame(p, curve, states, modes, int(n_phase))
    W0 = params.torque_pinion_Nm / geom.base_radius_pinion_m
    return dynamic_force_by_phase(response[["mesh_phase", "W_N"]], phase_grid(n_phase), W0)[0]


SWEEP_STRESS_QUANTITIES = ("interface_shear_max", "von_mises_layer_max", "von_mises_substrate_max",
                           "surface_tension_max", "p0_max")


def sweep_point_dynamics(chunks, batches) -> dict:
    """"case/direction/index" → dynamics parameters of every point of a sweep (its plan's chunks and batches)."""
    out = {}
    for c in chunks:
        for label, point in zip(c["labels"], batches[c["batch"]].points):
            out[f"{c['case']}/{c['direction']}/{label[0]}"] = point["dynamics"]
    return out


def sweep_point_stiffness(chunks, batches, case_stiffness: Mapping) -> dict:
    """"case/direction/index" → stiffness parameters of the points whose stress body or torque is not their
    case's (``case_stiffness``: case → its stiffness parameters): the points of a torque or coating sweep."""
    out = {}
    for c in chunks:
        for label, point in zip(c["labels"], batches[c["batch"]].points):
            if point["stiffness_params"] != case_stiffness[c["case"]]:
                out[f"{c['case']}/{c['direction']}/{label[0]}"] = point["stiffness_params"]
    return out


def run_sweep_stresses(spec: str | Mapping, points_path: str | Path, stiffness_paths: Mapping[str, str],
                       out_path: str | Path, base_dir: Path = Path(".")) -> Path:
    """The coating stresses of every point of a 1-D sweep (docs/stresses.md): one row per point and flank.

    ``spec``: ``cases`` (case → :func:`stress_case_spec`), ``points`` ("case/direction/index" → the point's
    dynamics parameters, :func:`sweep_point_dynamics`) and ``point_stiffness`` (the points whose stiffness
    parameters are not their case's, :func:`sweep_point_stiffness`); ``stiffness_paths``: case → its
    stiffness table. The points of one stress body, torque and μ share one LTCA and one set of peak
    tables (a speed sweep's points are one such group per case); a point of a torque or coating sweep has
    its own, and its own stiffness table, built as the sweep's batch built it.
    """
    import numpy as np
    import pandas as pd

    from ..config.convert import gear_pair_spec
    from ..config.keys import content_hash
    from ..config.stiffness_models import stiffness_table
    from ..dynamics.params import pair_curve_from_table
    from ..stiffness.table import OWN_COLUMNS
    from ..geometry import mesh_geometry
    from ..stiffness.flank_stresses import safety_factors, sweep_flank_peaks
    from .ltca import _inputs

    spec = as_params(spec)
    own = spec.get("point_stiffness") or {}
    points, _ = io.read_table(points_path)
    finals = sorted((c for c in points.columns if c.startswith("final_state_")), key=lambda c: int(c.rsplit("_", 1)[1]))
    rows = []
    t0 = time.perf_counter()
    for case, cspec in spec["cases"].items():
        sel = points[points["case"] == case]
        if sel.empty:
            continue
        groups: dict = {}  # (stiffness key, μ) → (stress spec, stiffness params or None, [row numbers])
        for i, r in enumerate(sel.itertuples(index=False)):
            where = f"{r.case}/{r.direction}/{r.index}"
            stiff = own.get(where)
            point = spec["points"][where]
            mu = float(point["dynamics"]["friction_coefficient"])
            # a lubricated model's μ follows the point's own speed and friction block: a group of its own
            lub = point["dynamics"].get("friction")
            lub = None if lub is None else {"friction": lub,
                                            "speed_pinion_rad_per_s": point["operating"]["speed_pinion_rad_per_s"]}
            key = (None if stiff is None else content_hash(stiff), mu, None if lub is None else content_hash(lub))
            if key not in groups:
                body = cspec if stiff is None else {**stress_case_spec(case, stiff, mu, cspec.get("strength_Pa")),
                                                    "label": cspec.get("label", case)}
                body = {k: v for k, v in body.items() if k != "lubricated_friction"}
                groups[key] = ({**body, "friction_coefficient": mu, **({} if lub is None else
                                                                       {"lubricated_friction": lub})}, stiff, [])
            groups[key][2].append(i)
        case_table = None
        results = [None] * len(sel)
        for gspec, stiff, members in groups.values():
            geom, substrate, coating, modifications, settings = _inputs(gspec)
            if stiff is None:
                case_table = io.read_table(stiffness_paths[case])[0] if case_table is None else case_table
                table = case_table
            else:
                table = stiffness_table(stiff, base_dir)[0]
            dgeom = mesh_geometry(gear_pair_spec(gspec["gear_pair"]))
            # the group's points share the table: its splines once (a per-pair point of a table with the pairs'
            # own stiffness has its curve built by pack from those columns)
            curve = None if set(OWN_COLUMNS) & set(table.columns) else pair_curve_from_table(table, dgeom)
            forces = []
            for i in members:
                r = sel.iloc[i]
                forces.append(point_dynamic_force(table, dgeom, spec["points"][f"{r['case']}/{r['direction']}/{r['index']}"],
                                                  [r[c] for c in finals], settings.n_phase,
                                                  periods=stress_record_periods(r["period"]), pair_curve=curve))
            split = table if gspec.get("load_split", "ltca") == "stiffness_table" else None
            static, dynamic = sweep_flank_peaks(geom, substrate, coating, gspec["torque_pinion_Nm"],
                                                stress_friction(gspec, geom), forces, settings,
                                                n_phase=gspec.get("n_phase_stress", STRESS_N_PHASE),
                                                modifications=modifications, table=split)
            W0 = gspec["torque_pinion_Nm"] / geom.base_radius_pinion_m
            for i, dyn, W in zip(members, dynamic, forces):
                results[i] = (static, dyn, float(np.max(W) / W0), gspec.get("strength_Pa"))
        for (_, r), (static, dyn, load_factor, strength) in zip(sel.iterrows(), results):
            for gear in ("pinion", "gear"):
                row = {k: r[k] for k in ("sweep", "case", "direction", "parameter", "index", "value", "point_key")}
                row.update({"gear": gear, "dynamic_factor": float(r["dynamic_factor"]),
                            "dynamic_load_factor": load_factor, "periodicity": r["periodicity"],
                            "re_simulated_mesh_periods": stress_record_periods(r["period"])})
                for q in SWEEP_STRESS_QUANTITIES:
                    row[f"{q}_static_Pa"] = static[gear][q]
                    row[f"{q}_dynamic_Pa"] = dyn[gear][q]
                    row[f"{q}_dynamic_stress_factor"] = dyn[gear][q] / static[gear][q]
                for which, d in (("static", static[gear]), ("dynamic", dyn[gear])):
                    for k, v in safety_factors(d, strength).items():
                        row[f"safety_factor_{k}_{which}"] = v
                rows.append(row)
    out = pd.DataFrame(rows)
    n_long = int((points["period"].map(stress_record_periods) == UNSETTLED_STRESS_PERIODS).sum())
    logger.info(f"  {len(points)} points, {len(out)} rows in {time.perf_counter() - t0:.2g} s "
                f"(a whole number of each point's period, ≥ {SWEEP_STRESS_PERIODS} mesh periods, re-simulated; "
                f"{UNSETTLED_STRESS_PERIODS} for the {n_long} points without a period)")
    return io.write_table(out, out_path, {"stage": "coating_stresses", "product": "sweep", "params": spec,
                                          "re_simulated_mesh_periods": {"periodic": f"a whole number of the point's "
                                                                        f"period, at least {SWEEP_STRESS_PERIODS}",
                                                                        "without a period": UNSETTLED_STRESS_PERIODS},
                                          "units": {"*_Pa": "Pa", "*_factor": "1", "safety_factor_*": "1",
                                                    "re_simulated_mesh_periods": "mesh periods"}})


def run_design_chart(spec: str | Mapping, steady_path: str | Path, out_path: str | Path) -> Path:
    """The thickness/modulus design chart (docs/stresses.md): peak interface shear, static and under the
    reference case's dynamic load, for every coating of ``spec['thickness_um']`` × ``spec['E_GPa']``."""
    from ..stiffness.flank_stresses import design_chart, dynamic_force_by_phase
    from ..stiffness.materials import Coating
    from ..stiffness.table import phase_grid
    from .ltca import _inputs

    spec = as_params(spec)
    geom, substrate, _, _, settings = _inputs(spec["case"])
    steady, _ = io.read_table(steady_path)
    W0 = spec["case"]["torque_pinion_Nm"] / geom.base_radius_pinion_m
    W_dyn, method = dynamic_force_by_phase(steady[["mesh_phase", "W_N"]], phase_grid(settings.n_phase), W0)
    coatings = [Coating(t * 1e-6, e * 1e9, spec["poisson"]) for e in spec["E_GPa"] for t in spec["thickness_um"]]
    t0 = time.perf_counter()
    chart = design_chart(geom, substrate, coatings, spec["case"]["torque_pinion_Nm"],
                         spec["case"]["friction_coefficient"], W_dyn, settings)
    best = chart.loc[chart["interface_shear_max_dynamic_Pa"].idxmin()]
    logger.info(f"  {len(chart)} coatings in {time.perf_counter() - t0:.2g} s; lowest dynamic interface shear "
                f"{best['interface_shear_max_dynamic_Pa'] / 1e6:.4g} MPa at t = {best['thickness_m'] * 1e6:.4g} µm, "
                f"E_c = {best['E_c_Pa'] / 1e9:.4g} GPa")
    return io.write_table(chart, out_path, {"stage": "coating_stresses", "product": "design_chart", "params": spec,
                                            "dynamic_load": method, "units": {"*_Pa": "Pa", "*_m": "m", "*_rad": "rad"}})
