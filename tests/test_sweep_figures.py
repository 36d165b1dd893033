"""Sweep figures: written, non-empty, byte-identical on rerun, clear errors on bad input.

Synthetic sweep tables only: a softening resonance curve over mesh frequency whose up and
down branches differ in a hysteresis window (jump up / jump down at different f_m), a
period-2 window with two Poincaré branches, a chaotic point, and a non-uniform 2-D grid of
coating modulus × mesh frequency.
"""

import numpy as np
import pandas as pd
import pytest

from coatgear.analysis.sweep_change import change_against_case
from coatgear.figures import sweeps as sf

F_NAT = (1050.0, 2900.0, 4400.0)  # Hz; f_n1/2, f_n1/3 and f_n2/3 fall in the sweep range
CASES = ("uncoated", "Ec420")


def _point_rows(case, direction, f, shift):
    """Metrics and periodicity of one sweep point on a branch with a hysteresis window."""
    base = 1.0 + 2.0 / np.sqrt((1 - (f / (F_NAT[0] + shift)) ** 2) ** 2 + 0.05)
    # hysteresis 900-1150 Hz: the up branch stays on the high-amplitude orbit, the down branch low
    hyst = 900.0 <= f <= 1150.0
    p2p_um = base * (1.8 if hyst and direction == "up" else 1.0)
    if 600.0 <= f <= 700.0:
        periodicity, period, lle = "period-2", 2, -0.05
    elif f == 1200.0:
        periodicity, period, lle = "chaotic", 0, 0.12
    elif f == 1250.0:
        periodicity, period, lle = "quasi-periodic", 0, 0.0
    else:
        periodicity, period, lle = "period-1", 1, -0.3
    return {"sweep": "fm_sweep", "case": case, "direction": direction, "parameter": "mesh_frequency_Hz",
            "value": f, "mesh_frequency_Hz": f, "parameter_y": "", "value_y": np.nan,
            "delta_m_mean": 16e-6, "delta_m_p2p": p2p_um * 1e-6, "delta_m_rms": p2p_um * 0.35e-6,
            "W_N_max": 1774.0 * (1 + 0.2 * p2p_um), "dynamic_factor": 1 + 0.2 * p2p_um,
            "frac_teeth_apart": 0.1 if hyst else 0.0, "frac_back_contact": 0.0,
            "periodicity": periodicity, "period": period, "lle_per_period": lle,
            "k_mesh_mean_N_per_m": 3.5e8,
            "f_nat_1_Hz": F_NAT[0] + shift, "f_nat_2_Hz": F_NAT[1] + shift, "f_nat_3_Hz": F_NAT[2] + shift}


@pytest.fixture(scope="module")
def sweep_tables():
    freqs = np.arange(200.0, 1600.0 + 1, 50.0)
    rows, samples = [], []
    for ci, case in enumerate(CASES):
        for direction in ("up", "down"):
            order = freqs if direction == "up" else freqs[::-1]
            for index, f in enumerate(order):
                row = _point_rows(case, direction, float(f), shift=30.0 * ci)
                row["index"] = index
                rows.append(row)
                amp = 0.5 * row["delta_m_p2p"]
                n_branch = row["period"] if row["period"] > 1 else 1
                for n in range(16):
                    if row["periodicity"] in ("chaotic", "quasi-periodic"):
                        d = 16e-6 + amp * np.sin(2.4 * n + 0.3 * n * n)
                    else:
                        d = 16e-6 + amp * (0.6 if n % n_branch == 0 else -0.6)
                    samples.append({"sweep": "fm_sweep", "case": case, "direction": direction, "index": index,
                                    "value": float(f), "n": n, "delta_m": d, "delta_dot_m_per_s": 0.01 * n})
    return pd.DataFrame(rows), pd.DataFrame(samples)


@pytest.fixture(scope="module")
def map_points():
    e_c = np.array([70.0, 105.0, 210.0, 300.0, 420.0])  # non-uniform
    f_m = np.array([200.0, 400.0, 500.0, 800.0, 1200.0])  # non-uniform
    rows = []
    for i, e in enumerate(e_c):
        for j, f in enumerate(f_m):
            if (i, j) == (0, 4):
                continue  # a missing grid point
            rows.append({"sweep": "map", "case": "map", "direction": "none", "index": i * len(f_m) + j,
                         "parameter": "coating_E_GPa", "value": e, "parameter_y": "mesh_frequency_Hz",
                         "value_y": f, "delta_m_p2p": (2 + 0.01 * e + 0.002 * f) * 1e-6,
                         "dynamic_factor": 1 + 0.001 * f})
    return pd.DataFrame(rows)


MARKS = [(105.0, 400.0, "$E_c$ = 105 GPa"), (210.0, 400.0, "210 GPa"), (420.0, 400.0, "420 GPa")]


def _calls(sweep_tables, map_points):
    points, poincare = sweep_tables
    return {
        "bifurcation": lambda stem: sf.bifurcation_diagram(points, poincare, stem),
        "bifurcation_case": lambda stem: sf.bifurcation_diagram(points, poincare, stem, case="Ec420"),
        "frequency_response": lambda stem: sf.frequency_response(points, stem),
        "coating_change": lambda stem: sf.coating_change(points, "uncoated", stem),
        "periodicity": lambda stem: sf.periodicity_map(points, stem),
        "periodicity_no_lle": lambda stem: sf.periodicity_map(points.drop(columns="lle_per_period"), stem),
        "design_p2p": lambda stem: sf.design_map(map_points, "delta_m_p2p", stem, marks=MARKS),
        "design_kv": lambda stem: sf.design_map(map_points, "dynamic_factor", stem,
                                                metric_label="Dynamic factor"),
    }


@pytest.mark.parametrize("name", ["bifurcation", "bifurcation_case", "frequency_response", "coating_change",
                                  "periodicity", "periodicity_no_lle", "design_p2p", "design_kv"])
def test_writes_png_svg_deterministically(tmp_path, sweep_tables, map_points, name):
    call = _calls(sweep_tables, map_points)[name]
    first = call(tmp_path / "a" / name)
    second = call(tmp_path / "b" / name)
    assert [p.suffix for p in first] == [".png", ".svg"]
    for p, q in zip(first, second):
        assert p.exists() and p.stat().st_size > 1000
        assert p.read_bytes() == q.read_bytes(), f"{p.name} differs between runs"
    assert first[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = first[1].read_text()
    assert "<svg" in svg and "Date" not in svg
    assert not list((tmp_path / "a").glob("*.part"))


def test_change_against_a_case_only_where_both_runs_are_one_orbit(sweep_tables):
    points = sweep_tables[0].copy()
    # the coated up-sweep doubles its period at 400 Hz where the uncoated one does not
    points.loc[(points["case"] == "Ec420") & (points["direction"] == "up") & (points["value"] == 400.0),
               "periodicity"] = "period-2"
    ch = change_against_case(points, "uncoated", "delta_m_p2p").set_index(["direction", "value"])
    assert set(ch["case"]) == {"Ec420"} and len(ch) == len(points) // 2
    by = points.set_index(["case", "direction", "value"])["delta_m_p2p"]
    for (d, f), row in ch.iterrows():
        assert row["change_pct"] == pytest.approx(100.0 * (by[("Ec420", d, f)] / by[("uncoated", d, f)] - 1.0),
                                                  rel=1e-12)
        hysteresis = 900.0 <= f <= 1150.0  # both cases have two orbits there: up and down differ
        assert row["comparable"] == (not hysteresis and (d, f) != ("up", 400.0)), (d, f)
    assert ch.loc[("down", 400.0), "comparable"]
    with pytest.raises(ValueError, match="reference case 'nominal' is not in the sweep"):
        change_against_case(points, "nominal", "delta_m_p2p")


def test_design_map_non_uniform_cell_edges():
    edges = sf._cell_edges(np.array([70.0, 105.0, 210.0, 420.0]))
    np.testing.assert_allclose(edges, [52.5, 87.5, 157.5, 315.0, 525.0])
    assert sf._cell_edges(np.array([400.0])).size == 2


def test_labels_and_units():
    assert sf.parameter_label("coating_thickness_um") == r"Coating thickness $t_\mathrm{c}$ (µm)"
    assert sf.parameter_label("torque_pinion_Nm") == "Pinion torque $T_p$ (N·m)"
    factor, label = sf.metric_axis_label("delta_m_p2p")
    assert factor == pytest.approx(1e6) and label.endswith("(µm)")
    assert sf.metric_axis_label("dynamic_factor")[1] == r"Dynamic factor $W_{max}/W_0$"
    assert sf.metric_axis_label("lle_per_period")[1].endswith("(1/mesh period)")
    assert sf.metric_axis_label("delta_m_p2p", "DTE (nm)")[1] == "DTE (nm)"


@pytest.mark.parametrize("func,column", [
    ("bifurcation_points", "direction"), ("bifurcation_poincare", "delta_m"),
    ("frequency_response", "dynamic_factor"), ("periodicity", "periodicity"),
    ("design", "value_y"), ("design_metric", "delta_m_p2p")])
def test_missing_column_raises_value_error(tmp_path, sweep_tables, map_points, func, column):
    points, poincare = sweep_tables
    stem = tmp_path / "x"
    calls = {
        "bifurcation_points": lambda: sf.bifurcation_diagram(points.drop(columns=column), poincare, stem),
        "bifurcation_poincare": lambda: sf.bifurcation_diagram(points, poincare.drop(columns=column), stem),
        "frequency_response": lambda: sf.frequency_response(points.drop(columns=column), stem),
        "periodicity": lambda: sf.periodicity_map(points.drop(columns=column), stem),
        "design": lambda: sf.design_map(map_points.drop(columns=column), "delta_m_p2p", stem),
        "design_metric": lambda: sf.design_map(map_points.drop(columns=column), "delta_m_p2p", stem),
    }
    with pytest.raises(ValueError, match=column):
        calls[func]()
    assert not list(tmp_path.iterdir())


def test_bad_inputs_raise(tmp_path, sweep_tables, map_points):
    points, poincare = sweep_tables
    with pytest.raises(ValueError, match="no sweep points for case"):
        sf.bifurcation_diagram(points, poincare, tmp_path / "x", case="nope")
    mixed = pd.concat([points, points.assign(parameter="torque_pinion_Nm", sweep="tq")])
    with pytest.raises(ValueError, match="one swept parameter"):
        sf.frequency_response(mixed, tmp_path / "x")
    with pytest.raises(ValueError, match="several rows at grid point"):
        sf.design_map(pd.concat([map_points, map_points.assign(direction="up")]), "delta_m_p2p", tmp_path / "x")
    with pytest.raises(ValueError, match="2-D sweep"):
        sf.design_map(points, "delta_m_p2p", tmp_path / "x")


def test_dense_bifurcation_cloud_is_rasterised_deterministically(tmp_path, sweep_tables):
    points, poincare = sweep_tables
    dense = pd.concat([poincare.assign(delta_m=poincare["delta_m"] + 1e-8 * k) for k in range(12)],
                      ignore_index=True)
    assert len(dense) > sf._RASTER_DOTS
    a = sf.bifurcation_diagram(points, dense, tmp_path / "a" / "dense")
    b = sf.bifurcation_diagram(points, dense, tmp_path / "b" / "dense")
    assert all(p.read_bytes() == q.read_bytes() for p, q in zip(a, b))
    assert "<image" in a[1].read_text()  # the dot cloud is an embedded raster, the axes stay vector


def test_report_summarises_a_sweep_in_a_few_lines(sweep_tables, map_points):
    from coatgear.report.sweeps import sweep_summary

    points, _ = sweep_tables
    lines = sweep_summary("fm_sweep", points, {"Ec420": "E_c = 420 GPa", "uncoated": "uncoated"}).lines
    assert lines[0].startswith("f_m 0.2–1.6 kHz (29 values, step 0.05 kHz); 116 points")
    assert len(lines) == 1 + 4 + 2  # head, one line per (case, direction), one hysteresis line per case
    assert lines[1].startswith("E_c = 420 GPa, sweep up:")  # in the caller's (modulus) order, not the table's
    up = next(line for line in lines if line.startswith("uncoated, sweep up"))
    down = next(line for line in lines if line.startswith("uncoated, sweep down"))
    # the up branch jumps onto the high orbit at 0.9 kHz and off it after 1.15 kHz; the down branch never does
    assert "between 0.85 and 0.9 kHz" in up and "between 1.15 and 1.2 kHz" in up and "jumps" not in down
    assert "period-1 → period-2 between 0.55 and 0.6 kHz" in up and "teeth separate at 0.9–1.15 kHz" in up
    assert lines[-1] == "uncoated: up and down sweeps differ (hysteresis) at 0.9–1.15 kHz."
    # with the uncoated reference: one more line, the coated case's change where both are one orbit
    ref_lines = sweep_summary("fm_sweep", points, {"Ec420": "E_c = 420 GPa", "uncoated": "uncoated"},
                              reference="uncoated").lines
    assert ref_lines[:-1] == lines
    ch = change_against_case(points, "uncoated", "delta_m_p2p")
    ok = ch[ch["comparable"]]
    assert ref_lines[-1].startswith(f"E_c = 420 GPa against uncoated, where both runs are one orbit ({len(ok)} of "
                                    f"{len(ch)} points): δ_pp {ok['change_pct'].min():+.2f} % (".replace("-", "−"))
    assert ref_lines[-1].endswith("not one orbit (periodicity, contact or coexisting orbits differ) at 0.9–1.15 kHz.")
    grid = sweep_summary("map", map_points).lines
    assert "E_c 70–420 GPa (5 values, uneven steps) × f_m 0.2–1.2 kHz (5 values, uneven steps); 24 points" in grid[1]
