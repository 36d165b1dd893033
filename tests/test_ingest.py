"""Ingestion of external stiffness tables: round trips, split, and one test per bad table."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pandas as pd
import pytest

from coatgear.geometry import GearPairSpec, mesh_geometry
from coatgear.stiffness.ingest import (
    TableSpec,
    TableSpecError,
    angle_offset_for_position,
    ingest_stiffness_table,
)
from coatgear.stiffness.example_table import synthetic_total_N_per_m, write_example_table
from coatgear.stiffness.table import StiffnessTableError, table_from_pair_curve, validate_table

N_SRC, N_OUT = 64, 256


@pytest.fixture(scope="module")
def geom():
    return mesh_geometry(GearPairSpec())


def known_curve(geom):
    """A smooth single-pair curve k(s) (not the split's parabola), N/m."""
    s = np.linspace(geom.s_start_m, geom.s_end_m, 2001)
    u = (s - geom.s_start_m) / (geom.s_end_m - geom.s_start_m)
    return s, 1.4e8 + 1.0e8 * np.sin(np.pi * u) - 0.2e8 * u


def truth(geom, n):
    s, k = known_curve(geom)
    return table_from_pair_curve(geom, s, k, n)


def spec_of(path, **kw):
    d = {"path": str(path), "abscissa": "angle_deg", "abscissa_unit": "deg", "stiffness": "k", "stiffness_unit": "N/mm"}
    d.update(kw)
    return TableSpec.from_mapping(d, where="cases.test.stiffness_table")


def total_csv(geom, path, offset_deg):
    """The 64-phase truth table written as an FE-like CSV: degrees, table zero offset_deg after entry, N/mm."""
    src = truth(geom, N_SRC)
    period = 360.0 / geom.spec.z_pinion
    a = np.mod(src["theta_p_deg"].to_numpy() - offset_deg, period)
    order = np.argsort(a)
    pd.DataFrame({"angle_deg": a[order], "k": src["k_mesh_N_per_m"].to_numpy()[order] / 1e3}).to_csv(path, index=False)
    return path


def assert_close_to_truth(df, geom, rtol, per_pair=True):
    ref = truth(geom, N_OUT)
    np.testing.assert_array_equal(df["n_pairs"], ref["n_pairs"])
    np.testing.assert_allclose(df["k_mesh_N_per_m"], ref["k_mesh_N_per_m"], rtol=rtol)
    if per_pair:
        scale = ref["k_mesh_N_per_m"].mean()
        for col in ("k_pair0_N_per_m", "k_pair1_N_per_m"):
            assert np.max(np.abs(df[col] - ref[col])) < rtol * scale, col


# ------------------------------------------------------------------ round trips


def test_total_csv_with_offset_and_reference_split_round_trips(geom, tmp_path):
    path = total_csv(geom, tmp_path / "fe_total.csv", offset_deg=7.3)
    df, meta = ingest_stiffness_table(spec_of(path, angle_offset=7.3), geom, N_OUT, reference_table=truth(geom, 128))
    validate_table(df)
    assert_close_to_truth(df, geom, rtol=5e-3)
    assert meta["split_method"] == "reference_table_ratio"
    assert meta["jumps_honoured"] is True


def test_total_only_geometric_split_sums_to_total_and_is_non_negative(geom, tmp_path):
    path = total_csv(geom, tmp_path / "fe_total.csv", offset_deg=3.0)
    df, meta = ingest_stiffness_table(spec_of(path, angle_offset=3.0), geom, N_OUT)
    assert meta["split_method"] == "geometric_parabolic_shape"
    assert_close_to_truth(df, geom, rtol=5e-3, per_pair=False)
    np.testing.assert_allclose(df["k_pair0_N_per_m"] + df["k_pair1_N_per_m"], df["k_mesh_N_per_m"], rtol=1e-15)
    assert (df["k_pair0_N_per_m"] > 0).all() and (df["k_pair1_N_per_m"] >= 0).all()
    single = df["n_pairs"] == 1
    assert (df.loc[single, "k_pair1_N_per_m"] == 0).all()
    # geometric split: pair shares follow g(s0) : g(s1) in the double zone
    assert (df.loc[~single, "k_pair1_N_per_m"] > 0).all()


def test_pair0_pair1_parquet_on_mesh_phase_round_trips(geom, tmp_path):
    src = truth(geom, N_SRC)
    off = 0.3
    a = np.mod(src["mesh_phase"].to_numpy() - off, 1.0)
    order = np.argsort(a)
    path = tmp_path / "pairs.parquet"
    pd.DataFrame(
        {
            "phase": a[order],
            "k0": src["k_pair0_N_per_m"].to_numpy()[order] / 1e6,
            "k1": src["k_pair1_N_per_m"].to_numpy()[order] / 1e6,
        }
    ).to_parquet(path, index=False)
    spec = spec_of(
        path, abscissa="phase", abscissa_unit="mesh_phase", quantity="per_pair", stiffness=["k0", "k1"],
        stiffness_unit="N/µm", angle_offset=off,
    )
    df, meta = ingest_stiffness_table(spec, geom, N_OUT)
    assert spec.format == "parquet" and spec.stiffness_unit == "N/um"
    assert_close_to_truth(df, geom, rtol=5e-3)
    assert meta["layout"] == "pair0_pair1"


def test_single_pair_curve_in_rad_per_face_width_round_trips(geom, tmp_path):
    s, k = known_curve(geom)
    period_rad = geom.mesh_angle_pinion_rad
    x = np.linspace(-0.1, geom.contact_ratio + 0.1, 60)  # mesh periods from the pair's entry
    k_x = np.where((x >= 0) & (x <= geom.contact_ratio), np.interp(geom.s_start_m + x * geom.base_pitch_m, s, k), 0.0)
    off_rad = 0.02
    b_mm = geom.spec.face_width_m * 1e3
    path = tmp_path / "pair.csv"
    pd.DataFrame({"theta": x * period_rad - off_rad, "kpair": k_x / (b_mm * 1e6)}).to_csv(path, index=False)
    spec = spec_of(path, abscissa="theta", abscissa_unit="rad", quantity="per_pair", stiffness="kpair",
                   stiffness_unit="N/(mm*um)", angle_offset=off_rad)
    df, meta = ingest_stiffness_table(spec, geom, N_OUT)
    assert meta["layout"] == "pair_curve" and meta["rows_outside_engagement"] > 0
    assert_close_to_truth(df, geom, rtol=5e-3)


def test_multi_period_table_takes_one_period(geom, tmp_path):
    m = write_example_table(tmp_path / "ex3.csv", geom, periods=3, angle_offset_deg=4.0, include_endpoint=True)
    df, meta = ingest_stiffness_table(TableSpec.from_mapping(m), geom, N_OUT)
    assert meta["rows_used"] == 40 and meta["periodicity_median_mismatch"] < 1e-6
    np.testing.assert_allclose(df["k_mesh_N_per_m"], synthetic_total_N_per_m(geom, df["mesh_phase"], 2.4e8), rtol=3e-3)


def test_one_period_with_endpoint_row_is_accepted(geom, tmp_path):
    m = write_example_table(tmp_path / "ex.csv", geom, include_endpoint=True, unit="N/(mm*um)")
    df, meta = ingest_stiffness_table(TableSpec.from_mapping(m), geom, N_OUT)
    assert meta["endpoint_row_dropped"] is True and meta["rows_used"] == 40


def test_example_table_is_deterministic_and_metadata_has_no_paths(geom, tmp_path):
    m1 = write_example_table(tmp_path / "a.csv", geom, angle_offset_deg=2.5)
    m2 = write_example_table(tmp_path / "b.csv", geom, angle_offset_deg=2.5)
    raw = (tmp_path / "a.csv").read_bytes()
    assert raw == (tmp_path / "b.csv").read_bytes()
    _, meta = ingest_stiffness_table(TableSpec.from_mapping(m1), geom, 64)
    assert meta["source_sha256"] == hashlib.sha256(raw).hexdigest()
    assert meta["source_file"] == "a.csv" and str(tmp_path) not in json.dumps(meta)
    assert m2["stiffness"] == "k_mesh_N_per_mm"


def test_angle_offset_for_pitch_point(geom):
    deg = angle_offset_for_position(geom, geom.s_pitch_m, "deg")
    phase = angle_offset_for_position(geom, geom.s_pitch_m, "mesh_phase")
    assert deg == pytest.approx(phase * 360.0 / geom.spec.z_pinion)
    assert phase == pytest.approx((geom.s_pitch_m - geom.s_start_m) / geom.base_pitch_m)


# ------------------------------------------------------------------ spec errors


def test_spec_rejects_unknown_key_naming_it():
    with pytest.raises(TableSpecError, match=r"cases\.X\.stiffness_table: unknown key 'stifness_unit'.*did you mean 'stiffness_unit'"):
        TableSpec.from_mapping(
            {"path": "a.csv", "abscissa": "t", "abscissa_unit": "deg", "stiffness": "k", "stifness_unit": "N/m"},
            where="cases.X.stiffness_table",
        )


@pytest.mark.parametrize(
    ("key", "value", "pattern"),
    [
        ("abscissa_unit", "degree", r"\.abscissa_unit: 'degree' is not one of"),
        ("stiffness_unit", "kN/mm", r"\.stiffness_unit: 'kN/mm' is not one of"),
        ("angle_offset", "5", r"\.angle_offset: '5' must be a finite number"),
        ("periodicity_tolerance", 2.0, r"\.periodicity_tolerance: 2.0 must lie in"),
        ("path", "table.xlsx", r"\.path: 'table.xlsx': cannot infer the format"),
        ("stiffness", ["a", "b"], r"\.stiffness: \['a', 'b'\] has 2 columns"),
    ],
)
def test_spec_rejects_bad_values_naming_key_and_value(key, value, pattern):
    d = {"path": "a.csv", "abscissa": "t", "abscissa_unit": "deg", "stiffness": "k", "stiffness_unit": "N/m", key: value}
    with pytest.raises(TableSpecError, match=pattern):
        TableSpec.from_mapping(d, where="cases.X.stiffness_table")


# ------------------------------------------------------------------ bad tables


def write_total(path, geom, n=40, periods=1.0, unit_scale=1e-3, mutate=None):
    """A good total table in N/mm (unit_scale from N/m), then `mutate(df)` to break it."""
    period = 360.0 / geom.spec.z_pinion
    a = np.arange(n) * period * periods / n
    df = pd.DataFrame({"angle_deg": a, "k": synthetic_total_N_per_m(geom, a / period, 2.4e8) * unit_scale})
    if mutate:
        df = mutate(df)
    df.to_csv(path, index=False)
    return path


def ingest_error(geom, path, **kw):
    with pytest.raises(StiffnessTableError) as info:
        ingest_stiffness_table(spec_of(path, **kw), geom, N_OUT)
    msg = str(info.value)
    assert path.name in msg, msg
    return msg


def set_cell(row, col, value):
    def mutate(df):
        df[col] = df[col].astype(object)
        df.loc[row, col] = value
        return df

    return mutate


def test_missing_column_lists_available(geom, tmp_path):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom), stiffness="k_total")
    assert "['k_total'] not found" in msg and "available columns: ['angle_deg', 'k']" in msg


@pytest.mark.parametrize(("value", "shown"), [(np.nan, "nan"), (np.inf, "inf"), ("abc", "'abc'")])
def test_non_finite_or_non_numeric_value_named_by_row(geom, tmp_path, value, shown):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, mutate=set_cell(5, "k", value)))
    assert "column 'k' row 5" in msg and shown in msg


def test_non_positive_value_named_by_row(geom, tmp_path):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, mutate=set_cell(3, "k", -1.0)))
    assert "column 'k' row 3" in msg and "-1.0" in msg and "non-positive" in msg


def test_absurd_magnitude_hints_at_the_unit(geom, tmp_path):
    path = write_total(tmp_path / "bad.csv", geom)  # values are N/mm
    msg = ingest_error(geom, path, stiffness_unit="N/m")
    assert "column 'k'" in msg and "looks like N/mm given as N/m" in msg


def test_non_monotonic_angle_named_by_row(geom, tmp_path):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, mutate=set_cell(6, "angle_deg", 0.1)))
    assert "column 'angle_deg' is not strictly increasing: row 6 has 0.1" in msg


def test_repeated_angle_named_by_rows(geom, tmp_path):
    def mutate(df):
        df.loc[8, "angle_deg"] = df.loc[7, "angle_deg"]
        return df

    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, mutate=mutate))
    assert "column 'angle_deg' repeats the value" in msg and "rows 7 and 8" in msg


def test_too_few_rows_per_period(geom, tmp_path):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, n=6))
    assert "only 6 rows in one mesh period, at least 8" in msg


def test_less_than_one_mesh_period(geom, tmp_path):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, periods=0.6))
    assert "column 'angle_deg' covers" in msg and "less than a full mesh period" in msg and "22.5 deg" in msg


def test_more_than_one_period_needs_multi_period(geom, tmp_path):
    msg = ingest_error(geom, write_total(tmp_path / "bad.csv", geom, n=80, periods=2.0))
    assert "more than one mesh period" in msg and "coverage: multi_period" in msg


def test_periodicity_mismatch_names_rows(geom, tmp_path):
    def mutate(df):
        df.loc[40:, "k"] *= 1.1
        return df

    path = write_total(tmp_path / "bad.csv", geom, n=80, periods=2.0, mutate=mutate)
    msg = ingest_error(geom, path, coverage="multi_period")
    # 10 % on every row of period 2, measured relative to the mean of period 1
    assert "column 'k' rows 40-79" in msg and "(tolerance 2 %)" in msg and "worst row" in msg


def test_pair_curve_not_covering_engagement(geom, tmp_path):
    period = 360.0 / geom.spec.z_pinion
    a = np.linspace(0, 0.8 * period, 20)
    path = tmp_path / "bad.csv"
    pd.DataFrame({"angle_deg": a, "k": np.full(a.size, 2e5)}).to_csv(path, index=False)
    msg = ingest_error(geom, path, quantity="per_pair")
    assert "engagement runs from 0 to eps_alpha" in msg


def test_missing_file(geom, tmp_path):
    msg = ingest_error(geom, tmp_path / "nowhere.csv")
    assert "cannot be read" in msg


def test_unreadable_parquet(geom, tmp_path):
    path = tmp_path / "broken.parquet"
    path.write_bytes(b"this is not parquet")
    msg = ingest_error(geom, path)
    assert "unreadable as parquet" in msg


def test_reference_table_of_another_geometry_is_refused(geom, tmp_path):
    other = mesh_geometry(GearPairSpec(tip_diameter_gear_m=112.0e-3))
    s, k = known_curve(other)
    ref = table_from_pair_curve(other, s, k, 128)
    path = total_csv(geom, tmp_path / "fe_total.csv", offset_deg=0.0)
    with pytest.raises(StiffnessTableError, match=r"reference_table: s_pair0_m row 0"):
        ingest_stiffness_table(spec_of(path), geom, N_OUT, reference_table=ref)
