"""Stages without Snakemake: each job imports only what it runs, and logs what it did."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from coatgear.config import plan_workflow, validate_config
from coatgear.io import canonical_json, read_metadata, read_table

from coatgear.stages.job import run_job

CONFIG = {"solver": {"span_mesh_periods": 12, "samples_per_mesh_period": 16}, "stiffness": {"n_phase": 200},
          "cases": {"uncoated": {"coating": {"E_GPa": 210.0}}}}


@pytest.fixture(scope="module")
def plan():
    return plan_workflow(validate_config(CONFIG))


def _run_isolated(code: str, cwd: Path) -> set[str]:
    """Run *code* in a fresh interpreter; return the modules it imported, and their top-level packages."""
    script = code + "\nimport sys, json\nprint(json.dumps(sorted(sys.modules)))\n"
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, "-c", script], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    modules = set(json.loads(out.stdout.strip().splitlines()[-1]))
    return modules | {m.split(".")[0] for m in modules}


def test_jobs_import_only_what_they_run(plan, tmp_path):
    case = plan.cases["uncoated"]
    spec = {"stiffness": canonical_json(case.stiffness_params), "dynamics": canonical_json(case.dynamics_params),
            "analysis": canonical_json(case.analysis_params)}
    stiffness_code = (f"from coatgear.stages.stiffness import run_stiffness\n"
                      f"run_stiffness({spec['stiffness']!r}, 'k', 'stiffness.parquet')")
    mods = _run_isolated(stiffness_code, tmp_path)
    assert "numba" not in mods and "matplotlib" not in mods and "scipy" not in mods
    runs = {p: f"{p}.parquet" for p in ("response", "periods", "section")}
    mods = _run_isolated(f"from coatgear.stages.dynamics import run_dynamics\n"
                         f"run_dynamics({spec['dynamics']!r}, 'd', 'stiffness.parquet', {runs!r})", tmp_path)
    assert "numba" in mods and "matplotlib" not in mods
    # scipy's interpolate, signal and spatial cost a simulation or sweep job 0.5-1.5 CPU-s each to import
    assert not mods & {"scipy.interpolate", "scipy.signal", "scipy.spatial"}
    outputs = {p: f"{p}.parquet" for p in ("steady", "poincare", "spectrum", "metrics")}
    inputs = {**runs, "stiffness": "stiffness.parquet"}
    mods = _run_isolated(f"from coatgear.stages.analysis import run_analysis\n"
                         f"run_analysis({spec['analysis']!r}, 'a', {inputs!r}, {outputs!r})", tmp_path)
    assert "matplotlib" not in mods  # it re-runs the dynamics at rtol/10 for the uncertainty: numba is used
    metrics = read_table(tmp_path / "metrics.parquet")[0].iloc[0]
    assert "delta_m_p2p_unc" in metrics and "y_p_m_p2p_unc" in metrics
    # the linearised system: only the mesh mode oscillates (heavy support damping), its FRF peak above it
    assert 5000.0 < metrics["f_damped_1_Hz"] < metrics["f_frf_peak_Hz"] < metrics["f_nat_3_Hz"]
    assert 0.1 < metrics["zeta_damped_1"] < 0.2
    summary_cases = {"uncoated": {"label": "u", "E_c_GPa": 210.0, "ingested": False, "thickness_um": 55.0,
                                  "stiffness_params": case.stiffness_params, "metrics": "metrics.parquet",
                                  "stiffness": "stiffness.parquet", "keys": {"stiffness": "k"}}}
    mods = _run_isolated(f"from coatgear.stages.summary import run_summary\n"
                         f"run_summary({canonical_json(summary_cases)!r}, 'summary.parquet')", tmp_path)
    assert "numba" not in mods and "matplotlib" not in mods
    assert read_metadata(tmp_path / "summary.parquet")["stage"] == "summary"


def test_planning_imports_no_table_library(tmp_path):
    # with what the Snakefile imports at parse time (every Snakemake call, a no-op included, pays it)
    mods = _run_isolated("from coatgear.config import plan_workflow, validate_config\n"
                         "import coatgear.figures.catalog, coatgear.stages.fe_validation, coatgear.stages.job\n"
                         f"plan_workflow(validate_config({CONFIG!r}))", tmp_path)
    assert not mods & {"numba", "matplotlib", "pandas", "pyarrow", "scipy"}


def test_run_job_logs_facts_warnings_and_time(tmp_path):
    import warnings

    def stage(x):
        from coatgear.stages.job import logger

        logger.info(f"  doubled {x}")
        warnings.warn("something odd", RuntimeWarning)
        return 2 * x

    log = tmp_path / "logs" / "job.log"
    assert run_job(log, stage, 21, title="demo job", facts={"key": "abc", "rtol": 1e-7}) == 42
    text = log.read_text()
    assert text.startswith("coatgear ") and "demo job" in text and "key: abc" in text and "rtol: 1e-07" in text
    assert "doubled 21" in text and "RuntimeWarning: something odd" in text and "wall " in text


def test_a_script_job_ends_its_process_with_its_outputs_and_log_complete(tmp_path):
    code = ("import sys\n"
            "from pathlib import Path\n"
            "from coatgear.stages.job import logger, run_script_job\n"
            "def stage(path):\n"
            "    Path(path).write_text('table')\n"
            "    logger.info('  wrote the table')\n"
            "    print('to stdout', end='')\n"
            "run_script_job('job.log', stage, 'out.txt', title='demo job', facts={'key': 'abc'})\n"
            "sys.stdout.write('after the job')\n"  # never reached: the process has ended
            "sys.exit(3)\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout == "to stdout", (out.stdout, out.stderr)
    assert (tmp_path / "out.txt").read_text() == "table"
    log = (tmp_path / "job.log").read_text().splitlines()
    assert log[0].endswith("demo job") and "  wrote the table" in log and log[-1].startswith("wall ")
    # a failure leaves as run_job leaves: one line, exit 1
    bad = code.replace("Path(path).write_text('table')", "raise ValueError('cases.x.E_GPa=-1: must be positive')")
    out = subprocess.run([sys.executable, "-c", bad], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert out.returncode == 1 and out.stderr.strip() == "coatgear: demo job: cases.x.E_GPa=-1: must be positive"


def test_run_job_user_error_is_one_line_and_a_bug_keeps_its_traceback(tmp_path, capsys):
    def bad_input():
        raise ValueError("cases.x.coating.E_GPa=-1: must be positive")

    with pytest.raises(SystemExit) as exit_info:
        run_job(tmp_path / "a.log", bad_input, title="stiffness of x")
    assert exit_info.value.code == 1
    err = capsys.readouterr().err
    assert err.strip() == "coatgear: stiffness of x: cases.x.coating.E_GPa=-1: must be positive"
    assert "Traceback" in (tmp_path / "a.log").read_text()  # the log keeps the detail

    def bug():
        raise KeyError("internal")

    with pytest.raises(KeyError):
        run_job(tmp_path / "b.log", bug, title="x")


@pytest.mark.extended  # ≈ 14 CPU-s (the FE table and its 2× refined mesh): CI's extended step
def test_a_case_can_select_the_fe_stiffness_model(tmp_path):
    from coatgear.stages.stiffness import run_stiffness
    from coatgear.stiffness.table import validate_table

    # linear elements: the point is that the stage runs the model the case selects, with the
    # case's settings; the FE model itself, with the default quadratic elements, is tested in
    # tests/test_fe_model.py (the default run). The stage also computes the table on the 2× refined
    # mesh for its uncertainty (tests/test_fe_uncertainty.py): about 14 CPU-s in all.
    fe = {"n_positions": 8, "teeth_per_gear": 3, "contact_size_um": 20.0, "elements_through_layer": 2,
          "element_order": 1}
    config = {**CONFIG, "stiffness": {"model": "fe", "fe": fe},
              "reference_case": "stiff", "cases": {"stiff": {"coating": {"E_GPa": 420.0}}}}
    case = plan_workflow(validate_config(config)).cases["stiff"]
    builtin = plan_workflow(validate_config({**CONFIG, "reference_case": "stiff",
                                             "cases": {"stiff": {"coating": {"E_GPa": 420.0}}}})).cases["stiff"]
    with pytest.raises(ValueError, match="the spec has no stresses"):
        run_stiffness(canonical_json(builtin.stiffness_params), builtin.stiffness_key, tmp_path / "b.parquet",
                      stresses_path=tmp_path / "b_s.parquet")
    assert not (tmp_path / "b.parquet").exists() and not (tmp_path / "b_s.parquet").exists()
    run_stiffness(canonical_json(case.stiffness_params), case.stiffness_key, tmp_path / "k.parquet",
                  stresses_path=tmp_path / "s.parquet")
    # the FE solution's coating stresses, with their change on the 2x refined mesh
    stresses, s_meta = read_table(tmp_path / "s.parquet")
    assert s_meta["friction_coefficient"] == case.resolved["dynamics"]["friction_coefficient"]
    assert len(stresses) >= 16 and set(stresses["gear"]) == {"pinion", "gear"}
    assert (stresses["interface_shear_max_Pa"] > 0).all()
    assert stresses["interface_shear_max_unc_Pa"].notna().all() and (stresses["interface_shear_max_unc_Pa"] >= 0).all()
    table, meta = read_table(tmp_path / "k.parquet")
    validate_table(table)
    assert meta["source"] == "fe" and len(table) == 8
    used = meta["model"]["settings"]  # the case's settings reached the model
    assert {k: used[k] for k in ("n_positions", "teeth_per_gear", "elements_through_layer", "element_order")} == \
        {"n_positions": 8, "teeth_per_gear": 3, "elements_through_layer": 2, "element_order": 1}
    assert used["contact_size_m"] == pytest.approx(20e-6, rel=1e-12)
    assert 2.0e8 < table["k_mesh_N_per_m"].mean() < 5.0e8  # FE mean of the paper pair is 3.3e8 N/m at 420 GPa
