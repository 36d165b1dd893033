"""End to end: a continuation sweep (and a small E_c map) run through Snakemake on a reduced range.

The numba cache is the session's (``numba_cache`` in conftest.py, shared with the other
workflow tests); the workflow runs only the continuation sweeps' targets (and the
brute-force sweep they are compared with).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]

CONFIG = {
    "solver": {"span_mesh_periods": 40, "samples_per_mesh_period": 32},
    "stiffness": {"n_phase": 200},
    "cases": {"uncoated": {"label": "E_c = E_s = 210 GPa", "coating": {"E_GPa": 210.0}},
              "soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0}}},
    "sweeps": {
        "fm": {"parameter": "mesh_frequency_Hz", "start": 3500.0, "step": 500.0, "stop": 4500.0,
               "cases": ["uncoated"], "continuation": True, "span_mesh_periods": 60, "transient_mesh_periods": 40,
               "batch_size": 3},
        "orbits": {"method": "continuation", "parameter": "mesh_frequency_Hz", "start": 3500.0, "stop": 4500.0,
                   "cases": ["uncoated"], "settle_mesh_periods": 60, "compare_with": "fm"},
        "emap": {"method": "continuation", "parameter": "mesh_frequency_Hz", "start": 3500.0, "stop": 4500.0,
                 "cases": ["uncoated"], "settle_mesh_periods": 60, "coating_E_GPa_values": [105.0, 210.0]},
    },
}
TARGETS = ["results/sweeps/orbits/branches.parquet", "results/figures/sweep_orbits_branches.png",
           "results/figures/sweep_orbits_multipliers.svg", "results/figures/sweep_emap_bifurcation_map.png"]


def snakemake(workdir: Path, cache: Path, *args: str) -> str:
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), *args]
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), MPLBACKEND="Agg")
    proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc.stdout + proc.stderr


def job_counts(text: str) -> dict[str, int]:
    if "Nothing to be done" in text:
        return {}
    table = text.split("Job stats:")[1]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M) if m.group(1) != "total"}


@pytest.mark.extended  # CI's second test step
@pytest.mark.slow
def test_continuation_sweep_runs_through_the_workflow(tmp_path, numba_cache):
    from coatgear import io
    from coatgear.figures.catalog import FIGURE_FORMATS

    cache = Path(numba_cache)
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(CONFIG, sort_keys=True))
    planned = job_counts(snakemake(tmp_path, cache, "-n", "-j1", "all"))
    # E_c = 210 GPa of the map is the uncoated case of 'orbits': one run, shared
    assert planned["continuation"] == 2 and planned["continuation_gather"] == 2
    assert planned["continuation_figures_orbits"] == planned["continuation_figures_emap"] == 1
    snakemake(tmp_path, cache, "-j2", *TARGETS)
    res = tmp_path / "results"
    branches, meta = io.read_table(res / "sweeps" / "orbits" / "branches.parquet")
    assert set(branches["sweep"]) == {"orbits"} and set(branches["case"]) == {"uncoated"}
    bif, _ = io.read_table(res / "sweeps" / "orbits" / "bifurcations.parquet")
    assert (bif["type"] == "fold").sum() == 2
    emap, _ = io.read_table(res / "sweeps" / "emap" / "bifurcations.parquet")
    assert set(emap["coating_E_GPa"]) == {105.0, 210.0}
    for kind in ("orbits_branches", "orbits_multipliers", "emap_bifurcation_map"):
        for ext in FIGURE_FORMATS:
            assert (res / "figures" / f"sweep_{kind}.{ext}").stat().st_size > 1000
    logs = [p.read_text() for p in (res / "logs" / "continuation").glob("*.log")]
    assert len(logs) == 2
    assert any("continuation emap uncoated at E_c = 210 GPa; orbits uncoated" in t for t in logs)
    for text in logs:
        assert re.search(r"\d+ points on \d+ branches, bifurcations: \{.*'fold': 2", text), text
        assert re.search(r"branch 0 \(period 1, from branch -1\): \d+ points \(\d+ stable\)", text)
        assert re.search(r"wall [\d.]+ s, CPU [\d.]+ s", text)
    assert job_counts(snakemake(tmp_path, cache, "-n", "-j1", *TARGETS)) == {}
