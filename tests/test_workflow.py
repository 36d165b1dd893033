"""End-to-end tests of the Snakemake workflow on a reduced configuration.

Each test works in its own temporary directory with a small config (two cases,
40 mesh periods, 32 samples per period: ``SMALL_CONFIG`` in tests/shared_runs.py) and the
repository's Snakefile. Most inspect, or copy and edit, one run of it, ``base_run``: a run
shared by the whole pytest run (it starts in the background with the first test, see
tests/shared_runs.py). The numba cache is shared between them so the kernels compile once
per session.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from shared_runs import SMALL_CONFIG, SNAKEFILE, write_config

REPO = Path(__file__).resolve().parents[1]
STAGES = ("stiffness", "simulate", "analyse")


def snakemake(workdir: Path, numba_cache: str, *args: str, check: bool = True, popen: bool = False):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), *args]
    env = dict(os.environ, NUMBA_CACHE_DIR=numba_cache, MPLBACKEND="Agg")
    if popen:
        return subprocess.Popen(cmd, cwd=workdir, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
    proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=600)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def planned_jobs(workdir: Path, numba_cache: str) -> dict[str, int]:
    """Jobs a dry run would execute, by rule (empty when nothing is to be done)."""
    out = snakemake(workdir, numba_cache, "-n", "-j1", "all")
    text = out.stdout + out.stderr
    if "Nothing to be done" in text:
        return {}
    table = text.split("Job stats:")[1]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M) if m.group(1) != "total"}


def output_bytes(workdir: Path) -> dict[str, bytes]:
    """Every output's bytes; the report without its run details (date, commit, time per stage)."""
    from coatgear.report.html import strip_run_details

    res = workdir / "results"
    out = {str(p.relative_to(res)): p.read_bytes() for p in sorted(res.rglob("*"))
           if p.is_file() and p.suffix in (".parquet", ".png", ".svg", ".html")
           and p.relative_to(res).parts[0] != "quarantine"}
    return {k: strip_run_details(v.decode("utf-8")).encode("utf-8") if k.endswith(".html") else v
            for k, v in out.items()}


@pytest.fixture(scope="session")
def base_run(shared_runs):
    """``snakemake -j2 all`` of SMALL_CONFIG, once per pytest run (shared with every worker)."""
    return shared_runs["base_run"].result()


def copy_run(src: Path, dst: Path, symlinks: bool = True) -> Path:
    """A copy of a finished run. Leaves out the temporary ``.part`` siblings of atomic writes (coatgear.io): a
    Snakemake call another test makes in the shared run can create one and rename it away while the copy walks
    the folder (seen once: the copy then failed on a vanished checksum record's ``.part``)."""
    shutil.copytree(src, dst, symlinks=symlinks, ignore=shutil.ignore_patterns("*.part"))
    return dst


def variant(base: Path, tmp_path: Path, change) -> Path:
    """A copy of the finished base run (outputs and Snakemake's records) with an edited config."""
    workdir = copy_run(base, tmp_path / "variant")
    config = yaml.safe_load((workdir / "config" / "config.yaml").read_text())
    change(config)
    write_config(workdir, config)
    return workdir


def test_all_outputs_and_noop_rerun(base_run, numba_cache):
    from coatgear.figures.catalog import CASE_FIGURES, FIGURE_FORMATS

    res = base_run / "results"
    for case in SMALL_CONFIG["cases"]:
        for what in ("stiffness", "response", "steady", "poincare", "spectrum", "metrics"):
            assert (res / "cases" / case / f"{what}.parquet").stat().st_size > 0
    for stem in (f.stem for f in CASE_FIGURES):
        for ext in FIGURE_FORMATS:
            assert (res / "figures" / f"{stem}.{ext}").stat().st_size > 1000
    html = (res / "report.html").read_text()
    assert "Paper claims" in html and "data:image/png;base64" in html
    assert not list(res.rglob("*.part"))
    assert planned_jobs(base_run, numba_cache) == {}


def _reordered(value, number_format):
    """The same mapping with keys in reverse order and numbers written another way."""
    if isinstance(value, dict):
        return {k: _reordered(value[k], number_format) for k in reversed(list(value))}
    if isinstance(value, list):
        return [_reordered(v, number_format) for v in value]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    return number_format(value)


def test_same_physics_in_any_key_order_or_number_format_reruns_nothing(base_run, numba_cache, tmp_path):
    config = yaml.safe_load((base_run / "config" / "config.yaml").read_text())
    wd = variant(base_run, tmp_path, lambda c: None)
    # floats written as ints where integral (105.0 -> 105) and ints as floats (40 -> 40.0)
    swapped = _reordered(config, lambda v: int(v) if isinstance(v, float) and v.is_integer() else float(v))
    (wd / "config" / "config.yaml").write_text(yaml.safe_dump(swapped, sort_keys=False, default_flow_style=True))
    assert planned_jobs(wd, numba_cache) == {}


def test_numeric_config_overrides_from_the_command_line(base_run, numba_cache):
    # --config passes nested values as strings; the schema turns them into the numbers it expects
    out = snakemake(base_run, numba_cache, "-n", "-j1", "all", "--config",
                    "solver={span_mesh_periods: 40, samples_per_mesh_period: 32, rtol: 1.0e-6}")
    assert "Nothing to be done" in out.stdout + out.stderr
    out = snakemake(base_run, numba_cache, "-n", "-j1", "all", "--config", "solver={span_mesh_periods: 48}")
    assert re.search(r"^simulate\s+2$", (out.stdout + out.stderr).split("Job stats:")[1], re.M)


def test_logs_name_cases_and_record_what_the_job_did(base_run):
    logs = base_run / "results" / "logs"
    simulate = {p.read_text() for p in (logs / "simulate").glob("*.log")}
    assert len(simulate) == 2
    assert {re.search(r"simulate (\w+)", t).group(1) for t in simulate} == {"soft", "uncoated"}
    for text in simulate:
        assert re.search(r"\d+ accepted steps, \d+ rejected", text) and "mesh frequency 400 Hz" in text
        assert re.search(r"wall [\d.]+ s, CPU [\d.]+ s", text)
    for log in logs.rglob("*.log"):
        assert log.stat().st_size > 0, log


def test_adding_a_case_computes_only_that_case(base_run, numba_cache, tmp_path):
    wd = variant(base_run, tmp_path, lambda c: c["cases"].update(stiff={"label": "E_c = 420 GPa", "coating": {"E_GPa": 420.0}}))
    jobs = planned_jobs(wd, numba_cache)
    assert {s: jobs.get(s, 0) for s in STAGES} == {"stiffness": 1, "simulate": 1, "analyse": 1}
    assert jobs["case_files"] == 1  # only the new case's tables
    assert "warm_numba" not in jobs
    assert jobs["figures"] == jobs["report"] == jobs["summary"] == 1


def test_renaming_or_twin_case_computes_nothing_new(base_run, numba_cache, tmp_path):
    def rename(c):
        c["cases"]["gentle"] = c["cases"].pop("soft")
        c["cases"]["soft_twin"] = dict(c["cases"]["uncoated"], label="same physics")

    jobs = planned_jobs(variant(base_run, tmp_path, rename), numba_cache)
    assert all(jobs.get(s, 0) == 0 for s in STAGES), jobs
    assert jobs["case_files"] == 2  # the two new names get their copies


@pytest.mark.extended  # about 21 s: CI's second test step (the default run measured 312 s in CI)
def test_changing_one_parameter_recomputes_that_case_only(base_run, numba_cache, tmp_path):
    jobs = planned_jobs(variant(base_run, tmp_path, lambda c: c["cases"]["soft"].update(dynamics={"friction_coefficient": 0.1})),
                        numba_cache)
    assert {s: jobs.get(s, 0) for s in STAGES} == {"stiffness": 0, "simulate": 1, "analyse": 1}
    jobs = planned_jobs(variant(base_run, tmp_path / "b", lambda c: c["cases"]["soft"]["coating"].update(thickness_um=30.0)),
                        numba_cache)
    assert {s: jobs.get(s, 0) for s in STAGES} == {"stiffness": 1, "simulate": 1, "analyse": 1}


@pytest.mark.extended  # CI's second test step
@pytest.mark.slow
def test_byte_identical_between_clean_runs_and_job_counts(base_run, numba_cache, tmp_path):
    write_config(tmp_path, SMALL_CONFIG)
    snakemake(tmp_path, numba_cache, "-j1", "all")
    a, b = output_bytes(base_run), output_bytes(tmp_path)
    assert sorted(a) == sorted(b) and len(a) > 30
    assert [k for k in a if a[k] != b[k]] == []


@pytest.mark.extended  # CI's second test step
@pytest.mark.slow
def test_killed_run_completes_identically(base_run, numba_cache, tmp_path):
    write_config(tmp_path, SMALL_CONFIG)
    proc = snakemake(tmp_path, numba_cache, "-j2", "all", popen=True)
    deadline = time.time() + 120
    store = tmp_path / "results" / "store" / "dynamics"
    while time.time() < deadline and not (store.exists() and any(store.glob("*/response.parquet"))):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "results" / "report.html").exists()  # it really was interrupted
    snakemake(tmp_path, numba_cache, "--unlock")  # the lock a killed run leaves behind
    snakemake(tmp_path, numba_cache, "-j2", "all", "--rerun-incomplete")
    a, b = output_bytes(base_run), output_bytes(tmp_path)
    assert sorted(a) == sorted(b) and [k for k in a if a[k] != b[k]] == []


@pytest.mark.extended  # CI's second test step
def test_a_second_run_in_the_same_directory_is_refused(numba_cache, tmp_path):
    write_config(tmp_path, SMALL_CONFIG)
    first = snakemake(tmp_path, numba_cache, "-j1", "all", popen=True)
    try:
        deadline = time.time() + 60
        while time.time() < deadline and not list((tmp_path / ".snakemake" / "locks").glob("*")):
            time.sleep(0.05)
        second = snakemake(tmp_path, numba_cache, "-j1", "all", check=False)
        text = (second.stdout + second.stderr).lower()
        # refused: by the directory lock, or (if it looks first) by the first run's files in progress
        assert second.returncode != 0 and ("lock" in text or "incomplete" in text), text[-2000:]
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.wait()


def test_bad_config_lists_every_field_before_any_job(numba_cache, tmp_path):
    config = yaml.safe_load(yaml.safe_dump(SMALL_CONFIG))
    config["cases"]["soft"]["coating"]["E_GPa"] = -5
    config["dynamics"] = {"damping_ratio": 3.0}
    config["cases"]["uncoated"]["colour"] = "red"
    write_config(tmp_path, config)
    proc = snakemake(tmp_path, numba_cache, "-j1", "all", check=False)
    assert proc.returncode != 0
    err = proc.stderr
    assert "cases.soft.coating.E_GPa" in err and "-5" in err
    assert "dynamics.damping_ratio" in err and "3.0" in err
    assert "colour" in err
    assert "Traceback" not in err
    assert not (tmp_path / "results").exists()


@pytest.mark.extended  # CI's second test step
@pytest.mark.slow
def test_diverging_case_fails_alone_with_keep_going(numba_cache, tmp_path):
    config = yaml.safe_load(yaml.safe_dump(SMALL_CONFIG))
    config["cases"]["wild"] = {"coating": {"E_GPa": 300.0}, "solver": {"max_abs_delta_m": 1e-7}}
    write_config(tmp_path, config)
    proc = snakemake(tmp_path, numba_cache, "-j2", "all", "--keep-going", check=False)
    assert proc.returncode != 0
    assert re.search(r"case 'wild'.*max_abs_delta_m", proc.stderr)
    for case in ("soft", "uncoated"):
        assert (tmp_path / "results" / "cases" / case / "metrics.parquet").exists()
    assert not list((tmp_path / "results" / "store" / "dynamics").rglob("*.part"))


def _outputs_and_records(results: Path) -> dict[str, tuple]:
    """Every file under *results* but the logs: its bytes' sha256 and its modification time (a file
    rewritten with the same bytes is told apart); a checksum record by its sha256 and size."""
    import hashlib
    import json

    out = {}
    for p in sorted(results.rglob("*")):
        rel = p.relative_to(results)
        if not p.is_file() or rel.parts[0] == "logs":
            continue
        if p.parent.name == ".checksums":
            record = json.loads(p.read_text())
            out[str(rel)] = (record["sha256"], record["size"])
        else:
            out[str(rel)] = (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
    return out


@pytest.mark.extended  # CI's second test step
def test_a_failing_run_leaves_every_earlier_output_and_record_as_it_was(base_run, numba_cache, tmp_path):
    """A case that passes planning and fails in its simulate job: the run fails, and nothing it had
    written before is changed or rewritten (no figure, summary, report or case copy is redrawn
    from the plan that job rejected); only the failed case's own content-addressed store files are
    new, each with its record, and check_outputs finds every output intact."""
    from coatgear.check_outputs import problems

    wd = variant(base_run, tmp_path, lambda c: c["cases"].update(
        wild={"coating": {"E_GPa": 300.0}, "solver": {"max_abs_delta_m": 1e-7}}))
    before = _outputs_and_records(wd / "results")
    proc = snakemake(wd, numba_cache, "-j2", "all", check=False)
    assert proc.returncode != 0 and re.search(r"case 'wild'.*max_abs_delta_m", proc.stderr), proc.stderr[-3000:]
    after = _outputs_and_records(wd / "results")
    assert {k: after.get(k) for k in before} == before
    new = sorted(set(after) - set(before))
    assert new and all(k.startswith("store/stiffness/") for k in new), new  # wild's stiffness table and its record
    assert problems(wd / "results") == []


def test_bad_stiffness_table_names_file_and_value(numba_cache, tmp_path):
    (tmp_path / "fe.csv").write_text("angle_deg,k\n0,1\n1,nan\n2,3\n")
    config = yaml.safe_load(yaml.safe_dump(SMALL_CONFIG))
    config["cases"]["fe"] = {"stiffness_table": {"path": "fe.csv", "abscissa": "angle_deg", "abscissa_unit": "deg",
                                                 "quantity": "total", "stiffness": "k", "stiffness_unit": "N/m"}}
    write_config(tmp_path, config)
    proc = snakemake(tmp_path, numba_cache, "-j1", "all", "--keep-going", check=False)
    assert proc.returncode != 0
    last = proc.stderr.strip().splitlines()[-1]  # found while planning: the message is the last line
    assert "fe.csv" in last and "cases.fe.stiffness_table" in last and "nan" in last, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "results").exists()  # before any job


def test_check_outputs_catches_a_missing_figure(base_run, tmp_path):
    from coatgear.check_outputs import problems

    assert problems(base_run / "results") == []
    copy = tmp_path / "results"
    copy_run(base_run / "results", copy, symlinks=False)
    (copy / "figures" / "fig07_x_p_reference.png").unlink()
    assert any("fig07_x_p_reference.png" in p for p in problems(copy))


def _damage(path: Path, how: str) -> None:
    if how == "edit":
        data = bytearray(path.read_bytes())
        data[len(data) // 2] ^= 0xFF  # same size: only the checksum can tell
        path.write_bytes(bytes(data))
    elif how == "truncate":
        path.write_bytes(path.read_bytes()[: path.stat().st_size // 3])
    else:
        path.unlink()


# each kind of damage on each kind of output; the second rotation is CI's second test step
@pytest.mark.slow
@pytest.mark.parametrize("rotation", [0, pytest.param(1, marks=pytest.mark.extended)])
def test_damaged_outputs_are_detected_and_restored_byte_identically(base_run, numba_cache, tmp_path, rotation):
    from coatgear.check_outputs import problems

    wd = copy_run(base_run, tmp_path / "wd")
    res = wd / "results"
    targets = [next((res / "store" / "stiffness").glob("*.parquet")),
               next((res / "store" / "dynamics").glob("*/response.parquet")),
               next((res / "store" / "analysis").glob("*/metrics.parquet")), res / "cases" / "soft" / "steady.parquet",
               res / "summary.parquet", res / "figures" / "fig12_delta_by_case.png", res / "report.html"]
    kinds = ("edit", "truncate", "delete")
    for i, path in enumerate(targets):
        _damage(path, kinds[(i + rotation) % 3])
    found = problems(res)
    for path in targets:
        assert any(str(path) in p for p in found), (path, found)
    out = snakemake(wd, numba_cache, "-j2", "all")
    assert "recomputing it" in out.stderr
    a, b = output_bytes(base_run), output_bytes(wd)
    assert [k for k in a if a.get(k) != b.get(k)] == [] and sorted(a) == sorted(b)
    assert problems(res) == []


@pytest.mark.extended  # CI's second test step
def test_slurm_profile_dry_run(numba_cache, tmp_path):
    write_config(tmp_path, SMALL_CONFIG)
    proc = snakemake(tmp_path, numba_cache, "--profile", str(REPO / "workflow" / "profiles" / "slurm"), "-n", "all")
    text = proc.stdout + proc.stderr
    assert re.search(r"^simulate\s+2$", text.split("Job stats:")[1], re.M)
    assert not (tmp_path / "results" / "store").exists()


@pytest.mark.extended  # CI's second test step
@pytest.mark.slow
def test_sweep_runs_batched_and_extension_computes_only_new_points(base_run, numba_cache, tmp_path):
    # batches of 2 on the absolute grid index round(f/1500): (3000, 4500), (6000, 7500)
    sweep = {"parameter": "mesh_frequency_Hz", "start": 3000.0, "step": 1500.0, "stop": 7500.0, "cases": ["uncoated"],
             "span_mesh_periods": 30, "transient_mesh_periods": 10, "batch_size": 2}
    wd = variant(base_run, tmp_path, lambda c: c.update(sweeps={"fm": sweep}))
    jobs = planned_jobs(wd, numba_cache)
    assert jobs["sweep_batch"] == 2 and jobs.get("simulate", 0) == 0
    snakemake(wd, numba_cache, "-j2", "all")
    from coatgear import io

    points, _ = io.read_table(wd / "results" / "sweeps" / "fm" / "points.parquet")
    assert list(points["value"]) == [3000.0, 4500.0, 6000.0, 7500.0]
    for kind in ("bifurcation", "frequency_response", "periodicity"):
        assert (wd / "results" / "figures" / f"sweep_fm_{kind}.png").stat().st_size > 1000
    assert "sweep_fm_bifurcation" not in (base_run / "results" / "report.html").read_text()
    assert "Sweep &#x27;fm&#x27;" in (wd / "results" / "report.html").read_text()
    config = yaml.safe_load((wd / "config" / "config.yaml").read_text())
    config["sweeps"]["fm"]["stop"] = 9000.0
    write_config(wd, config)
    jobs = planned_jobs(wd, numba_cache)
    assert jobs["sweep_batch"] == 1  # the one new point, in a new batch; the others are kept


def test_figures_are_300_dpi_and_svgs_under_1_mb(base_run):
    import struct

    figures = sorted(p for p in (base_run / "results" / "figures").glob("*.*") if p.is_file())
    assert len(figures) > 10
    for path in figures:
        data = path.read_bytes()
        if path.suffix == ".png":
            i = data.index(b"pHYs")
            ppm_x, ppm_y, unit = struct.unpack(">IIB", data[i + 4:i + 13])
            assert unit == 1 and round(ppm_x * 0.0254) >= 300 and ppm_x == ppm_y, path.name
        else:
            assert len(data) < 1_000_000, f"{path.name}: {len(data)} bytes"


def test_report_opens_in_headless_chromium(base_run, tmp_path):
    """Every figure of the real report loads, no console error; the screenshot goes to tmp_path
    (and to $COATGEAR_REPORT_SCREENSHOT if set, to look at)."""
    from test_report_browser import assert_report_loads, check_in_chromium

    from coatgear.figures.catalog import CASE_FIGURES
    from coatgear.figures.catalog_stresses import STRESS_FIGURES

    shot = tmp_path / "report_screenshot.png"
    result = check_in_chromium(base_run / "results" / "report.html", shot)
    # the case figures and, in the section "Coating stresses", the stress figures of the cases (this small
    # config has no speed sweep)
    assert_report_loads(result, n_figures=len(CASE_FIGURES) + len(STRESS_FIGURES))
    assert shot.stat().st_size > 10_000
    if os.environ.get("COATGEAR_REPORT_SCREENSHOT"):
        shutil.copyfile(shot, os.environ["COATGEAR_REPORT_SCREENSHOT"])
    html = (base_run / "results" / "report.html").read_text()
    assert "Time per stage" in html and "run date" in html and "N/µm" in html


def test_the_fe_validation_target_reruns_the_report_with_its_fe_section(base_run, tmp_path, numba_cache):
    """After `all`, `snakemake fe_validation` plans the report again, with the FE tables as its inputs: the
    target is read from the command line, since Snakemake sets its dag settings only after the Snakefile is
    parsed (the first fe_validation once left the report without its FE section). `all` alone does not."""
    workdir = variant(base_run, tmp_path, lambda c: None)
    out = snakemake(workdir, numba_cache, "-n", "-j1", "fe_validation")
    table = (out.stdout + out.stderr).split("Job stats:")[1]
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}
    assert jobs.get("report") == 1 and jobs.get("fe_validation_gather") == 1, jobs
    assert planned_jobs(workdir, numba_cache) == {}
