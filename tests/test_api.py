"""The Python API: a cheap, lazy ``import coatgear``; the README's notebook example; figures; derived cases.

That ``run_case`` gives the pipeline's numbers bit for bit is tested against a workflow
run in tests/test_cli.py (``test_api_run_case_gives_the_pipeline_numbers``).
"""

from __future__ import annotations

import functools
import re
import subprocess
import sys
from pathlib import Path

import pytest

import coatgear
from coatgear.api import derive_case, parse_case_name

REPO = Path(__file__).resolve().parents[1]
SHORT = {"solver": {"span_mesh_periods": 40, "samples_per_mesh_period": 32}, "stiffness": {"n_phase": 200}}


def test_import_coatgear_loads_no_numba_matplotlib_or_pandas():
    code = ("import sys, coatgear; coatgear.run_case; coatgear.simulate; "
            "print(sorted(m for m in ('numba', 'matplotlib', 'pandas', 'snakemake') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True).stdout
    assert out.strip() == "[]"
    assert set(coatgear.__all__) >= {"run_case", "stiffness_table", "simulate", "CaseResult"}
    with pytest.raises(AttributeError):
        coatgear.no_such_thing  # noqa: B018


def test_derived_case_names_round_trip_and_leave_an_unchanged_case_alone():
    cfg = {"cases": {"soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0},
                              "operating": {"speed_pinion_rad_per_s": 100.0, "torque_gear_Nm": 90.0}}}}
    name, entry = derive_case(cfg, "soft", mesh_frequency_Hz=2000, torque_Nm=100.0, thickness_um=30.5)
    assert name == "soft@2000Hz,100Nm,30.5um"
    assert entry["operating"] == {"mesh_frequency_Hz": 2000, "torque_pinion_Nm": 100.0}  # old speed and T_g gone
    assert entry["coating"] == {"E_GPa": 105.0, "thickness_um": 30.5}
    # the coating in words from the resolved values, then the operating point
    assert entry["label"] == "E_c = 105 GPa, h = 30.5 µm, f_m = 2000 Hz, T_p = 100 N m"
    assert parse_case_name(name) == ("soft", {"mesh_frequency_Hz": 2000.0, "torque_Nm": 100.0, "thickness_um": 30.5})
    assert derive_case(cfg, name) == (name, entry)
    assert derive_case(cfg, "soft") == ("soft", cfg["cases"]["soft"])


def test_a_derived_case_label_describes_its_own_coating_never_its_parents():
    cfg = {"cases": {"uncoated": {"label": "E_c = E_s = 210 GPa", "coating": {"E_GPa": 210.0}},
                     "soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0}}}, "reference_case": "uncoated"}
    assert derive_case(cfg, "uncoated", coating_E_GPa=650)[1]["label"] == "E_c = 650 GPa, h = 55 µm"
    assert derive_case(cfg, "soft", thickness_um=0)[1]["label"] == "uncoated (h = 0 µm)"
    assert derive_case(cfg, "soft", coating_E_GPa=210)[1]["label"] == "uncoated (E_c = E_s = 210 GPa)"
    assert derive_case(cfg, "soft", rpm=3000)[1]["label"] == "E_c = 105 GPa, 3000 rpm"  # the parent's coating stays
    # the substrate the user set is the one compared
    steel = dict(cfg, substrate={"E_GPa": 200.0})
    assert derive_case(steel, "soft", coating_E_GPa=200)[1]["label"] == "uncoated (E_c = E_s = 200 GPa)"


def readme_block(heading: str) -> str:
    text = (REPO / "README.md").read_text()
    section = text.split(f"\n## {heading}\n", 1)[1].split("\n## ", 1)[0]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_notebook_example_runs(monkeypatch):
    """The README's Python API example, as written, with a shorter simulation (40 mesh periods)."""
    import matplotlib.figure

    code = readme_block("Python API")
    assert len(code.strip().splitlines()) <= 6
    monkeypatch.chdir(REPO)  # the example names config/config.yaml
    monkeypatch.setattr(coatgear.api, "run_case", functools.partial(coatgear.api.run_case, **SHORT))
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102 - the README's own example
    results = [v for v in namespace.values() if isinstance(v, coatgear.CaseResult)]
    assert len(results) == 1
    r = results[0]
    assert re.fullmatch(r"soft@3000rpm,100Nm,cfg[0-9a-f]{8}", r.name)
    assert r.plan.resolved["operating"]["torque_gear_Nm"] == 150.0
    assert r.metrics["mesh_frequency_Hz"].iloc[0] == pytest.approx(800.0)
    assert "DTE delta peak-to-peak" in r.summary()
    figures = [r.plot_stiffness(), r.plot_response("x_p"), r.plot_time("W_N")]
    assert all(isinstance(f, matplotlib.figure.Figure) and f.axes for f in figures)
    assert len(figures[1].axes) == 4
    # the notebook helpers run the stages' own calls: the same table, the same response
    import pandas as pd

    table = coatgear.stiffness_table("config/config.yaml", "soft", torque_Nm=100, **SHORT)
    pd.testing.assert_frame_equal(table, r.stiffness, check_exact=True)
    sim = coatgear.simulate("config/config.yaml", "soft", table=table, rpm=3000, torque_Nm=100, **SHORT)
    pd.testing.assert_frame_equal(sim.response, r.response, check_exact=True)


def test_no_config_means_the_paper_cases_of_the_shipped_config():
    """``run_case(None, name)`` plans the case of config/config.yaml of that name: same physics, same keys."""
    from coatgear.api import _case_plan

    shipped = REPO / "config" / "config.yaml"
    for name in ("soft", "uncoated", "stiff"):
        own, theirs = _case_plan(None, name, {}), _case_plan(shipped, name, {})
        assert [own.key(s) for s in ("stiffness", "dynamics", "analysis")] == \
            [theirs.key(s) for s in ("stiffness", "dynamics", "analysis")], name
        assert own.label == theirs.label
    assert _case_plan(None, None, {}).name == "uncoated"  # the reference case
