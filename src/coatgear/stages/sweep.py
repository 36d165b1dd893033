"""Sweep stages: run one batch of sweep points; gather a sweep's batches into two labelled tables.

Per point: the response over ``span_mesh_periods``; after
``transient_mesh_periods`` the Poincaré samples of δ, the peak-to-peak and RMS
of δ, the dynamic factor, contact-loss fractions, the periodicity label, the
largest Lyapunov exponent (Benettin) and the linearised natural frequencies.
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .. import io
from ..config.convert import gear_pair_spec
from ..config.stiffness_models import stiffness_table
from ..config.convert_dynamics import dynamics_params, solver_settings
from ..config.keys import content_hash
from ..geometry import mesh_geometry
from .job import logger

N_DAMPED = 2  # oscillatory damped modes reported per point (the paper's pair has one)


def run_point(table: pd.DataFrame, geom, point: dict, y0: np.ndarray | None) -> tuple[dict, pd.DataFrame, np.ndarray]:
    """Simulate one sweep point; return (metrics row, Poincaré rows, final state).

    The metrics are the cases' (:func:`coatgear.analysis.analyse`, exact on the dense
    output) over the periods after ``transient_mesh_periods``, plus the periodicity
    combined with the largest Lyapunov exponent, and the linearised natural
    frequencies (undamped, and the damped system's oscillatory modes).
    """
    from ..analysis import analyse, combined_label, trim_transient
    from ..analysis.metrics import friction_power
    from ..dynamics.linear import damped_modes, natural_frequencies_Hz
    from ..dynamics.lyapunov import gear_lyapunov
    from ..dynamics.params import pack
    from ..dynamics.simulate import run

    st, dyn = point["settings"], point["dynamics"]
    params = dynamics_params(dyn["operating"], dyn["dynamics"], dyn["gear_pair"])
    solver = solver_settings(dyn["solver"])
    d = st["transient_mesh_periods"]
    # the sampled record only feeds the friction power: the trajectory does not depend on keeping it, and
    # the other metrics are those of the exact statistics alone (no spectral columns), as without it
    result = run(table, geom, params, solver, case=f"sweep point {point['key']}", y0=y0, stats_from_period=d,
                 keep_response=True)
    metrics = analyse(replace(result, response=None), d)
    friction = friction_power(trim_transient(result.response, solver.samples_per_mesh_period, d),
                              solver.samples_per_mesh_period, params.speed_pinion_rad_per_s, geom.gear_ratio,
                              params.torque_pinion_Nm)
    final = np.asarray(result.meta["final_state"])
    lle = np.nan
    if st["lyapunov"]:
        p, curve = pack(geom, params, solver, table)
        lle = gear_lyapunov(p, curve, final, st["lyapunov_periods"]).exponent_per_interval
    poincare_label = metrics["delta_periodicity"]
    label = combined_label(poincare_label, lle)
    k_mean = float(table["k_mesh_N_per_m"].mean())
    f_nat = natural_frequencies_Hz(geom, params, k_mean)
    oscillatory = [m for m in damped_modes(geom, params, k_mean) if m.oscillatory][:N_DAMPED]
    damped = {}
    for i in range(N_DAMPED):
        mode = oscillatory[i] if i < len(oscillatory) else None
        damped[f"f_damped_{i + 1}_Hz"] = float(mode.frequency_Hz) if mode else float("nan")
        damped[f"zeta_damped_{i + 1}"] = float(mode.damping_ratio) if mode else float("nan")
    row = {
        "point_key": point["key"], **metrics, "speed_pinion_rad_per_s": params.speed_pinion_rad_per_s,
        "periodicity": label, "periodicity_poincare": poincare_label,
        "period": int(label.split("-")[1]) if label.startswith("period-") else 0,
        "lle_per_period": float(lle), "lle_per_s": float(lle * result.meta["mesh_frequency_Hz"]),
        "k_mesh_mean_N_per_m": k_mean, **{f"f_nat_{i + 1}_Hz": float(f) for i, f in enumerate(f_nat)}, **damped,
        **{f"final_state_{i}": float(v) for i, v in enumerate(final)}, **friction,
    }
    n = result.section["n"]
    section = result.section[(n >= d) & (n < result.meta["span_mesh_periods"])]  # the last row is the end state
    sec = pd.DataFrame({"point_key": point["key"], "n": section["n"].to_numpy(),
                        "delta_m": section["delta_m"].to_numpy(),
                        "delta_dot_m_per_s": section["delta_dot_m_per_s"].to_numpy()})
    return row, sec, final


def run_batch(batch: Mapping, previous_points: str | Path | None, points_path: str | Path,
              poincare_path: str | Path, base_dir: Path = Path(".")) -> None:
    """Run one batch of sweep points and write its two tables (points, Poincaré).

    The rows carry results and point keys only; :func:`gather` attaches the
    sweep's labels (case, direction, parameter values).
    """
    y0 = None
    if previous_points is not None:
        prev, _ = io.read_table(previous_points)
        y0 = prev[[f"final_state_{i}" for i in range(10)]].to_numpy()[-1]
    rows, sections, tables, done = [], [], {}, {}
    n = len(batch["points"])
    for ordinal, point in enumerate(batch["points"]):
        t0 = time.perf_counter()
        if point["key"] in done:  # the same physics as an earlier point (an uncoated point of a coating-factor sweep)
            row, sec, final = done[point["key"]]
        else:
            skey = content_hash(point["stiffness_params"])
            if skey not in tables:
                tables[skey] = stiffness_table(point["stiffness_params"], base_dir)[0]
            geom = mesh_geometry(gear_pair_spec(point["dynamics"]["gear_pair"]))
            row, sec, final = run_point(tables[skey], geom, point, y0 if batch["continued"] else None)
            if not batch["continued"]:
                done[point["key"]] = row, sec, final
        rows.append({"point": ordinal, **row})
        sections.append(sec.assign(point=ordinal))
        y0 = final
        logger.info(f"  point {ordinal + 1}/{n} [{point['key']}]: f_m {row['mesh_frequency_Hz']:.6g} Hz, "
                    f"delta p2p {row['delta_m_p2p']:.4g} m, {row['periodicity']} "
                    f"({time.perf_counter() - t0:.2f} s)")
    meta = {"stage": "sweep_batch", "key": batch["key"]}
    io.write_table(pd.DataFrame(rows), points_path, meta)
    io.write_table(pd.concat(sections, ignore_index=True), poincare_path, meta)


def gather(sweep: str, spec: Mapping, chunks: Sequence[Mapping], batch_files: Mapping[str, Mapping[str, str]],
           out_points: str | Path, out_poincare: str | Path) -> None:
    """One sweep's batches into two tables, each row labelled, ordered by case, direction and parameter.

    ``batch_files[batch key] = {"points": path, "poincare": path}`` (the rule's inputs).
    """
    pts, secs = [], []
    for chunk in chunks:
        labels = pd.DataFrame(chunk["labels"], columns=["index", "index_y", "value", "value_y"])
        labels.insert(0, "point", range(len(labels)))
        head = {"sweep": sweep, "case": chunk["case"], "direction": chunk["direction"],
                "parameter": spec["parameter"], "parameter_y": spec.get("parameter_y") or ""}
        p, _ = io.read_table(batch_files[chunk["batch"]]["points"])
        q, _ = io.read_table(batch_files[chunk["batch"]]["poincare"])
        for frame, out in ((p, pts), (q, secs)):
            merged = labels.merge(frame, on="point", how="right", validate="one_to_many")
            for col, val in reversed(list(head.items())):
                merged.insert(0, col, val)
            out.append(merged.drop(columns="point"))
    order = ["case", "direction", "index_y", "index"]
    points = pd.concat(pts, ignore_index=True)
    points["value_y"] = points["value_y"].astype(float)
    section = pd.concat(secs, ignore_index=True)
    section["value_y"] = section["value_y"].astype(float)
    meta = {"stage": "sweep", "sweep": sweep}
    io.write_table(points.sort_values(order, kind="stable").reset_index(drop=True), out_points, meta)
    io.write_table(section.sort_values(order + ["n"], kind="stable").reset_index(drop=True), out_poincare, meta)
    logger.info(f"  {len(points)} points from {len(batch_files)} batches")
