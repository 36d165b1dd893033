"""The coating's effect on a further coating series (the pair as made) under both stiffness models, across speed.

Part of ``snakemake -j2 fe_validation`` (docs/fe.md §5.5). The FE twins compare the coating's effect
under the built-in and the FE stiffness at the paper's operating point (report/models.py). This stage asks
the same away from it: every case of the series is swept up and down the speed grid
(:func:`coatgear.config.sweeps.series_speed_points`: the config's brute-force ``speed`` sweep), each
point from the previous one's final state as a continued sweep runs it, on three stiffness tables: the
built-in one, the FE one (the case's FE twin's, the flanks as made) and the FE one on its 2× refined
mesh (its uncertainty, stages/fe_twins.py).

*Away from the folds.* Where two branches coexist, a sweep jumps at a fold, and the two models' jumps
need not fall on the same grid point; an effect there compares two branches, not two stiffness models.
A speed counts as away from the folds when, for every case and table, the up and down sweeps agree
(δ peak-to-peak within :data:`HYSTERESIS_TOL`), both are period-1, and so are its two grid neighbours.
Of those speeds :data:`N_SPEEDS` are taken, evenly spread over the list.

*Effect and resolution.* At each chosen speed the effect of each coated case is its change against the
series' uncoated case (up sweep), in %. A point's resolution is relative: the sweep's rtol plus its
distance from settled (the spread of its Poincaré samples of δ over its δ peak-to-peak), times the
value; an effect's is the sum of its two points'. The FE effect adds its change under the 2× refined
FE table, |E_h − E_h/2|. The models agree as at the operating point (:func:`coatgear.report.models.agreement`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np
import pandas as pd

from .. import io
from .._version import __version__
from ._spec import as_params
from .job import logger

N_SPEEDS = 10
HYSTERESIS_TOL = 1e-4  # |δ p2p up − down| / δ p2p below which a speed has one branch
QUANTITIES = (("dynamic_factor", "dynamic factor W_max/W_0"), ("W_N_p2p", "mesh-force peak-to-peak"),
              ("delta_m_p2p", "δ peak-to-peak"))
TABLES = ("builtin", "fe", "fe_refined")
EFFECT_COLUMNS = ("mesh_frequency_Hz", "quantity", "column", "E_c_GPa", "builtin_effect_pct",
                  "builtin_effect_unc_pct", "fe_effect_pct", "fe_effect_unc_pct", "difference_over_fe_effect",
                  "agreement")


def sweep_branches(table: pd.DataFrame, points: list[Mapping], speeds_Hz: list[float]) -> pd.DataFrame:
    """Up and down sweeps of one case over ``points`` (in speed order) on one stiffness table: a row per
    run, with the compared quantities, the periodicity and the Poincaré spread of δ over its p2p."""
    from ..config.convert import gear_pair_spec
    from ..geometry import mesh_geometry
    from .sweep import run_point

    geom = mesh_geometry(gear_pair_spec(points[0]["dynamics"]["gear_pair"]))
    rows = []
    for direction, order in (("up", range(len(points))), ("down", range(len(points) - 1, -1, -1))):
        y0 = None
        for i in order:
            row, sec, y0 = run_point(table, geom, points[i], y0)
            delta = sec["delta_m"].to_numpy(dtype=float)
            p2p = float(row["delta_m_p2p"])
            rows.append({"direction": direction, "index": i, "mesh_frequency_Hz": float(speeds_Hz[i]),
                         **{c: float(row[c]) for c, _ in QUANTITIES}, "periodicity": row["periodicity"],
                         "settle_spread": float(np.ptp(delta)) / p2p if delta.size and p2p > 0 else np.nan})
    return pd.DataFrame(rows)


def fold_free_indices(branches: pd.DataFrame) -> list[int]:
    """Grid indices away from the folds (module docstring): one period-1 branch at the point and both
    neighbours, for every case and table in ``branches`` (columns ``case``, ``table`` besides those of
    :func:`sweep_branches`)."""
    ok = None
    for _, b in branches.groupby(["case", "table"], sort=True):
        up = b[b["direction"] == "up"].set_index("index").sort_index()
        down = b[b["direction"] == "down"].set_index("index").sort_index()
        one = ((np.abs(up["delta_m_p2p"] - down["delta_m_p2p"]) <= HYSTERESIS_TOL * up["delta_m_p2p"])
               & (up["periodicity"] == "period-1") & (down["periodicity"] == "period-1")).to_numpy()
        ok = one if ok is None else ok & one
    if ok is None:
        return []
    return [i for i in range(1, len(ok) - 1) if ok[i - 1] and ok[i] and ok[i + 1]]


def pick_evenly(indices: list[int], n: int = N_SPEEDS) -> list[int]:
    """``n`` of ``indices`` evenly spread over the list (all of them if there are no more)."""
    if len(indices) <= n:
        return list(indices)
    return [indices[int(k)] for k in np.round(np.linspace(0, len(indices) - 1, n)).astype(int)]


def speed_effects(branches: pd.DataFrame, reference: str, moduli: Mapping[str, float], picks: list[int],
                  rtol: float) -> pd.DataFrame:
    """The coating's effect under both models at the picked grid indices (module docstring)."""
    from ..report.models import agreement

    up = branches[branches["direction"] == "up"].set_index(["case", "table", "index"])

    def value(case, table, i, col):
        r = up.loc[(case, table, i)]
        return float(r[col]), (rtol + float(r["settle_spread"])) * abs(float(r[col]))

    rows = []
    for i in picks:
        f_Hz = float(up.loc[(reference, "builtin", i), "mesh_frequency_Hz"])
        for col, what in QUANTITIES:
            for case in [c for c in moduli if c != reference]:
                eff = {}
                for table in TABLES:
                    v, u = value(case, table, i, col)
                    v0, u0 = value(reference, table, i, col)
                    eff[table] = (100.0 * (v - v0) / abs(v0), 100.0 * (u + u0) / abs(v0))
                b, ub = eff["builtin"]
                f, uf = eff["fe"]
                uf += abs(eff["fe_refined"][0] - f)  # the FE mesh's part: the effect's change under refinement
                rows.append({"mesh_frequency_Hz": f_Hz, "quantity": what, "column": col,
                             "E_c_GPa": float(moduli[case]), "builtin_effect_pct": b, "builtin_effect_unc_pct": ub,
                             "fe_effect_pct": f, "fe_effect_unc_pct": uf,
                             "difference_over_fe_effect": (b - f) / abs(f) if f else float("nan"),
                             "agreement": agreement(b, ub, f, uf)})
    return pd.DataFrame(rows, columns=list(EFFECT_COLUMNS))


def run_series_branches(spec: str | Mapping, out_path: str | Path) -> Path:
    """One case of a further series swept up and down on its three tables (one job per case).

    ``spec``: ``case``, ``points`` (the case's, :func:`coatgear.config.sweeps.series_speed_points`),
    ``mesh_frequency_Hz``, and ``tables``: ``{"builtin": path, "fe": path}`` (the FE path an FE twin's
    stiffness table, with its refined values)."""
    from .fe_twins import refined_table

    spec = as_params(spec)
    fe, fe_meta = io.read_table(spec["tables"]["fe"])
    tables = {"builtin": io.read_table(spec["tables"]["builtin"])[0], "fe": fe, "fe_refined": refined_table(fe, fe_meta)}
    parts = []
    for name in TABLES:
        b = sweep_branches(tables[name], spec["points"], spec["mesh_frequency_Hz"])
        parts.append(b.assign(case=spec["case"], table=name))
        logger.info(f"  {spec['case']}, {name} table: {len(b)} runs, δ p2p {b['delta_m_p2p'].min():.4g}–"
                    f"{b['delta_m_p2p'].max():.4g} m")
    return io.write_table(pd.concat(parts, ignore_index=True), out_path,
                          {"stage": "series_branches", "case": spec["case"], "coatgear_version": __version__})


def run_series_speeds(spec: str | Mapping, branch_paths: list, effects_path: str | Path,
                      branches_path: str | Path) -> Path:
    """Pick the speeds away from the folds from the series' branches (:func:`run_series_branches`, one file
    per case) and write the effects there (``effects_path``) and every run (``branches_path``).

    ``spec``: ``reference`` (the series' uncoated case), ``moduli`` (case -> E_c in GPa), ``mesh_frequency_Hz``
    and ``rtol``."""
    spec = as_params(spec)
    speeds = spec["mesh_frequency_Hz"]
    branches = pd.concat([io.read_table(p)[0] for p in branch_paths], ignore_index=True)
    free = fold_free_indices(branches)
    picks = pick_evenly(free)
    logger.info(f"  {len(free)} of {len(speeds)} speeds away from the folds; compared at "
                + ", ".join(f"{speeds[i]:g}" for i in picks) + " Hz")
    effects = speed_effects(branches, spec["reference"], spec["moduli"], picks, float(spec["rtol"]))
    counts = effects["agreement"].value_counts().sort_index()
    logger.info("  models: " + ", ".join(f"{v} {n}" for v, n in counts.items()))
    meta = {"stage": "series_speeds", "reference": spec["reference"], "coatgear_version": __version__,
            "fold_free_mesh_frequency_Hz": [float(speeds[i]) for i in free], "hysteresis_tol": HYSTERESIS_TOL,
            "n_speeds": N_SPEEDS}
    io.write_table(branches, branches_path, meta)
    return io.write_table(effects, effects_path, meta)
