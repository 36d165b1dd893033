"""The ``coatgear`` command: help, exit codes, check, run/show through Snakemake, sweep.

The default run plans (``--dry-run``) and shows a case computed in-process by the stage
functions. A real ``coatgear run`` (one derived case, 40 mesh periods of 32 samples) and
the checks that need it — plain ``snakemake`` then computes nothing, ``run_case`` gives its
numbers bit for bit — are marked ``extended`` (about 15 CPU-s; CI step
``python -m pytest -q -m extended``).
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from coatgear import cli, io

REPO = Path(__file__).resolve().parents[1]
TINY = {
    "solver": {"span_mesh_periods": 40, "samples_per_mesh_period": 32},
    "stiffness": {"n_phase": 200},
    "cases": {"uncoated": {"label": "uncoated", "coating": {"E_GPa": 210.0}}},
}
DERIVED = "uncoated@3000rpm"


def write_config(workdir: Path, config: dict) -> Path:
    (workdir / "config").mkdir(parents=True, exist_ok=True)
    path = workdir / "config" / "config.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=True))
    return path


def coatgear_cmd(workdir: Path, numba_cache: str, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, NUMBA_CACHE_DIR=numba_cache, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "coatgear", *args], cwd=workdir, env=env, capture_output=True,
                          text=True, timeout=600)


def snakemake_jobs(workdir: Path, numba_cache: str, *targets: str) -> dict[str, int]:
    """Jobs a dry run of plain ``snakemake`` would execute for *targets*, by rule."""
    env = dict(os.environ, NUMBA_CACHE_DIR=numba_cache)
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "-n", "-j1", *targets],
                          cwd=workdir, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    text = proc.stdout + proc.stderr
    if "Nothing to be done" in text:
        return {}
    table = text.split("Job stats:")[1]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M) if m.group(1) != "total"}


# --------------------------------------------------------------------------- help and usage
def test_every_command_has_help(capsys):
    for argv in ([], ["run"], ["check"], ["show"], ["sweep"], ["init"]):
        with pytest.raises(SystemExit) as exit_:
            cli.main(argv + ["--help"])
        assert exit_.value.code == 0
        out = capsys.readouterr().out
        assert out.startswith(f"usage: coatgear {' '.join(argv)}".rstrip())
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    run_help = capsys.readouterr().out
    for option in ("--rpm", "--mesh-frequency", "--torque", "--coating-E", "--thickness", "--configfile", "--dry-run"):
        assert option in run_help


def test_module_entry_points_print_help(capsys):
    proc = subprocess.run([sys.executable, "-m", "coatgear", "--help"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("usage: coatgear"), proc.stderr
    from coatgear import check_outputs

    with pytest.raises(SystemExit) as exit_:
        check_outputs.main(["--help"])  # help, not a results folder named --help
    assert exit_.value.code == 0 and capsys.readouterr().out.startswith("usage: python -m coatgear.check_outputs")


def test_usage_errors_exit_2(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    write_config(tmp_path, TINY)
    with pytest.raises(SystemExit) as exit_:
        cli.main(["run", "uncoated", "--rpm", "3000", "--mesh-frequency", "800"])  # one speed only
    assert exit_.value.code == 2
    assert cli.main(["run", "nosuch", "-n"]) == 2
    assert "cases: no case named 'nosuch' (cases: uncoated)" in capsys.readouterr().err
    assert cli.main(["run", "uncoated", "--thickness", "-5", "-n"]) == 2
    err = capsys.readouterr().err
    assert err == "coatgear: run: --thickness (case uncoated@-5um): -5.0 is less than the minimum of 0 (value: -5.0)\n"
    assert cli.main(["show", "uncoated", "--configfile", "missing.yaml"]) == 2
    assert "missing.yaml: no such configuration file" in capsys.readouterr().err
    assert cli.main(["sweep", "nosuch", "-n"]) == 2
    assert "no sweep named 'nosuch'" in capsys.readouterr().err


def test_a_failed_snakemake_run_exits_1_and_the_overlay_adds_only_the_derived_case(tmp_path, monkeypatch):
    write_config(tmp_path, TINY)
    monkeypatch.chdir(tmp_path)
    calls = []

    def failing_snakemake(cmd, filtered):
        overlay = Path(cmd[cmd.index("--configfile") + 2])
        calls.append((cmd, yaml.safe_load(overlay.read_text())))
        assert filtered  # a run's console: one line per job
        return 1

    monkeypatch.setattr(cli, "execute", failing_snakemake)
    assert cli.main(["run", "uncoated", "--torque", "100", "--coating-E", "420"]) == 1
    cmd, overlay = calls[0]
    name = "uncoated@100Nm,420GPa"
    assert overlay == {"cases": {name: {"label": "E_c = 420 GPa, h = 55 µm, T_p = 100 N m",
                                        "coating": {"E_GPa": 420.0}, "operating": {"torque_pinion_Nm": 100.0}}}}
    assert cmd[cmd.index("-j") + 2:cmd.index("--configfile")] == [f"results/cases/{name}/{w}.parquet"
                                                                  for w in cli.CASE_FILES]
    assert cli.main(["show", "uncoated@100xyz"]) == 2


# --------------------------------------------------------------------------- check
def test_check_accepts_the_paper_config(capsys):
    assert cli.main(["check", str(REPO / "config" / "config.yaml")]) == 0
    assert "valid; 6 cases (modified_soft, modified_stiff, modified_uncoated, soft, stiff, uncoated)" in capsys.readouterr().out


def test_check_takes_the_configfile_as_every_command_does(tmp_path, capsys):
    path = write_config(tmp_path, dict(TINY, cases={"uncoated": {"coating": {"E_GPa": -1.0}}}))
    assert cli.main(["check", "--configfile", str(path)]) == 2
    assert capsys.readouterr().err.startswith(f"coatgear: {path}: cases.uncoated.coating.E_GPa")
    assert cli.main(["check", "--configfile", str(REPO / "config" / "config.yaml")]) == 0
    assert "valid; 6 cases" in capsys.readouterr().out
    assert cli.main(["check", str(path), "--configfile", str(REPO / "config" / "config.yaml")]) == 2
    assert "two configurations given" in capsys.readouterr().err


def test_hints_carry_the_configfile_the_user_gave():
    assert cli._config_option("config/config.yaml") == ""
    assert cli._config_option("./config/config.yaml") == ""
    assert cli._config_option("config/my.yaml") == " --configfile config/my.yaml"
    assert cli._config_option("my dir/c.yaml") == " --configfile 'my dir/c.yaml'"


def test_check_prints_every_error_one_line_each(tmp_path, capsys):
    bad = dict(TINY, cases={"uncoated": {"coating": {"E_GPa": -1.0}},
                            "fast": {"operating": {"speed_pinion_rpm": 1e6}}},
               solver={"rtol": 1.0})
    path = write_config(tmp_path, bad)
    assert cli.main(["check", str(path)]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert all(ln.startswith(f"coatgear: {path}: ") for ln in lines)
    assert any("solver.rtol" in ln and "1.0" in ln for ln in lines)
    assert any("cases.uncoated.coating.E_GPa" in ln and "-1.0" in ln for ln in lines)
    (tmp_path / "dup.yaml").write_text("cases: {a: {}}\ncases: {b: {}}\n")
    assert cli.main(["check", str(tmp_path / "dup.yaml")]) == 2
    assert "key 'cases' is given twice" in capsys.readouterr().err
    fast = write_config(tmp_path, dict(TINY, cases={"uncoated": {}, "fast": {"operating": {"speed_pinion_rpm": 1e6}}}))
    assert cli.main(["check", str(fast)]) == 2
    err = capsys.readouterr().err  # the key the user wrote, in its unit
    assert "cases.fast.operating.speed_pinion_rpm=1e+06: mesh frequency 2.667e+05 Hz is above" in err
    assert "(allowed: 37.5 to 187500 rpm)" in err


# --------------------------------------------------------------------------- run (dry), show
def test_run_plans_only_the_named_case_under_the_key_of_the_same_physics(tmp_path, monkeypatch, capfd, numba_cache):
    from coatgear.api import plan_single

    config = dict(TINY, cases={**TINY["cases"], "soft": {"coating": {"E_GPa": 105.0}}})
    write_config(tmp_path, config)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", numba_cache)
    assert cli.main(["run", "uncoated", "--rpm", "3000", "--dry-run"]) == 0
    captured = capfd.readouterr()
    text = captured.out + captured.err
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", text.split("Job stats:")[1], re.M)}
    assert jobs == {"stiffness": 1, "warm_numba": 1, "simulate": 1, "analyse": 1, "case_files": 1, "total": 5}
    assert f"case files: {DERIVED}" in text and not (tmp_path / "results" / "store").exists()
    # the store key it plans is that of the same physics written into the config, in any unit
    config["cases"]["fast"] = {"coating": {"E_GPa": 210.0}, "operating": {"speed_pinion_rad_per_s": 100 * math.pi}}
    same = plan_single(config, "fast")
    assert f"{DERIVED}: uncoated, 3000 rpm -> stiffness {same.stiffness_key}, dynamics {same.dynamics_key}, " \
           f"analysis {same.analysis_key}" in captured.err


@pytest.fixture(scope="module")
def stage_store(tmp_path_factory):
    """The derived case (and, for the comparison, ``uncoated``) computed into results/store/ by the stage
    functions, as the workflow's rules call them."""
    from coatgear.api import plan_single
    from coatgear.stages.analysis import run_analysis
    from coatgear.stages.dynamics import DYNAMICS_PRODUCTS, run_dynamics
    from coatgear.stages.stiffness import run_stiffness

    workdir = tmp_path_factory.mktemp("store")
    write_config(workdir, TINY)
    store = workdir / "results" / "store"
    metrics = {}
    for case in (DERIVED, "uncoated"):
        p = plan_single(TINY, case, base_dir=workdir)
        s_path = run_stiffness(io.canonical_json(p.stiffness_params), p.stiffness_key,
                               store / "stiffness" / f"{p.stiffness_key}.parquet", workdir)
        dyn = {w: store / "dynamics" / p.dynamics_key / f"{w}.parquet" for w in DYNAMICS_PRODUCTS}
        run_dynamics(io.canonical_json(p.dynamics_params), p.dynamics_key, s_path, dyn, cases=case)
        ana = {w: store / "analysis" / p.analysis_key / f"{w}.parquet"
               for w in ("steady", "poincare", "spectrum", "metrics")}
        run_analysis(io.canonical_json(p.analysis_params), p.analysis_key, {**dyn, "stiffness": s_path}, ana)
        metrics[case] = ana["metrics"]
    return workdir, metrics[DERIVED], metrics["uncoated"]


def check_show(workdir: Path, metrics_path: Path, capsys) -> None:
    assert cli.main(["show", DERIVED]) == 0
    out = capsys.readouterr().out
    p2p_um = io.read_table(metrics_path)[0]["delta_m_p2p"].iloc[0] * 1e6
    line = next(ln for ln in out.splitlines() if "DTE delta peak-to-peak" in ln)
    assert float(line.split()[-4]) == pytest.approx(p2p_um, rel=1e-5) and line.endswith(" µm")
    for quantity, unit in (("pinion speed", "rpm"), ("mesh frequency", "kHz"), ("mesh stiffness mean", "N/µm"),
                           ("mesh force max", "N"), ("double-pair contact", "%")):
        assert re.search(rf"^\s+{quantity}\s.*\s{re.escape(unit)}$", out, re.M), quantity
    assert re.search(r"pinion speed\s+3000\s+rpm", out) and re.search(r"mesh frequency\s+0\.8\s+kHz", out)


def test_show_prints_a_computed_case_in_engineering_units(stage_store, monkeypatch, capsys):
    monkeypatch.chdir(stage_store[0])
    check_show(*stage_store[:2], capsys)


def test_show_names_a_case_that_is_not_computed(stage_store, monkeypatch, capsys):
    monkeypatch.chdir(stage_store[0])
    assert cli.main(["show", "uncoated@1200rpm"]) == 1
    err = capsys.readouterr().err
    assert "case 'uncoated@1200rpm' is not computed yet" in err and "run: coatgear run uncoated@1200rpm" in err
    # one missing case of several: nothing is printed but the message
    assert cli.main(["show", "uncoated", "uncoated@1200rpm"]) == 1
    captured = capsys.readouterr()
    assert captured.out == "" and "uncoated@1200rpm" in captured.err


def _metric(path: Path, column: str) -> float:
    return float(io.read_table(path)[0][column].iloc[0])


def test_show_compares_cases_side_by_side_with_the_change_in_percent(stage_store, monkeypatch, capsys):
    workdir, derived, plain = stage_store
    monkeypatch.chdir(workdir)
    assert cli.main(["show", "uncoated", DERIVED]) == 0
    out = capsys.readouterr().out
    assert max(len(line) for line in out.splitlines()) <= 200
    head = next(ln for ln in out.splitlines() if "(reference)" in ln)
    assert head.index("uncoated (reference)") < head.index(DERIVED)
    line = next(ln for ln in out.splitlines() if "DTE delta peak-to-peak" in ln)
    ref, new = _metric(plain, "delta_m_p2p"), _metric(derived, "delta_m_p2p")
    pct = re.search(r"\(([+-][0-9.]+)(?: ± [0-9.]+)? %\)", line)
    assert pct and float(pct.group(1)) == pytest.approx(100 * (new - ref) / ref, rel=0.02, abs=1e-3)
    assert line.endswith(" µm") and line.count("(") == 1  # the reference column has no change
    assert re.search(r"pinion speed\s+1500\s+3000 \(\+100\.0 %\)\s+rpm", out)


def test_show_exports_the_same_numbers_as_csv_and_json(stage_store, monkeypatch, capsys, tmp_path):
    import json

    import pandas as pd

    workdir, derived, plain = stage_store
    monkeypatch.chdir(workdir)
    assert cli.main(["show", DERIVED, "uncoated", "--reference", "uncoated", "--format", "csv",
                     "-o", str(tmp_path / "cmp.csv")]) == 0
    assert capsys.readouterr().out == ""
    table = pd.read_csv(tmp_path / "cmp.csv", float_precision="round_trip").set_index("quantity")
    row = table.loc["DTE delta peak-to-peak"]
    assert row[DERIVED] == _metric(derived, "delta_m_p2p") * 1e6  # full precision: %.17g round-trips
    assert row[f"{DERIVED}_change_pct"] == pytest.approx(100 * (row[DERIVED] / row["uncoated"] - 1), rel=1e-12)
    assert row["uncoated_change_pct"] == 0.0 and row["unit"] == "µm"
    assert cli.main(["show", "uncoated", DERIVED, "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reference"] == "uncoated" and list(data["cases"]) == ["uncoated", DERIVED]
    rows = {r["quantity"]: r for r in data["rows"]}
    assert rows["DTE delta peak-to-peak"][DERIVED] == pytest.approx(row[DERIVED], rel=1e-14)
    assert cli.main(["show", "uncoated", DERIVED, "--reference", "stiff"]) == 2


# --------------------------------------------------------------------------- a real run (CI step: -m extended)
@pytest.fixture(scope="module")
def cli_run(tmp_path_factory, numba_cache):
    workdir = tmp_path_factory.mktemp("cli")
    write_config(workdir, TINY)
    proc = coatgear_cmd(workdir, numba_cache, "run", "uncoated", "--rpm", "3000", "-j2")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return workdir


@pytest.mark.extended
@pytest.mark.slow  # cli_run
def test_a_case_run_by_the_cli_is_not_computed_again_by_snakemake(cli_run, numba_cache, tmp_path):
    import shutil

    assert sorted(p.name for p in (cli_run / "results" / "cases").iterdir()) == [DERIVED]
    assert not (cli_run / "results" / "summary.parquet").exists()  # not `all`: no summary, figures or report
    wd = tmp_path / "wd"
    shutil.copytree(cli_run, wd, symlinks=True)
    config = yaml.safe_load((wd / "config" / "config.yaml").read_text())
    config["cases"]["fast"] = {"operating": {"speed_pinion_rad_per_s": 100 * math.pi}}  # = 3000 rpm
    config["cases"]["fast_rpm"] = {"operating": {"speed_pinion_rpm": 3000}}
    write_config(wd, config)
    targets = [f"results/cases/{c}/{w}.parquet" for c in ("fast", "fast_rpm") for w in cli.CASE_FILES]
    assert snakemake_jobs(wd, numba_cache, *targets) == {"case_files": 2}  # copies out of the store, nothing computed


@pytest.mark.extended
@pytest.mark.slow  # cli_run
def test_api_run_case_and_show_give_the_pipeline_numbers(cli_run, monkeypatch, capsys):
    import coatgear
    import pandas as pd

    monkeypatch.chdir(cli_run)
    check_show(cli_run, cli_run / "results" / "cases" / DERIVED / "metrics.parquet", capsys)
    result = coatgear.run_case("config/config.yaml", "uncoated", rpm=3000)
    assert result.name == DERIVED
    for what in cli.CASE_FILES:
        pipeline, _ = io.read_table(cli_run / "results" / "cases" / DERIVED / f"{what}.parquet")
        pd.testing.assert_frame_equal(getattr(result, what), pipeline, check_exact=True)


# --------------------------------------------------------------------------- sweep
def test_sweep_runs_one_named_sweep_through_the_workflow(tmp_path, numba_cache, monkeypatch, capfd):
    sweep = {"parameter": "mesh_frequency_Hz", "values": [3000.0, 4500.0], "cases": ["uncoated"],
             "span_mesh_periods": 30, "transient_mesh_periods": 10, "batch_size": 2}
    write_config(tmp_path, dict(TINY, sweeps_full={"fm": sweep, "other": dict(sweep, values=[5000.0])}))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", numba_cache)
    assert cli.main(["sweep", "fm", "--dry-run"]) == 0
    captured = capfd.readouterr()
    table = (captured.out + captured.err).split("Job stats:")[1]
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}
    assert jobs["sweep_batch"] == 1 and jobs["sweep_gather"] == 1 and "simulate" not in jobs  # not `other`
    assert not (tmp_path / "results" / "store").exists()


# --------------------------------------------------------------------------- the console of run and sweep
SNAKEMAKE_CONSOLE = """Using workflow specific profile profiles/default for setting default command line arguments.
Config file config/config.yaml is extended by additional config specified via the command line.
Assuming unrestricted shared filesystem usage.
Building DAG of jobs...
Using shell: /usr/bin/bash
Provided cores: 2
Rules claiming more threads will be scaled down.
Job stats:
job           count
----------  -------
simulate          1
case_files        1
total             2

Select jobs to execute...
Execute 1 jobs...

[Thu Dec 24 14:26:47 2026]
Job 3: simulate: soft@1800rpm [b4b0171c8de747b5377d]
Reason: Missing output files: results/store/dynamics/b4b0171c8de747b5377d/response.parquet
[Thu Dec 24 14:26:49 2026]
Finished jobid: 3 (Rule: simulate)
1 of 2 steps (50%) done
localjob 0: case files: """ + "soft@1800rpm, " * 30 + """
WARNING: something the user must read
Complete log(s): /work/main/.snakemake/log/x.snakemake.log
Elapsed time: 0:00:02.1
"""


def test_the_console_of_a_run_is_one_line_per_job_and_a_total():
    lines = list(cli.console_lines(SNAKEMAKE_CONSOLE.splitlines(keepends=True)))
    assert lines[0] == "[1] simulate: soft@1800rpm [b4b0171c8de747b5377d]"
    assert lines[1].startswith("[2] case files: soft@1800rpm, ") and lines[1].endswith("…")
    assert lines[2] == "WARNING: something the user must read"  # what Snakemake says beyond bookkeeping passes
    assert re.fullmatch(r"2 jobs in \d+\.\d s", lines[3]) and len(lines) == 4
    assert max(map(len, lines)) <= cli.MAX_LINE
    assert list(cli.console_lines(["Building DAG of jobs...\n", "Nothing to be done (all requested files are "
                                                                 "present and up to date).\n"])) == \
        ["nothing to compute: every output is up to date"]


def test_figures_draws_the_case_figures_of_just_the_cases_named(stage_store, monkeypatch, capsys, tmp_path):
    from coatgear.figures.catalog import CASE_FIGURES

    workdir, _, _ = stage_store
    monkeypatch.chdir(workdir)
    out = tmp_path / "cmp"
    assert cli.main(["figures", "uncoated", DERIVED, "--out", str(out)]) == 0
    assert f"{2 * len(CASE_FIGURES)} files of 2 cases in {out}/ (differences from uncoated)" in capsys.readouterr().err
    assert sorted(p.name for p in out.glob("*.png")) == sorted(f"{f.stem}.png" for f in CASE_FIGURES)
    summary = io.read_table(out / "summary.parquet")[0]
    assert sorted(summary["case"]) == sorted(["uncoated", DERIVED])
    assert not (workdir / "results" / "figures").exists()  # the workflow's figures are not touched
    assert cli.main(["figures", "uncoated", "uncoated@1200rpm", "--out", str(tmp_path / "x")]) == 1
    assert "not computed yet" in capsys.readouterr().err and not (tmp_path / "x").exists()
