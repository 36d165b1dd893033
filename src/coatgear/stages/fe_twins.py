"""FE twins: the coating series again on FE stiffness, for the report's verdicts under both models.

Part of ``snakemake -j2 fe_validation`` (docs/fe.md §6). Each twin (``<case>@fe``,
:func:`coatgear.config.plan.plan_fe_twins`) runs through the ordinary keyed stiffness,
dynamics and analysis jobs. :func:`run_fe_twin_summary` then writes their summary table, with
one addition the ordinary summary does not need: the FE table's own discretisation error,
carried into every response metric.

Why: a response metric's ``_unc`` is the integrator's (rtol/10, or the orbit at rtol/10 and
rtol/100). On the built-in table that is the whole numerical error worth counting; on an FE
table the mesh is the larger one (|k_h − k_h/2| is 0.3 % of the mean and 5–7 % at the sharp tip
corner, docs/fe.md §4), and the coating's effect on the response is 0.1–3 %. So each twin's
dynamics and analysis are rerun, in-process, on the 2× refined table the stiffness job already
computed (its ``resolution_per_position.refined`` metadata), and each metric's uncertainty
becomes u_integrator + |m(k_h) − m(k_h/2)|, the same |h − h/2| convention as the table's own.
The refined values are kept too (``<column>_refined``), for the uncertainty of a coating effect.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Mapping

import numpy as np

from .. import io
from .._version import __version__
from ..stiffness.table import OWN_COLUMNS
from ._spec import as_params
from .job import logger


class FETwinError(ValueError):
    """A twin's stiffness table lacks the refined mesh's values its uncertainty needs."""


def refined_table(table, meta: Mapping):
    """The FE table on its 2× refined mesh, from the stiffness job's metadata: k_mesh replaced by
    the refined values, each pair's share of it kept (the paper's mesh model reads k_mesh only), and
    the pairs' own stiffness (the per-pair model's, a modified pair's table) by their refined values."""
    try:
        k_fine = np.asarray(meta["resolution_per_position"]["refined"]["k_mesh_N_per_m"], dtype=float)
    except (KeyError, TypeError):
        raise FETwinError("the stiffness table has no refined FE values (resolution_per_position.refined): "
                          "is it an FE table of this version?") from None
    k = table["k_mesh_N_per_m"].to_numpy(dtype=float)
    if k_fine.shape != k.shape:
        raise FETwinError(f"the refined FE values have {k_fine.size} positions, the table {k.size}")
    ratio = k_fine / k
    fine = table.copy()
    refined = meta["resolution_per_position"]["refined"]
    for col in [c for c in fine.columns if c.startswith("k_pair") and c.endswith("_N_per_m")]:
        # the pairs' own stiffness (a modified pair's FE table) is refined values of its own
        fine[col] = (np.asarray(refined[col], dtype=float) if col in OWN_COLUMNS
                     else fine[col].to_numpy(dtype=float) * ratio)
    fine["k_mesh_N_per_m"] = k_fine
    return fine


def _refined_metrics(twin: Mapping, fine_table, s_meta: Mapping, work: Path):
    """The twin's metrics row on its refined FE table: its dynamics and analysis stages, in ``work``."""
    from .analysis import run_analysis
    from .dynamics import run_dynamics
    from .store import DYNAMICS_PRODUCTS

    stiffness = io.write_table(fine_table, work / "stiffness.parquet",
                               {k: v for k, v in s_meta.items() if k != "resolution_per_position"})
    dyn = {p: work / f"{p}.parquet" for p in DYNAMICS_PRODUCTS}
    run_dynamics(twin["dynamics_spec"], "refined", stiffness, dyn, cases=f"{twin['name']} (refined FE table)")
    out = {"metrics": work / "metrics.parquet"}
    run_analysis(twin["analysis_spec"], "refined", {**dyn, "stiffness": stiffness}, out)
    return io.read_table(out["metrics"])[0]


def stiffness_uncertainty(metrics, refined, uncertainty: Mapping) -> dict:
    """u_integrator + |m_h − m_h/2| for every metric that has an uncertainty (``<column>_unc``)."""
    out = {}
    for col, u in uncertainty.items():
        m = col.removesuffix("_unc")
        if m in metrics.columns and m in refined.columns:
            diff = abs(float(metrics[m].iloc[0]) - float(refined[m].iloc[0]))
            out[col] = float(u) + diff if np.isfinite(diff) else float("nan")
        else:
            out[col] = float(u)
    return out


def refined_columns(metrics, refined, table_refined) -> dict:
    """``<column>_refined``: each metric with an uncertainty, and each mesh-stiffness statistic, on the
    refined FE table. The report's comparison of the models takes a coating *effect*'s FE uncertainty
    from these (its change under refinement), since the mesh's errors of two cases largely cancel in
    their difference (report/models.py)."""
    from ..stiffness.table import mesh_stiffness_statistics

    out = {f"{c.removesuffix('_unc')}_refined": float(refined[c.removesuffix("_unc")].iloc[0])
           for c in metrics.columns if c.endswith("_unc") and c.removesuffix("_unc") in refined.columns}
    out.update({f"{k}_refined": float(v) for k, v in mesh_stiffness_statistics(table_refined).items()})
    return out


def run_fe_twin_summary(cases: str | Mapping, out_path: str | Path) -> Path:
    """The FE twins' summary table (the summary stage's columns), their metrics' uncertainties
    including the FE mesh's (module docstring). ``cases[name]`` holds what the summary stage's
    entries hold, plus the twin's ``dynamics_spec`` and ``analysis_spec``."""
    from ..report.summary import summary_row, summary_table
    from .summary import iso_reference

    cases = as_params(cases)
    rows = []
    for name, c in cases.items():
        metrics, _ = io.read_table(c["metrics"])
        table, s_meta = io.read_table(c["stiffness"])
        fine_table = refined_table(table, s_meta)
        with tempfile.TemporaryDirectory(prefix="coatgear-fe-twin-") as tmp:
            refined = _refined_metrics({"name": name, **c}, fine_table, s_meta, Path(tmp))
        fine = refined_columns(metrics, refined, fine_table)
        integrator = {col: float(metrics[col].iloc[0]) for col in metrics.columns if col.endswith("_unc")}
        unc = stiffness_uncertainty(metrics, refined, integrator)
        for col in ("dynamic_factor", "delta_m_p2p", "W_N_p2p"):
            if f"{col}_unc" in unc:
                logger.info(f"  {name}: {col} {float(metrics[col].iloc[0]):.8g} ± {unc[col + '_unc']:.2g} "
                            f"(refined FE table: {float(refined[col].iloc[0]):.8g})")
        rows.append({**summary_row({"name": name, **c}, metrics, table, iso_reference(c["stiffness_params"]),
                                   s_meta.get("resolution"), unc), **fine})
    return io.write_table(summary_table(rows), out_path,
                          {"stage": "fe_twins", "cases": list(cases), "coatgear_version": __version__,
                           "uncertainty": "integrator + |m(k_h) - m(k_h/2)| of the FE table (docs/fe.md section 6)"})
