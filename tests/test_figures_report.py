"""Figures (written, deterministic bytes) and the HTML report (claims, verdicts, escaping).

Small synthetic inputs only: a period-1 response with three mesh harmonics run through
the analysis stage, and a smooth stiffness table.
"""

import html
import re

import numpy as np
import pandas as pd
import pytest

from coatgear.figures import paper as figures
from coatgear.report import claims as report
from coatgear.report.html import provenance_info, render_report
from coatgear.analysis import analyse_response
from coatgear.geometry import GearPairSpec, mesh_geometry
from coatgear.stiffness.table import table_from_pair_curve

SPP = 32
F_MESH = 400.0
CASES = {"Ec105": (105.0, 1.2, 3.50e8), "uncoated": (210.0, 1.0, 3.56e8), "Ec420": (420.0, 0.9, 3.61e8)}


def synthetic_response(scale: float, n_periods: int = 40, delta_mean_m: float = 16e-6) -> pd.DataFrame:
    """Period-1 response on the dynamics grid; amplitudes scale with ``scale``."""
    idx = np.arange(n_periods * SPP + 1)
    t = idx / (SPP * F_MESH)
    w = 2 * np.pi * F_MESH
    d = {"t_s": t, "mesh_phase": (idx % SPP) / SPP}
    for name, mean, a in (("x_p", 1e-6, 2e-6), ("y_p", -27e-6, 3e-6), ("x_g", 0.0, 1e-6),
                          ("y_g", 20e-6, 2e-6), ("u", 0.0, 1e-6), ("delta", delta_mean_m, 2e-6)):
        a *= scale
        d[f"{name}_m"] = mean + a * (np.sin(w * t) + 0.4 * np.sin(2 * w * t + 0.3) + 0.2 * np.sin(3 * w * t))
        d[f"{name}_dot_m_per_s"] = a * w * (np.cos(w * t) + 0.8 * np.cos(2 * w * t + 0.3) + 0.6 * np.cos(3 * w * t))
    d["f_delta_m"] = d["delta_m"] - 10e-6
    d["W_N"] = 1774.0 + 300.0 * scale * np.sin(w * t)
    d["contact_state"] = np.ones(idx.size, dtype=np.int8)
    d["n_pairs"] = np.where(d["mesh_phase"] < 0.36, 2, 1).astype(np.int8)
    return pd.DataFrame(d)


@pytest.fixture(scope="module")
def geom():
    return mesh_geometry(GearPairSpec())


@pytest.fixture(scope="module")
def products():
    out = {}
    for case, (_, scale, _) in CASES.items():
        # the DTE moves down as E_c rises
        resp = synthetic_response(scale, delta_mean_m=16e-6 * scale)
        out[case] = analyse_response(resp, SPP, F_MESH, 1774.0, transient_periods=8)
    return out


@pytest.fixture(scope="module")
def tables(geom):
    s = np.linspace(geom.s_start_m, geom.s_end_m, 201)
    x = (s - geom.s_start_m) / (geom.s_end_m - geom.s_start_m)
    return {case: table_from_pair_curve(geom, s, k - 1.5e8 + 1.2e8 * np.sin(np.pi * x), 90)
            for case, (_, _, k) in CASES.items()}


def with_uncertainty(df: pd.DataFrame, rel: float = 1e-7) -> pd.DataFrame:
    """Every numeric metric with a small numerical uncertainty ``<col>_unc`` (rel of its magnitude)."""
    out = df.copy()
    for col in df.columns:
        if col not in ("E_c_GPa",) and pd.api.types.is_float_dtype(df[col]):
            out[f"{col}_unc"] = rel * df[col].abs() + 1e-15
    return out


def x_p_peaks(steady: pd.DataFrame) -> dict:
    """The three largest spectral peaks of x_p (mesh order, amplitude), computed independently of the claims."""
    from coatgear.analysis import dominant_peaks

    peaks = dominant_peaks(steady["x_p_m"].to_numpy(), 1.0 / (SPP * F_MESH), F_MESH, n_peaks=3)
    return {**{f"x_p_m_peak{j + 1}_order": float(peaks["mesh_order"].iloc[j]) for j in range(3)},
            **{f"x_p_m_peak{j + 1}_amp": float(peaks["amplitude"].iloc[j]) for j in range(3)}}


@pytest.fixture(scope="module")
def summary(products):
    metrics = {c: p["metrics"].assign(**x_p_peaks(p["steady"])) for c, p in products.items()}
    return with_uncertainty(report.summary_table(metrics, {c: v[0] for c, v in CASES.items()}))


@pytest.fixture(scope="module")
def stiff_summary(tables):
    return with_uncertainty(report.stiffness_summary(tables, {c: v[0] for c, v in CASES.items()}))


def _all_figures(products, tables, out):
    labels = {c: f"$E_c$ = {v[0]:g} GPa" for c, v in CASES.items()}
    ref = products["uncoated"]
    steady = {c: p["steady"] for c, p in products.items()}
    paths = []
    paths += figures.fig5_stiffness_validation({"built-in": tables["uncoated"]},
                                               {"c_prime_N_per_m": 2.8e8, "c_gamma_alpha_N_per_m": 3.3e8},
                                               {"KISSsoft": tables["Ec420"]}, out / "fig5")
    paths += figures.fig6_stiffness_by_coating(tables, labels, out / "fig6")
    paths += figures.four_panel(ref["steady"], ref["poincare"], ref["spectrum"], "delta", "Uncoated: DTE",
                                out / "fig11")
    paths += figures.overlay_time(steady, "W_N", "Mesh force $W$", out / "fig13", labels=labels, reference="uncoated")
    summ = pd.concat([p["metrics"].assign(case=c) for c, p in products.items()], ignore_index=True)
    paths += figures.metrics_bars(summ, out / "bars", reference="uncoated")
    return paths


def png_dpi(path) -> int:
    """Resolution a PNG declares (its pHYs chunk), in dots per inch."""
    import struct

    data = path.read_bytes()
    i = data.index(b"pHYs")
    ppm_x, ppm_y, unit = struct.unpack(">IIB", data[i + 4:i + 13])
    assert unit == 1 and ppm_x == ppm_y
    return round(ppm_x * 0.0254)


@pytest.mark.slow
def test_figures_written_and_byte_identical(products, tables, tmp_path):
    first = _all_figures(products, tables, tmp_path / "a")
    second = _all_figures(products, tables, tmp_path / "b")
    assert [p.name for p in first] == [p.name for p in second]
    assert {p.suffix for p in first} == {".png", ".svg"}
    for a, b in zip(first, second):
        assert a.stat().st_size > 1000
        assert a.read_bytes() == b.read_bytes(), a.name
        assert png_dpi(a) == 300 if a.suffix == ".png" else a.stat().st_size < 1_000_000, a.name
    svg = (tmp_path / "a" / "fig11.svg").read_text()
    assert "<dc:date>" not in svg
    # no temporary files left behind
    assert not [p for p in (tmp_path / "a").iterdir() if p.name.startswith(".") and p.name != ".checksums"]
    assert sorted(p.name for p in (tmp_path / "a" / ".checksums").iterdir()) == sorted(f"{p.name}.json" for p in first)


def test_four_panel_rejects_unknown_signal(products, tmp_path):
    ref = products["uncoated"]
    with pytest.raises(ValueError, match="signal"):
        figures.four_panel(ref["steady"], ref["poincare"], ref["spectrum"], "theta", None, tmp_path / "x")


def test_claims_cover_the_paper_and_agree_with_synthetic_data(summary, stiff_summary):
    claims = report.paper_claims(summary, stiff_summary, "uncoated")
    assert list(claims.columns) == list(report.CLAIM_COLUMNS)
    assert len(claims) == len(report.CLAIMS) == 12
    assert set(claims["verdict"]) <= set(report.VERDICTS)
    assert (claims["explanation"].str.len() > 20).all()
    v = dict(zip(claims["claim"], claims["verdict"]))
    by_start = lambda s: next(val for k, val in v.items() if k.startswith(s))  # noqa: E731
    assert by_start("Mesh stiffness rises") == "reproduced"
    assert by_start("Period-1") == "reproduced"
    assert by_start("Many superharmonics") == "reproduced"
    assert by_start("x_p is symmetric") == "partly"  # mean 1 µm, amplitude 2.5 µm
    assert by_start("y_p fluctuates") == "not reproduced"  # −27 µm
    assert by_start("Mesh force fluctuates") == "reproduced"
    assert by_start("The DTE curve moves down") == "reproduced"


def _verdict(claims, start):
    return claims.loc[claims["claim"].str.startswith(start), "verdict"].item()


def test_verdict_flips_when_stiffness_falls_with_modulus(summary, stiff_summary):
    falling = stiff_summary.assign(k_mean_N_per_m=stiff_summary["k_mean_N_per_m"].to_numpy()[::-1])
    claims = report.paper_claims(summary, falling, "uncoated")
    assert _verdict(claims, "Mesh stiffness rises") == "not reproduced"
    assert _verdict(claims, "Stiffness increments") == "not reproduced"


def test_verdict_flips_with_response_numbers(summary, stiff_summary):
    s = summary.copy()
    s.loc[s["case"] == "uncoated", "y_p_m_mean"] = 4.6e-6
    s.loc[s["case"] == "uncoated", "x_p_m_mean"] = 0.0
    s["W_N_p2p"] = s["W_N_p2p"].to_numpy()[::-1]  # amplitude now rises with E_c
    s.loc[s["case"] == "uncoated", "delta_periodicity"] = "chaotic"
    claims = report.paper_claims(s, stiff_summary, "uncoated")
    assert _verdict(claims, "y_p fluctuates") == "reproduced"
    assert _verdict(claims, "x_p is symmetric") == "reproduced"
    assert _verdict(claims, "Mesh-force amplitude") == "not reproduced"
    assert _verdict(claims, "Period-1") == "partly"


def test_missing_inputs_are_not_applicable(summary, stiff_summary):
    claims = report.paper_claims(summary.drop(columns=["W_N_p2p"]), stiff_summary.iloc[:1], "uncoated")
    assert _verdict(claims, "Mesh-force amplitude") == "not applicable"
    assert _verdict(claims, "Mesh stiffness rises") == "not applicable"
    with pytest.raises(ValueError, match="reference_case"):
        report.paper_claims(summary, stiff_summary, "nope")


def test_a_step_within_the_numerical_resolution_is_not_resolved(summary, stiff_summary):
    s = summary.copy()
    s["y_p_m_p2p_unc"] = s["y_p_m_p2p"].abs()  # an uncertainty as large as the value itself
    claims = report.paper_claims(s, stiff_summary, "uncoated")
    row = claims[claims["claim"].str.startswith("y_p amplitude")].iloc[0]
    assert row["verdict"] == "not resolved"
    assert "steps" in row["resolution"] and "3×" in row["resolution"] and "±" in row["computed_value"]
    without = report.paper_claims(summary.drop(columns=["y_p_m_p2p_unc"]), stiff_summary, "uncoated")
    assert _verdict(without, "y_p amplitude") == "not resolved"  # no estimate: no step can count
    assert _verdict(report.paper_claims(summary, stiff_summary, "uncoated"), "y_p amplitude") == "reproduced"


def test_claims_use_the_coating_series_and_ignore_other_cases(summary, stiff_summary):
    base = report.paper_claims(summary, stiff_summary, "uncoated")
    twin = summary[summary["case"] == "Ec420"].assign(case="twin", W_N_p2p=1.0, y_p_m_p2p=1.0)
    fast = summary[summary["case"] == "uncoated"].assign(case="fast", delta_m_mean=1.0, E_c_GPa=300.0)
    wider = pd.concat([summary, twin, fast], ignore_index=True)
    stiff = pd.concat([stiff_summary, stiff_summary.iloc[[2]].assign(case="twin"),
                       stiff_summary.iloc[[1]].assign(case="fast", k_mean_N_per_m=1.0, E_c_GPa=300.0)])
    series = {"cases": ["Ec105", "uncoated", "Ec420"],
              "left_out": {"twin": "case 'Ec420' already has E_c = 420 GPa", "fast": "it differs in speed"}}
    claims = report.paper_claims(wider, stiff, "uncoated", series=series)
    assert list(claims["verdict"]) == list(base["verdict"])
    trend = claims[claims["claim"].str.startswith("Mesh stiffness rises")].iloc[0]
    assert trend["cases"] == "Ec105, uncoated, Ec420" and "'twin' is left out" in trend["explanation"]
    assert claims[claims["claim"].str.startswith("Period-1")].iloc[0]["cases"] == "uncoated"
    assert not claims["computed_value"].str.contains("nan").any()


def test_nan_in_a_needed_metric_fails_rather_than_judging(summary, stiff_summary):
    s = summary.copy()
    s.loc[s["case"] == "Ec105", "W_N_p2p"] = np.nan
    with pytest.raises(report.ClaimInputError, match="Ec105.*W_N_p2p"):
        report.paper_claims(s, stiff_summary, "uncoated")


def test_report_is_self_contained_escaped_and_deterministic(products, tables, summary, stiff_summary, tmp_path):
    pngs = [p for p in _all_figures(products, tables, tmp_path / "fig") if p.suffix == ".png"]
    claims = report.paper_claims(summary, stiff_summary, "uncoated")
    prov = provenance_info({"uncoated": "abc123"}, {"cases": {"uncoated": {"note": "<b>&</b>"}}})
    figs = [(f"Figure <{p.stem}>", p.read_bytes()) for p in pngs]
    tables_in = {"Stiffness summary": stiff_summary, "Claims": claims}
    text = render_report(claims, figs, prov, tables_in)
    assert text == render_report(claims, figs, prov, tables_in)
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert text.count("<html") == 1 and text.count("</body>") == 1
    assert text.count('src="data:image/png;base64,') == len(pngs)
    assert not re.search(r'(src|href)="(?!data:|#)', text)  # nothing to fetch (in-page links only)
    # the table of contents links every section and figure to an anchor that exists
    for target in re.findall(r'href="#([^"]+)"', text):
        assert f'id="{target}"' in text, target
    assert text.count('<a href="#figure-') == len(pngs)
    assert "<details><summary>resolved config (" in text  # folded away
    assert "<b>&</b>" not in text and html.escape('"<b>&</b>"') in text
    assert "Figure &lt;fig5&gt;" in text
    for claim, verdict, expl in claims[["claim", "verdict", "explanation"]].itertuples(index=False):
        assert html.escape(claim) in text
        assert html.escape(expl) in text
        assert verdict
    for key in ("coatgear version", "numpy", "scipy", "numba", "matplotlib", "abc123"):
        assert key in text
    assert not re.search(r"20\d\d-\d\d-\d\d", text)  # no dates


# --------------------------------------------------------------------------- figures that show the effect
from coatgear.figures import style  # noqa: E402
from coatgear.figures.catalog import difference_reference, order_cases  # noqa: E402


@pytest.fixture
def captured(monkeypatch):
    """The Figure objects render() builds, instead of files: their axes can be inspected."""
    figs = []
    monkeypatch.setattr(style, "save", lambda fig, stem: figs.append(fig) or [])
    return figs


def test_case_labels_are_typeset():
    assert style.case_label("E_c = 105 GPa") == r"$E_\mathrm{c}$ = 105 GPa"
    assert style.case_label("E_c = E_s = 210 GPa") == r"uncoated ($E_\mathrm{c}=E_\mathrm{s}$ = 210 GPa)"
    assert style.case_label("E_c = 650 GPa, 30 um") == r"$E_\mathrm{c}$ = 650 GPa, 30 µm"
    assert style.case_label("$E_c$ mine") == "$E_c$ mine" and style.case_label("FE table") == "FE table"


def test_cases_ordered_by_modulus_then_thickness_and_differences_from_the_uncoated_case():
    cases = {"stiff": {"E_c_GPa": 420.0, "thickness_um": 55.0, "E_s_GPa": 210.0},
             "a_thin": {"E_c_GPa": 420.0, "thickness_um": 20.0, "E_s_GPa": 210.0},
             "uncoated": {"E_c_GPa": 210.0, "thickness_um": 55.0, "E_s_GPa": 210.0},
             "soft": {"E_c_GPa": 105.0, "thickness_um": 55.0, "E_s_GPa": 210.0}}
    assert order_cases(cases) == ["soft", "uncoated", "a_thin", "stiff"]
    assert difference_reference(cases, "stiff") == ("uncoated", True)
    coated = {k: v for k, v in cases.items() if k != "uncoated"}
    assert difference_reference(coated, "stiff") == ("stiff", False)  # none uncoated: the configured one


def test_difference_panel_makes_a_one_percent_change_visible(products, captured):
    ref = products["uncoated"]["steady"]
    bigger = ref.assign(delta_m=ref["delta_m"].mean() + 1.01 * (ref["delta_m"] - ref["delta_m"].mean()))
    figures.overlay_time({"uncoated": ref, "+1 %": bigger}, "delta_m", "DTE", "unused", reference="uncoated")
    top, diff = captured[0].axes[:2]
    p2p_um = np.ptp(top.lines[0].get_ydata())
    phase, shown = diff.lines[-1].get_xdata(), diff.lines[-1].get_ydata()
    assert np.nanmax(shown) - np.nanmin(shown) == pytest.approx(0.01 * p2p_um, rel=1e-6)  # x − x_ref, in µm
    # folded onto one mesh period: phases in [0, 1), a line break (NaN) at each wrap, every sample kept
    assert np.nanmin(phase) >= 0.0 and np.nanmax(phase) < 1.0 and diff.get_xlim() == (0.0, 1.0)
    segments = np.split(phase, np.flatnonzero(np.isnan(phase)))
    assert len(segments) >= 6 and all(np.all(np.diff(seg[np.isfinite(seg)]) > 0) for seg in segments)
    assert np.isfinite(shown).sum() == len(top.lines[0].get_ydata())
    lo, hi = diff.get_ylim()
    assert hi == pytest.approx(-lo) and 0.01 * p2p_um <= hi - lo <= 0.025 * p2p_um  # the 1 % fills ≥ 40 %
    with pytest.raises(ValueError, match="reference case"):
        figures.overlay_time({"uncoated": ref}, "delta_m", "DTE", "unused", reference="nope")


def test_summary_bars_show_percent_changes_from_the_reference(summary, captured):
    s = summary.assign(delta_m_p2p=summary["delta_m_p2p"].mean() * np.array([1.015, 1.0, 0.99]))
    figures.metrics_bars(s, "unused", reference="uncoated")
    fig = captured[0]
    bars = fig.axes[len(figures.SUMMARY_METRICS)]  # first axes of the bottom row: δ p2p change
    heights = [p.get_height() for p in bars.patches]
    np.testing.assert_allclose(heights, [1.5, 0.0, -1.0], atol=1e-9)
    lo, hi = bars.get_ylim()
    assert -2.5 < lo <= -2.0 and 2.0 <= hi < 2.5  # ±2 %: a 1 % bar is half the half-height
    assert fig.axes[0].get_ylim()[0] > 0  # the values' axis does not start at zero


def test_robust_colour_scale_ignores_one_outlier_and_says_so(captured):
    z = np.linspace(0.0, 1.0, 100)
    assert style.robust_limits(z)[2:] == (False, False)  # a smooth map keeps its full range
    z[37] = 16.0
    vmin, vmax, clip_lo, clip_hi = style.robust_limits(z)
    assert not clip_lo and clip_hi and vmax == pytest.approx(np.percentile(z, 98)) and vmax < 1.0
    from coatgear.figures import sweeps as sf

    e, f = np.meshgrid([45.0, 100.0, 210.0, 420.0, 650.0], [400.0, 1000.0, 2000.0, 5000.0])
    metric = 1e-6 * (1.0 + 0.01 * e + 1e-4 * f)
    metric[2, 0] = 1e-3  # one wild cell
    pts = pd.DataFrame({"parameter": "coating_E_GPa", "value": e.ravel(), "parameter_y": "mesh_frequency_Hz",
                        "value_y": f.ravel(), "delta_m_p2p": metric.ravel()})
    sf.design_map(pts, "delta_m_p2p", "unused")
    ax = captured[0].axes[0]
    mesh = ax.collections[0]
    assert mesh.get_clim()[1] < 20.0  # µm: the 1000 µm cell does not set the scale
    assert "clipped" in ax.get_title(loc="left") and "1000 µm" in ax.get_title(loc="left")
    assert np.asarray(mesh.get_coordinates())[0, :, 0].tolist() == [17.5, 72.5, 155.0, 315.0, 535.0, 765.0]


def test_phase_portrait_refined_between_samples_is_accurate():
    t = np.linspace(0.0, 1.0, 65)  # 64 samples per period of a two-harmonic orbit
    w = 2 * np.pi
    x = np.sin(w * t) + 0.3 * np.sin(3 * w * t)
    v = w * np.cos(w * t) + 0.9 * w * np.cos(3 * w * t)
    xs, vs = figures.dense_portrait(t, x, v)
    fine = np.linspace(0.0, 1.0, xs.size)
    np.testing.assert_allclose(xs[::figures.PORTRAIT_REFINE], x, rtol=0, atol=1e-12)  # through every sample
    x_err = np.max(np.abs(xs - (np.sin(w * fine) + 0.3 * np.sin(3 * w * fine))))
    v_err = np.max(np.abs(vs - (w * np.cos(w * fine) + 0.9 * w * np.cos(3 * w * fine))))
    linear = np.max(np.abs(np.interp(fine, t, v) - (w * np.cos(w * fine) + 0.9 * w * np.cos(3 * w * fine))))
    assert x_err < 1e-4 and v_err < 0.5 * linear  # the straight chords it replaces are over 2× worse


def test_resonance_labels_never_overlap():
    from coatgear.figures.sweeps import _label_layout, _label_width

    lines = [(6000.0, 1, "$f_{d}$"), (3000.0, 2, "$f_{d}/2$"), (2000.0, 3, "$f_{d}/3$"),
             (1100.0, 0, "$f_{n1}$"), (1430.0, 0, "$f_{n2}$"), (1450.0, 0, "$f_{n3}$")]
    in_per_hz = 2.85 / 9500.0  # a single-column axis over 0.5-10 kHz
    placed = _label_layout(lines, in_per_hz)
    spans = []
    for x, _, text, ha, row in placed:
        w = _label_width(text) / in_per_hz
        a, b = {"center": (x - w / 2, x + w / 2), "left": (x, x + w), "right": (x - w, x)}[ha]
        spans.append((row, a, b))
    spans.sort()
    assert all(p[0] != q[0] or p[2] <= q[1] for p, q in zip(spans, spans[1:]))  # no two labels in a row overlap
    kept = [p[2] for p in placed]
    assert {"$f_{d}$", "$f_{d}/2$", "$f_{d}/3$", "$f_{n1}$", "$f_{n2}$"} <= set(kept)  # f_n1, f_n2 both kept
    assert max(p[4] for p in placed) == 1  # they take the second row


# --------------------------------------------------------------------------- a report people can read
from coatgear.report.html import RUN_BEGIN, cases_html, strip_run_details, sweeps_html  # noqa: E402
from coatgear.report.runinfo import log_time, stage_times  # noqa: E402


def test_case_table_in_engineering_units(summary):
    s = summary.assign(label=[f"E_c = {e:g} GPa" for e in summary["E_c_GPa"]], coating_thickness_um=55.0,
                       k_mesh_mean_N_per_m=[2.84e8, 2.92e8, 2.99e8], k_mesh_mean_N_per_m_unc=2409.0)
    text = cases_html(s.iloc[::-1])
    assert "E<sub>c</sub> = 105 GPa" in text and "N/µm" in text and "µm" in text and "kHz" not in text[:0]
    assert text.index("105 GPa") < text.index("210 GPa") < text.index("420 GPa")  # by modulus, not by key
    assert "284.0000 ± 0.0024" in text  # N/m -> N/µm, ± to two digits
    p2p = float(s.loc[s["case"] == "uncoated", "delta_m_p2p"].iloc[0]) * 1e6
    assert f"{p2p:.8f}"[:6] in text and "e-05" not in text and "e-06" not in text  # µm, not raw metres


def test_run_details_are_the_only_run_dependent_part(products, tables, summary, stiff_summary, tmp_path):
    claims = report.paper_claims(summary, stiff_summary, "uncoated")
    prov = provenance_info({"uncoated": "abc"}, {})
    pages = [render_report(claims, [], prov, summary=summary, run={"run date": d, "git commit": c,
                                                                    "stage times": [("simulate", 3, w, 0.5 * w)]})
             for d, c, w in (("2026-12-15 11:00 UTC", "abc", 1.0), ("2027-01-01 00:00 UTC", "def", 2.0))]
    assert pages[0] != pages[1] and RUN_BEGIN in pages[0] and "2026-12-15" in pages[0]
    assert strip_run_details(pages[0]) == strip_run_details(pages[1])
    assert "2026" not in strip_run_details(pages[0]) and "Time per stage" in pages[0]


def test_stage_times_from_job_logs():
    logs = [("simulate", "coatgear 0.1.0: simulate\n  steps 12\nwall 8.250 s, CPU 2.000 s\n"),
            ("simulate", "coatgear 0.1.0: simulate\nwall 1.750 s, CPU 1.000 s\n"),
            ("figures", "coatgear 0.1.0: case figures\n"),  # unfinished: no timing line
            ("report", "wall 9.0 s, CPU 9.0 s\n")]
    assert log_time(logs[0][1]) == (8.25, 2.0) and log_time(logs[2][1]) is None
    assert stage_times(logs) == [("simulate", 2, 10.0, 3.0)]


def test_sweeps_summarised_in_a_few_lines_with_links(summary, claims_for_links=None):
    from coatgear.report.sweeps import SweepSummary

    text = sweeps_html([(SweepSummary("speed", ("f_m 0.5–10 kHz; 156 points.", "E_c = 420 GPa: jumps")),
                         [("points.parquet", "sweeps/speed/points.parquet")])])
    assert '<a href="sweeps/speed/points.parquet">points.parquet</a>' in text
    assert "f<sub>m</sub> 0.5–10 kHz" in text and text.count("<li>") == 2


def test_summary_tick_labels_show_what_differs_between_the_cases():
    from coatgear.figures.paper import short_case_labels

    assert short_case_labels(["E_c = 105 GPa", "E_c = E_s = 210 GPa", "E_c = 420 GPa"]) == \
        ["105 GPa", "uncoated", "420 GPa"]
    assert short_case_labels(["uncoated", "uncoated, 3000 rpm"]) == ["uncoated", "3000 rpm"]
    assert short_case_labels(["E_c = 420 GPa, h = 55 µm", "E_c = 420 GPa, h = 20 µm"]) == ["h = 55 µm", "h = 20 µm"]
    assert short_case_labels(["E_c = 420 GPa, h = 55 µm, T_p = 100 N m", "uncoated"])[0] == "420 GPa, h …"


def test_a_claim_judged_differently_under_the_fe_stiffness_reads_model_dependent(summary, stiff_summary):
    """Each claim under both stiffness models (claims.merge_model_verdicts): a flipped verdict reads
    'model-dependent' with both values; an agreeing one keeps its verdict and quotes the FE value."""
    builtin = report.paper_claims(summary, stiff_summary, "uncoated")
    s = summary.copy()
    s["W_N_p2p"] = s["W_N_p2p"].to_numpy()[::-1]  # under 'FE' the force amplitude rises with E_c
    s["delta_m_mean"] = s["delta_m_mean"] * 1.01  # and a value changes that keeps its verdict
    fe = report.paper_claims(s, stiff_summary, "uncoated")
    merged = report.merge_model_verdicts(builtin, fe)
    row = merged[merged["claim"].str.startswith("Mesh-force amplitude")].iloc[0]
    assert _verdict(builtin, "Mesh-force amplitude") == "reproduced"
    assert row["verdict"] == "model-dependent" and row["verdict"] in report.VERDICTS
    assert row["verdicts"] == "built-in: reproduced; FE: not reproduced"
    assert "built-in: " in row["computed_value"] and "FE: " in row["computed_value"]
    fe_value = fe[fe["claim"].str.startswith("Mesh-force amplitude")]["computed_value"].iloc[0]
    assert fe_value in row["computed_value"]
    same = merged[merged["claim"].str.startswith("The DTE curve")].iloc[0]
    assert same["verdict"] == _verdict(builtin, "The DTE curve") == _verdict(fe, "The DTE curve")
    assert "same verdict" in same["explanation"]
    assert (merged["verdict"] == "model-dependent").sum() == 1
    html = render_report(merged, [], {"config": {}})
    assert "model-dependent</span>: 1" in html and "FE: not reproduced" in html
    assert "model-dependent</span>" not in render_report(builtin, [], {"config": {}})
    with pytest.raises(ValueError, match="same claims"):
        report.merge_model_verdicts(builtin, fe.iloc[::-1])
