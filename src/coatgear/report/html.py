"""The self-contained report.html: claims with verdicts, figures, tables and provenance.

A single file (figures embedded as base64 PNG, no scripts, no external resources; the
full sweep tables are linked as Parquet files beside it). Everything that depends on the
run rather than on the inputs (run date, git commit, wall time per stage) sits in one
block between :data:`RUN_BEGIN` and :data:`RUN_END`; :func:`strip_run_details` removes it,
and the rest of the page is the same bytes for the same inputs.

Tables are in engineering units (µm, N, N/µm, kHz, %) with readable headers; a value
with a numerical uncertainty is shown as value ± uncertainty, the uncertainty to two
significant digits and the value to the same decimal place, by the one digits rule of
:mod:`coatgear.numbers` (rows with the decimals that show their cases' resolved differences).
"""

from __future__ import annotations

import base64
import html
import json
import math
import platform
import re
from importlib import metadata as importlib_metadata
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .._version import __version__
from ..io import _jsonable
from ..numbers import format_given, format_row, is_roundoff, unit_text
from .claims import CLAIM_COLUMNS, VERDICTS
from .sweeps import SweepSummary

# --------------------------------------------------------------------------- provenance
def _version(dist: str) -> str:
    try:
        return importlib_metadata.version(dist)
    except importlib_metadata.PackageNotFoundError:
        return "not installed"


#: Distributions whose versions the provenance lists.
PACKAGES = ("numpy", "scipy", "numba", "pandas", "pyarrow", "matplotlib", "snakemake", "gmsh", "scikit-fem")


def provenance_info(case_keys: Mapping[str, str], config: Mapping, extra: Mapping | None = None) -> dict:
    """The provenance mapping render_report expects: versions, case keys, resolved config."""
    info = {"coatgear version": __version__, "Python": platform.python_version()}
    for dist in PACKAGES:
        info[dist] = _version(dist)
    info["case keys"] = dict(case_keys)
    info.update(dict(extra or {}))
    info["resolved config"] = dict(config)
    return info


# --------------------------------------------------------------------------- HTML
CSS = """
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;
color:#111;line-height:1.4}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.5em 0;font-size:.85em}
th,td{border:1px solid #ccc;padding:.3em .5em;vertical-align:top;text-align:left}
th{background:#f2f2f2}
.verdict{font-weight:bold;white-space:nowrap}
.reproduced{background:#d9f2d9}.partly{background:#fff0c2}.not-reproduced{background:#f8d0d0}
.not-resolved{background:#e3ecf7}.not-applicable{background:#e6e6e6}.model-dependent{background:#ecdcf5}
.by-model{display:block;font-weight:normal;font-size:.85em;white-space:normal}
.resolution{font-size:.9em;color:#333}
figure{margin:1.5em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.9em;color:#333}
pre{background:#f7f7f7;border:1px solid #ddd;padding:.7em;overflow-x:auto;font-size:.8em}
.scroll{overflow-x:auto}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
th.unit,td.unit{color:#444;white-space:nowrap}
.sweep ul{margin:.3em 0 .8em 0}.sweep li{margin:.15em 0}
.note{font-size:.9em;color:#333}
nav.contents{font-size:.9em}nav.contents h2{margin-top:1em}nav.contents ol{font-size:.95em}
details{margin:.5em 0}summary{cursor:pointer;font-weight:bold}
""".strip()

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _e(text) -> str:
    return html.escape(str(text), quote=True)


_SUBSCRIPT = re.compile(r"(?<![\w.])([A-Za-z])_([A-Za-z0-9]{1,3})\b")
_UNCOATED = re.compile(r"^E_c\s*=\s*E_s\b")


def _t(text) -> str:
    """Escaped text with plain subscripts (E_c, x_p, r_bp) typeset as HTML: E<sub>c</sub>."""
    return _SUBSCRIPT.sub(r"\1<sub>\2</sub>", _e(text))


def label_html(label) -> str:
    """A case label for a table head: subscripts typeset; 'E_c = E_s = 210 GPa' reads as uncoated."""
    text = str(label)
    if _UNCOATED.match(text) and "uncoated" not in text.lower():
        return f"uncoated ({_t(text)})"
    return _t(text)


def _fmt_cell(v) -> str:
    if isinstance(v, (float, np.floating)):
        return "—" if not np.isfinite(v) else f"{float(v):.6g}"
    return str(v)


def _finite(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and math.isfinite(v)


#: The rows of the report's case table: (summary column, quantity (HTML), unit, factor from SI).
#: Each column's ``<column>_unc`` (if present) is shown as ±.
CASE_ROWS = (
    ("E_c_GPa", "Coating modulus E<sub>c</sub>", "GPa", 1.0),
    ("coating_thickness_um", "Coating thickness t<sub>c</sub>", "µm", 1.0),
    ("stiffness_source", "Stiffness model", "", None),
    ("k_mesh_mean_N_per_m", "Mesh stiffness, mean", "N/µm", 1e-6),
    ("k_mesh_p2p_N_per_m", "Mesh stiffness, peak-to-peak", "N/µm", 1e-6),
    ("k_single_max_over_iso_c_prime", "Single-pair maximum / ISO 6336-1 c′", "1", 1.0),
    ("k_mean_over_iso_c_gamma_alpha", "Mean / ISO 6336-1 c<sub>γα</sub>", "1", 1.0),
    ("mesh_frequency_Hz", "Mesh frequency f<sub>m</sub>", "kHz", 1e-3),
    ("delta_m_mean", "DTE δ, mean", "µm", 1e6),
    ("delta_m_p2p", "DTE δ, peak-to-peak", "µm", 1e6),
    ("f_delta_m_mean", "Mesh deflection f(δ), mean", "µm", 1e6),
    ("x_p_m_p2p", "Pinion x<sub>p</sub> (OLOA), peak-to-peak", "µm", 1e6),
    ("y_p_m_mean", "Pinion y<sub>p</sub> (LOA), mean", "µm", 1e6),
    ("y_p_m_p2p", "Pinion y<sub>p</sub> (LOA), peak-to-peak", "µm", 1e6),
    ("W_N_mean", "Mesh force W, mean", "N", 1.0),
    ("W_N_p2p", "Mesh force W, peak-to-peak", "N", 1.0),
    ("dynamic_factor", "Dynamic factor W<sub>max</sub>/W<sub>0</sub>", "1", 1.0),
    ("friction_power_W", "Tooth friction power P<sub>f</sub>", "W", 1.0),
    ("friction_loss_percent", "P<sub>f</sub> / transmitted power", "%", 1.0),
    ("frac_teeth_apart", "Time with the teeth apart", "%", 100.0),
    ("delta_periodicity", "Periodicity of δ", "", None),
    ("settled", "Steady state reached", "", None),
    ("f_damped_1_Hz", "Damped mesh mode f<sub>d</sub> (linearised)", "kHz", 1e-3),
    ("zeta_damped_1", "Its damping ratio ζ", "%", 100.0),
    ("f_frf_peak_Hz", "Peak of |δ/e| (linearised)", "kHz", 1e-3),
)


#: Rows that are inputs of a case (or fixed by them): written as given, with no ± and no padding digits.
GIVEN_ROWS = frozenset({"E_c_GPa", "coating_thickness_um", "mesh_frequency_Hz"})


def _case_order(summary: pd.DataFrame) -> pd.DataFrame:
    """Rows by coating modulus, then thickness, then name (the figures' order)."""
    keys = [c for c in ("E_c_GPa", "coating_thickness_um", "case") if c in summary.columns]
    return summary.sort_values(keys, kind="mergesort") if keys else summary


def cases_html(summary: pd.DataFrame) -> str:
    """The summary as one table: a row per quantity (engineering units), a column per case."""
    summary = _case_order(summary)
    names = summary["label"] if "label" in summary.columns else summary["case"]
    head = ('<th>Quantity</th><th class="unit">Unit</th>'
            + "".join(f"<th>{label_html(n)}<br><code>{_e(c)}</code></th>" for n, c in zip(names, summary["case"])))
    rows = []
    for col, quantity, unit, factor in CASE_ROWS:
        if col not in summary.columns:
            continue
        if factor is None:
            cells = [f"<td>{_e(_fmt_cell(v))}</td>" for v in summary[col]]
        else:
            values = [float(v) * factor if _finite(v) else math.nan for v in summary[col]]
            uncs = ([float(u) * factor if _finite(u) else math.nan for u in summary[f"{col}_unc"]]
                    if f"{col}_unc" in summary.columns else [math.nan] * len(values))
            texts = [format_given(v) if col in GIVEN_ROWS or is_roundoff(v, u) else t  # inputs as written
                     for v, u, t in zip(values, uncs, format_row(values, uncs))]
            cells = [f'<td class="num">{_e(text)}</td>' for text in texts]
        rows.append(f'<tr><th>{quantity}</th><td class="unit">{_e(unit_text(unit))}</td>{"".join(cells)}</tr>')
    note = ('<p class="note">± is the numerical uncertainty of each value (its change when the solver tolerance '
            "is cut tenfold plus the local-error level the step controller admits; for the stiffness, its change "
            "when the phase grid is doubled), written to two significant digits, the value to the same decimal place; "
            "a row has the decimals that show every difference between its cases larger than their uncertainties. "
            "“exact” marks a value taken as given (a table's own value). "
            "Every column of every case is in <code>summary.parquet</code>.</p>")
    return (f'<div class="scroll"><table class="cases"><thead><tr>{head}</tr></thead><tbody>\n'
            + "\n".join(rows) + "\n</tbody></table></div>\n" + note)


def sweeps_html(sweeps: Sequence[tuple[SweepSummary, Sequence[tuple[str, str]]]]) -> str:
    """Each sweep as a few lines, with links (relative to the report) to its full tables."""
    parts = []
    for summary, links in sweeps:
        items = "".join(f"<li>{_t(line)}</li>" for line in summary.lines)
        hrefs = ", ".join(f'<a href="{_e(href)}">{_e(text)}</a>' for text, href in links)
        parts.append(f'<div class="sweep"><h3>Sweep {_e(summary.name)}</h3><ul>{items}</ul>'
                     + (f"<p>Full tables: {hrefs}.</p>" if hrefs else "") + "</div>")
    return "\n".join(parts)


#: The run-dependent block of the page (run date, commit, stage times) is between these.
RUN_BEGIN = "<!-- coatgear: run details -->"
RUN_END = "<!-- coatgear: end of run details -->"


def strip_run_details(text: str) -> str:
    """The page without its run-dependent block: equal for equal inputs."""
    return re.sub(re.escape(RUN_BEGIN) + ".*?" + re.escape(RUN_END), "", text, flags=re.S)


def run_html(run: Mapping) -> str:
    """The run details: scalars as a table; ``stage times`` (rows of stage, jobs, wall s, CPU s)."""
    items = [f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in run.items() if k != "stage times"]
    out = [RUN_BEGIN, f"<table><tbody>{''.join(items)}</tbody></table>"]
    times = run.get("stage times") or []
    if times:
        rows = "".join(f'<tr><td>{_e(stage)}</td><td class="num">{n}</td><td class="num">{wall:.1f}</td>'
                       f'<td class="num">{cpu:.1f}</td></tr>' for stage, n, wall, cpu in times)
        total_wall, total_cpu = sum(t[2] for t in times), sum(t[3] for t in times)
        out.append("<h3>Time per stage</h3><table><thead><tr><th>Stage (rule)</th><th>Jobs</th><th>Wall (s)</th>"
                   f"<th>CPU (s)</th></tr></thead><tbody>{rows}<tr><th>all jobs</th><td></td>"
                   f'<td class="num">{total_wall:.1f}</td><td class="num">{total_cpu:.1f}</td></tr></tbody></table>'
                   '<p class="note">Summed over the job logs in <code>results/logs/</code> (the last line of each '
                   "log). A job that was not rerun keeps the time of the run that made its output; the report job "
                   "itself is not counted. Jobs ran in parallel, so the wall times add up to more than the "
                   "run took.</p>")
    out.append(RUN_END)
    return "\n".join(out)


def _claims_html(claims: pd.DataFrame) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in ("Claim", "Paper", "Computed", "Resolution", "Verdict",
                                                  "Explanation", "Cases"))
    rows = []
    for r in claims.itertuples(index=False):
        cls = str(r.verdict).replace(" ", "-")
        # judged under both stiffness models (claims.merge_model_verdicts): each model's verdict below
        by_model = "".join(f'<span class="by-model">{_e(v)}</span>' for v in str(r.verdicts).split("; ")) \
            if isinstance(getattr(r, "verdicts", None), str) else ""
        rows.append(f'<tr><td>{_t(r.claim)}</td><td>{_t(r.paper_value)}</td><td>{_t(r.computed_value)}</td>'
                    f'<td class="resolution">{_t(r.resolution)}</td>'
                    f'<td class="verdict {_e(cls)}">{_e(r.verdict)}{by_model}</td><td>{_t(r.explanation)}</td>'
                    f'<td>{_e(r.cases)}</td></tr>')
    return f'<table class="claims"><thead><tr>{head}</tr></thead><tbody>\n' + "\n".join(rows) + "\n</tbody></table>"


def _verdict_counts_html(claims: pd.DataFrame) -> str:
    counts = claims["verdict"].value_counts()
    items = "".join(f'<li><span class="verdict {v.replace(" ", "-")}">{_e(v)}</span>: {int(counts.get(v, 0))}</li>'
                    for v in VERDICTS if v != "model-dependent" or "verdicts" in claims.columns)
    return f"<ul>{items}</ul>"


def _figure_html(title: str, data: bytes, anchor: str = "") -> str:
    if not data.startswith(PNG_MAGIC):
        raise ValueError(f"figure {title!r}: not a PNG image")
    b64 = base64.b64encode(data).decode("ascii")
    at = f' id="{_e(anchor)}"' if anchor else ""
    return (f'<figure{at}><img alt="{_e(title)}" src="data:image/png;base64,{b64}">'
            f"<figcaption>{_e(title)}</figcaption></figure>")


_H2 = re.compile(r'<h2 id="([^"]+)">(.*?)</h2>')


def _contents_html(parts: Sequence[str], figure_titles: Sequence[str]) -> str:
    """The table of contents: every section (its <h2 id>) in order, the figures listed under theirs."""
    items = []
    for part in parts:
        for anchor, heading in _H2.findall(part):
            sub = ""
            if anchor == "figures" and figure_titles:
                sub = "<ol>" + "".join(f'<li><a href="#figure-{i + 1}">{_e(t)}</a></li>'
                                       for i, t in enumerate(figure_titles)) + "</ol>"
            items.append(f'<li><a href="#{anchor}">{heading}</a>{sub}</li>')
    return f'<nav class="contents"><h2>Contents</h2><ul>{"".join(items)}</ul></nav>'


def _table_html(name: str, df: pd.DataFrame) -> str:
    head = "".join(f"<th>{_e(c)}</th>" for c in df.columns)
    body = "\n".join("<tr>" + "".join(f"<td>{_e(_fmt_cell(v))}</td>" for v in row) + "</tr>"
                     for row in df.itertuples(index=False))
    return (f"<h3>{_e(name)}</h3>\n<div class=\"scroll\"><table><thead><tr>{head}</tr></thead><tbody>\n"
            f"{body}\n</tbody></table></div>")


def _provenance_html(provenance: Mapping) -> str:
    items, blocks = [], []
    for key, value in provenance.items():
        if isinstance(value, (Mapping, list, tuple)):
            text = json.dumps(_jsonable(value), sort_keys=True, indent=2, ensure_ascii=False, allow_nan=True)
            n_lines = text.count("\n") + 1  # folded: the resolved config alone is some 400 lines
            blocks.append(f"<details><summary>{_e(key)} ({n_lines} lines of JSON)</summary>\n"
                          f"<pre>{_e(text)}</pre></details>")
        else:
            items.append(f"<tr><th>{_e(key)}</th><td>{_e(value)}</td></tr>")
    table = f"<table><tbody>{''.join(items)}</tbody></table>" if items else ""
    return table + "\n" + "\n".join(blocks)


def render_report(claims: pd.DataFrame, figures: Sequence[tuple[str, bytes]],
                  provenance: Mapping, tables: Mapping[str, pd.DataFrame] | None = None,
                  title: str = "coatgear: reproduction of Xiao et al., Coatings 2020", *,
                  summary: pd.DataFrame | None = None,
                  sweeps: Sequence[tuple[SweepSummary, Sequence[tuple[str, str]]]] = (),
                  run: Mapping | None = None, fe_section: str | None = None,
                  stress_section: str | None = None, friction_section: str | None = None,
                  series_section: str | None = None) -> str:
    """The report as one HTML string.

    ``claims``: output of :func:`.claims.paper_claims`; ``figures``: (title, PNG bytes) in
    the order shown; ``summary``: the cases' summary table, shown by :func:`cases_html`;
    ``sweeps``: (summary lines, [(link text, href)]) per sweep (:func:`sweeps_html`);
    ``tables``: further name -> DataFrame shown in full; ``provenance``: mapping shown as a
    table (scalars) and JSON blocks (mappings and lists, e.g. the case keys and the
    resolved config; see :func:`provenance_info`); ``run``: the run-dependent details
    (:func:`run_html`), the only part that is not a function of the inputs; ``fe_section`` and
    ``stress_section``, ``friction_section``, ``series_section`` (the coating on the pair as made,
    report/series.py): sections rendered by their own modules. Everything is HTML-escaped.
    """
    missing = [c for c in CLAIM_COLUMNS if c not in claims.columns]
    if missing:
        raise ValueError(f"claims table is missing columns {missing}")
    parts = [
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_e(title)}</title>", f"<style>\n{CSS}\n</style>", "</head>", "<body>",
        f"<h1>{_e(title)}</h1>",
        "<p>Source: Xiao, Fu, Luo, Shi, Kang, &ldquo;Nonlinear Dynamic Characteristic Analysis of a Coated "
        "Gear Transmission System&rdquo;, <i>Coatings</i> 10(1):39, 2020, doi:10.3390/coatings10010039. "
        "Each claim of the paper is set beside the value computed here; the verdict is derived from the "
        "numbers with the tolerances stated in <code>coatgear.report.claims</code>.</p>",
        '<h2 id="verdicts">Verdicts</h2>', _verdict_counts_html(claims),
        '<h2 id="claims">Paper claims and computed values</h2>', _claims_html(claims),
    ]
    if summary is not None:
        parts += ['<h2 id="cases">Cases</h2>', cases_html(summary)]
    if series_section:
        parts.append(series_section)
    if sweeps:
        parts += ['<h2 id="sweeps">Sweeps</h2>', sweeps_html(sweeps)]
    if friction_section:  # modulus or friction (report/friction.py), only when a friction sweep was computed
        parts.append(friction_section)
    if stress_section:  # the coating stresses (report/stresses.py, docs/stresses.md)
        parts.append(stress_section)
    parts += ['<h2 id="figures">Figures</h2>',
              *[_figure_html(t, p, f"figure-{i + 1}") for i, (t, p) in enumerate(figures)]]
    if fe_section:  # the FE validation (docs/fe.md §5), only when its tables are the job's inputs
        parts.append(fe_section)
    if tables:
        parts += ['<h2 id="tables">Tables</h2>', *[_table_html(n, df) for n, df in tables.items()]]
    parts += ['<h2 id="provenance">Provenance</h2>']
    if run:
        parts.append(run_html(run))
    parts += [_provenance_html(provenance), "</body>", "</html>"]
    body = parts.index("<body>") + 3  # after the title and the source
    parts.insert(body, _contents_html(parts[body:], [t for t, _ in figures]))
    return "\n".join(parts) + "\n"


FE_REPORT_COLUMNS = ("thickness_um", "E_c_GPa", "fe_mean_N_per_m", "builtin_mean_N_per_m", "fe_mean_effect_pct",
                     "builtin_mean_effect_pct", "fe_p2p_effect_pct", "builtin_p2p_effect_pct",
                     "fe_single_max_effect_pct", "builtin_single_max_effect_pct", "mean_effect_diff_over_fe_effect",
                     "builtin_over_fe_mean")


def fe_validation_html(comparison: pd.DataFrame, figures: Sequence[tuple[str, bytes]]) -> str:
    """The FE-validation section: the built-in model against the 2-D FE model (docs/fe.md §5).

    ``comparison``: the FE-validation stage's comparison table; ``figures``: (title, PNG bytes).
    """
    cols = [c for c in FE_REPORT_COLUMNS if c in comparison.columns]
    coated = comparison[comparison["fe_mean_effect_pct"].abs() > 0]  # E_c = E_s rows are the reference
    worst = coated["mean_effect_diff_over_fe_effect"].abs().max()
    return "\n".join([
        '<h2 id="fe-validation">FE validation of the built-in stiffness model</h2>',
        "<p>The paper validated its 3-D FE mesh stiffness against KISSsoft. Here the built-in analytical model "
        "is validated against the project's 2-D FE model of the coated pair (docs/fe.md); Fig. 5 above sets it "
        "against ISO 6336-1. "
        "Coating effect = change against the same model's uncoated pair (E<sub>c</sub> = E<sub>s</sub>, the "
        f"same FE mesh). Largest difference of the built-in effect on the mean from the FE effect: "
        f"{_e(f'{worst:.2f}')} of the FE effect.</p>",
        *[_figure_html(t, p) for t, p in figures],
        _table_html("FE against built-in", comparison[cols]),
    ])

