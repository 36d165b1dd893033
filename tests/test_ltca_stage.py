"""The LTCA stage (named target ``ltca``): per-case table and Harris map, and its figure."""

import numpy as np
import pytest

from coatgear import io
from coatgear.stages import ltca as stage


@pytest.fixture(scope="module")
def spec():
    from coatgear.config import load_config, plan_cases
    from coatgear.config.codehash import PACKAGE_DIR

    plans = plan_cases(load_config(PACKAGE_DIR.parents[1] / "config" / "config.yaml"))
    return {n: {**stage.ltca_case_spec(n, p.stiffness_params), "label": p.label} for n, p in plans.items()}


def test_case_table_of_the_sharp_pair_is_the_builtin_table(spec, tmp_path, paper_geometry):
    from coatgear.stiffness.builtin import Material, builtin_stiffness_table

    out = stage.run_case_ltca(spec["uncoated"], tmp_path / "u.parquet")
    df, meta = io.read_table(out)
    table, _ = builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, spec["uncoated"]["torque_pinion_Nm"])
    assert np.max(np.abs(df["k_secant_N_per_m"] / table["k_mesh_N_per_m"] - 1)) < 1e-9
    assert meta["modified"] is False and meta["summary"]["lte_peak_to_peak_m"] > 0
    assert (df.filter(like="load_share").sum(axis=1)).to_numpy() == pytest.approx(np.ones(len(df)), rel=1e-12)


def test_harris_map_has_its_v_and_draws(spec, tmp_path, monkeypatch):
    monkeypatch.setattr(stage, "HARRIS_RELIEF_UM", (0.0, 10.0))
    monkeypatch.setattr(stage, "HARRIS_TORQUE_FACTORS", (0.5, 1.3, 2.5))
    specs = [dict(spec["uncoated"], stiffness={"n_phase": 120, "plane": "strain"}),
             dict(spec["stiff"], stiffness={"n_phase": 120, "plane": "strain"})]
    out = stage.run_harris_map(specs, tmp_path / "h.parquet")
    df, meta = io.read_table(out)
    assert len(df) == 2 * 2 * 3 and meta["tip_relief_um"] == [0.0, 10.0]
    for case in ("uncoated", "stiff"):
        none = df[(df["case"] == case) & (df["tip_relief_um"] == 0)]["lte_peak_to_peak_m"].to_numpy()
        ten = df[(df["case"] == case) & (df["tip_relief_um"] == 10)]["lte_peak_to_peak_m"].to_numpy()
        assert np.all(np.diff(none) > 0)  # unmodified: grows with load
        assert ten[1] < ten[0] and ten[1] < ten[2] and ten[1] < 0.5 * none[1]  # relieved: the V near its design load
    from coatgear.stages.ltca_figures import run_ltca_figures

    paths = run_ltca_figures(out, tmp_path)
    assert sorted(p.name for p in paths) == ["ltca_harris_map.png", "ltca_harris_map.svg"]


def test_api_ltca_of_a_modified_case():
    from coatgear import api

    cfg = {"cases": {"m": {"gear_pair": {"modifications": {"pinion": {
        "tip_rounding_radius_mm": 0.2, "tip_relief": {"amount_um": 10, "shape": "linear", "start": {"length_mm": 3.0}}}}}}},
        "reference_case": "m"}
    res = api.ltca(cfg, "m")
    plain = api.ltca()  # the paper defaults: the sharp pair
    assert res.summary()["lte_mean_m"] > plain.summary()["lte_mean_m"]  # the relieved pinion tip opens a gap
    finite = np.isfinite(res.gap_m)
    assert np.max(res.gap_m[finite]) >= 10e-6 and np.all(plain.gap_m[np.isfinite(plain.gap_m)] == 0)
