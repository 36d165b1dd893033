"""Report stage: the claims table and the self-contained report.html."""

from __future__ import annotations

import datetime as _dt
import os
import subprocess
from pathlib import Path
from typing import Mapping, Sequence

from .. import io
from ._spec import as_params
from .job import logger


def git_commit(where: str | Path) -> str | None:
    """The commit of the git checkout holding ``where`` ('… (with local changes)' if dirty), or None."""
    try:
        run = lambda *a: subprocess.run(["git", "-C", str(where), *a], capture_output=True, text=True,  # noqa: E731
                                        timeout=10, check=True).stdout.strip()
        commit = run("rev-parse", "HEAD")
        dirty = run("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{commit} (with local changes)" if dirty else commit


def read_stage_logs(logs_dir: Path) -> list[tuple[str, str]]:
    """(stage, text) of every job log under ``logs_dir`` (``<rule>/<key>.log`` or ``<rule>.log``)."""
    out = []
    for path in sorted(logs_dir.rglob("*.log")):
        rel = path.relative_to(logs_dir)
        stage = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        try:
            out.append((stage, path.read_text(encoding="utf-8", errors="replace")))
        except OSError:
            continue
    return out


def run_details(html_path: Path) -> dict:
    """Run date, git commit of the coatgear source (if in a checkout) and time per stage."""
    from ..report.runinfo import stage_times

    details = {"run date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}
    commit = git_commit(Path(__file__).resolve().parent)
    if commit:
        details["git commit"] = commit
    details["stage times"] = stage_times(read_stage_logs(html_path.parent / "logs"))
    return details


def run_report(summary_path: str | Path, figures: Sequence[tuple[str, str]], sweep_points: Mapping[str, str],
               reference: str | Mapping, provenance: str | Mapping, html_path: str | Path,
               claims_path: str | Path, fe_comparison: str | Path | None = None,
               fe_figures: Sequence[tuple[str, str]] = (), sweep_references: Mapping[str, str] | None = None,
               stresses: str | Mapping | None = None, friction: str | Mapping | None = None,
               fe_summary: str | Path | None = None, fe_reference: str | Mapping | None = None,
               series_speeds: Sequence[str | Path] = (), fe_stresses: str | Path | None = None,
               fe_stress_figures: Sequence[tuple[str, str]] = ()) -> Path:
    """Judge the paper's claims on the summary; write them (Parquet) and the report (HTML).

    ``figures``: (PNG path, title) in the order shown; ``sweep_points``: sweep name ->
    its points table (summarised in a few lines and linked with its Poincaré table);
    ``reference``: the reference case's ``name``, ``support_stiffness_N_per_m``,
    ``friction_coefficient`` and the coating ``series`` the trends are judged on;
    ``provenance``: case keys and the resolved config. The run date, git commit and time
    per stage (from the job logs in ``<html dir>/logs``) go into the HTML only.
    ``fe_comparison`` / ``fe_figures``: the FE-validation table and (PNG path, title) (job inputs),
    shown in their own section, or None / () (docs/fe.md §5). ``stresses``: the coating-stress tables
    (``cases``: case → path, ``sweeps``: sweep → path), ``figures`` ((PNG path, title)) and the cases
    ``without_model``, shown in the section "Coating stresses" (docs/stresses.md), or None. ``sweep_references``: sweep name ->
    the case its other cases' changes are summarised against (its uncoated case), if any. ``friction``: sweep
    name -> its ``points`` table, ``reference`` and ``coated`` case, each case's μ (``case_mu``) and its
    ``figures`` ((PNG path, title)), for the section "Modulus or friction" (report/friction.py); only the
    friction sweeps that have been computed (job inputs), or empty. ``fe_summary``: the FE twins'
    summary (the coating series on FE stiffness, stages/fe_twins.py) and ``fe_reference`` its
    reference case ``name`` and ``series``, or None: with them every claim is judged under both
    stiffness models (:func:`coatgear.report.claims.merge_model_verdicts`) and the FE section
    compares the coating's effect under the two (:mod:`coatgear.report.models`). ``series_speeds``: each
    further series' comparison of the two across speed (stages/series_speeds.py), shown in the FE section.
    ``fe_stresses``: the gear FE model's coating stresses against the analytic ones (stages/fe_stresses.py),
    shown in the FE section with ``fe_stress_figures`` ((PNG path, title)), or None.
    """
    from ..report.claims import claims_from_summary
    from ..report.html import provenance_info, render_report
    from ..report.sweeps import sweep_summary

    ref, prov = as_params(reference), as_params(provenance)
    html_path = Path(html_path)
    summary, _ = io.read_table(summary_path)
    claims = claims_from_summary(summary, ref["name"], ref["series"], ref["support_stiffness_N_per_m"],
                                 ref["friction_coefficient"])
    fe_twins = None
    if fe_summary is not None:
        from ..report.claims import merge_model_verdicts

        fe_ref = as_params(fe_reference)
        fe_twins = io.read_table(fe_summary)[0]
        claims = merge_model_verdicts(claims, claims_from_summary(
            fe_twins, fe_ref["name"], fe_ref["series"], ref["support_stiffness_N_per_m"], ref["friction_coefficient"]))
    io.write_table(claims, claims_path, {"stage": "report", "reference_case": ref["name"]})
    counts = claims["verdict"].value_counts().sort_index()
    logger.info("  verdicts: " + ", ".join(f"{v} {n}" for v, n in counts.items()))
    pngs = [(title, Path(png).read_bytes()) for png, title in figures]
    ordered = summary.sort_values(["E_c_GPa", "coating_thickness_um", "case"], kind="mergesort")
    labels = dict(zip(ordered["case"], ordered["label"]))
    sweeps = []
    for name, path in sorted(sweep_points.items()):
        points, _ = io.read_table(path)
        tables = [Path(path), Path(path).with_name("poincare.parquet")]
        links = [(t.name, os.path.relpath(t, html_path.parent).replace(os.sep, "/")) for t in tables if t.exists()]
        sweeps.append((sweep_summary(name, points, labels, (sweep_references or {}).get(name)), links))
    series_section = None
    if ref.get("further_series"):
        from ..report.series import series_effects, series_html

        effects = series_effects(summary, {ref["name"]: ref["series"]["cases"], **ref["further_series"]})
        series_section = series_html(effects, ref["name"], labels)
    fe_section = None
    if fe_comparison is not None:
        from ..report.html import fe_validation_html

        fe_pngs = [(title, Path(png).read_bytes()) for png, title in fe_figures]
        fe_section = fe_validation_html(io.read_table(fe_comparison)[0], fe_pngs)
        if fe_twins is not None:
            from ..report.models import model_effects, model_effects_html

            effects = model_effects(summary, ref["series"]["cases"], ref["name"], fe_twins,
                                    fe_ref["series"]["cases"], fe_ref["name"])
            fe_section += "\n" + model_effects_html(effects)
            for further, twins in fe_ref.get("further_series", {}).items():  # the pair as made
                effects = model_effects(summary, ref["further_series"][further], further, fe_twins, twins["cases"],
                                        twins["reference"])
                fe_section += "\n" + model_effects_html(effects, series=further)
        for path in series_speeds:
            from ..report.models import speed_effects_html

            table, meta = io.read_table(path)
            fe_section += "\n" + speed_effects_html(table, meta["reference"], meta["fold_free_mesh_frequency_Hz"])
        if fe_stresses is not None:
            from ..report.fe_stresses import fe_stresses_html

            twin_labels = {} if fe_twins is None else dict(zip(fe_twins["case"], fe_twins["label"]))
            stress_pngs = [(title, Path(png).read_bytes()) for png, title in fe_stress_figures]
            fe_section += "\n" + fe_stresses_html(io.read_table(fe_stresses)[1]["summary"], twin_labels, stress_pngs)
    stress_section = None
    if stresses:
        from ..report.stresses import stresses_html

        st = as_params(stresses)
        dyn = dict(zip(summary["case"], summary["dynamic_factor"])) if "dynamic_factor" in summary.columns else {}
        order = [c for c in ordered["case"] if c in st["cases"]]  # the case table's order: by E_c, thickness
        case_sums = {c: io.read_table(st["cases"][c])[1]["summary"] for c in order}
        sweep_tables = {n: io.read_table(p)[0] for n, p in st["sweeps"].items()}
        figs = [(title, Path(png).read_bytes()) for png, title in st["figures"]]
        all_labels = dict(zip(summary["case"], summary["label"]))
        stress_section = stresses_html(case_sums, all_labels, dyn, sweep_tables, figs, st.get("without_model", ()))
    friction_sections = []
    for name, fr in sorted((as_params(friction) if friction else {}).items()):
        from ..report.friction import (coating_friction_answer, coating_friction_html, friction_answer,
                                       friction_html, friction_unanswered_html)

        points, _ = io.read_table(fr["points"])
        figs = [(title, Path(png).read_bytes()) for png, title in fr["figures"]]
        by_factor = fr.get("parameter") == "friction_coating_factor"
        try:
            if by_factor:
                answer = coating_friction_answer(points, io.read_table(fr["poincare"])[0], fr["reference"],
                                                 fr["coated"], fr["rtol"])
            else:
                answer = friction_answer(points, summary, fr["reference"], fr["coated"], fr["case_mu"])
        except ValueError as exc:  # a grid without the two levels compared: say so, and still show the figure
            logger.warning(f"  modulus or friction ({name}): {exc}")
            friction_sections.append(friction_unanswered_html(name, str(exc), figures=figs))
            continue
        logger.info(f"  modulus or friction ({name}): " + "; ".join(f"{r.quantity}: {r.larger}"
                                                                     for r in answer.itertuples()))
        if by_factor:
            friction_sections.append(coating_friction_html(name, answer, labels, fr["reference"], fr["coated"],
                                                           fr["model"], figures=figs))
        else:
            friction_sections.append(friction_html(name, answer, labels, fr["reference"], fr["coated"],
                                                   fr["case_mu"][fr["reference"]], figures=figs))
    text = render_report(claims, pngs, provenance_info(prov["case_keys"], prov["config"]), summary=summary,
                         sweeps=sweeps, run=run_details(html_path), fe_section=fe_section,
                         stress_section=stress_section, friction_section="\n".join(friction_sections) or None,
                         series_section=series_section)
    return io.write_text(text, html_path)
