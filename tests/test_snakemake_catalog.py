"""Snakemake catalog conventions that a lint run cannot see.

- The per-rule conda environments (``workflow/envs/*.yaml``) pin exactly the versions of
  ``requirements.lock``, with everything the lock says those packages pull in, and cover the
  third-party packages their stages import.
- Every figure of the catalogue and every table the report lists has a caption.
- The workflow used as a Snakemake module from another directory plans its jobs, with
  every report entry captioned, every job rule's resources declared and every script rule
  in a conda environment.

``snakemake --lint`` and ``snakefmt --check .`` themselves run in CI (``.ci/run``).
"""

from __future__ import annotations

import ast
import json
import os
import re
import subprocess
import sys
from functools import lru_cache
from importlib.metadata import packages_distributions, version
from pathlib import Path

import pytest
import yaml

from coatgear.config.codehash import import_closure, module_file
from coatgear.figures.catalog import CASE_FIGURES, CONTINUATION_FIGURES, SWEEP_FIGURES

ROOT = Path(__file__).resolve().parents[1]
ENVS = ROOT / "workflow" / "envs"
REPORT = ROOT / "workflow" / "report"

# The stages whose code each environment runs (the rules' `conda:` say which rule uses which).
ENV_STAGES = {
    "compute": ["coatgear.stages.stiffness", "coatgear.stages.dynamics", "coatgear.stages.analysis",
                "coatgear.stages.sweep", "coatgear.stages.continuation", "coatgear.stages.summary"],
    "figures": ["coatgear.stages.figures", "coatgear.stages.continuation_figures"],
    "report": ["coatgear.stages.report"],
}


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _lock() -> tuple[dict[str, str], dict[str, set[str]]]:
    """requirements.lock: {package: version} and {package: the packages it pulls in} (from `# via`)."""
    pins, parents, current = {}, {}, None
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if m := re.match(r"^([A-Za-z0-9_.-]+)==(\S+)", line):
            current = _normal(m.group(1))
            pins[current], parents[current] = m.group(2), set()
        elif current and (m := re.match(r"^\s+#\s+(?:via\s+)?([A-Za-z0-9_.-]+)\s*$", line)):
            parents[current].add(_normal(m.group(1)))
    pulls = {}
    for child, ps in parents.items():
        for p in ps:
            pulls.setdefault(p, set()).add(child)
    return pins, pulls


def _env_pins(name: str) -> dict[str, str]:
    env = yaml.safe_load((ENVS / f"{name}.yaml").read_text())
    pip = [d for d in env["dependencies"] if isinstance(d, dict)]
    assert len(pip) == 1 and set(pip[0]) == {"pip"}, f"{name}.yaml: one pip: section expected"
    pins = {}
    for req in pip[0]["pip"]:
        m = re.fullmatch(r"([A-Za-z0-9_.-]+)==(\S+)", req)
        assert m, f"workflow/envs/{name}.yaml: {req!r} is not pinned with =="
        pins[_normal(m.group(1))] = m.group(2)
    return pins


@lru_cache(maxsize=None)
def _distributions() -> dict[str, list[str]]:
    return packages_distributions()


@lru_cache(maxsize=None)
def _top_level_imports(module: str) -> frozenset[str]:
    found = set()
    for node in ast.walk(ast.parse(module_file(module).read_bytes())):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
            [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
        found.update(n.split(".")[0] for n in names)
    return frozenset(found)


def _third_party_imports(modules: list[str]) -> set[str]:
    """Distributions imported by the coatgear modules a stage reaches (imports inside functions too)."""
    seen, todo = set(), list(modules)
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        parts = m.split(".")
        todo += [".".join(parts[:i]) for i in range(2, len(parts))]  # packages' __init__ run on import
        todo += import_closure(m)
    found = set()
    for top in set().union(*(_top_level_imports(m) for m in seen)):
        if top not in sys.stdlib_module_names and top != "coatgear":
            found.update(_normal(d) for d in _distributions().get(top, [top]))
    return found


@pytest.mark.parametrize("env", sorted(ENV_STAGES))
def test_conda_env_pins_are_the_lock(env):
    pins = _env_pins(env)
    lock, pulls = _lock()
    wrong = {p: (v, lock.get(p, version(p))) for p, v in pins.items() if v != lock.get(p, version(p))}
    assert not wrong, (f"workflow/envs/{env}.yaml pins differ from requirements.lock (a package the lock "
                       f"does not list: from the tested environment), pinned vs expected: {wrong}")
    missing = {c for p in pins for c in pulls.get(p, ()) if c not in pins}
    assert not missing, f"workflow/envs/{env}.yaml lacks what its pins pull in (requirements.lock): {sorted(missing)}"
    needed = _third_party_imports(ENV_STAGES[env])
    assert needed - set(pins) == set(), (f"workflow/envs/{env}.yaml lacks packages its stages import: "
                                         f"{sorted(needed - set(pins))}")
    assert (ENVS / f"{env}.post-deploy.sh").is_file(), f"{env}.post-deploy.sh installs coatgear into the env"


def test_every_catalogue_figure_and_table_has_a_caption():
    wanted = [f"figures/{f.stem}" for f in CASE_FIGURES] + [f"sweeps/{f.kind}" for f in SWEEP_FIGURES]
    wanted += [f"continuation/{f.kind}" for f in CONTINUATION_FIGURES]
    wanted += [f"tables/{t}" for t in ("summary", "claims", "points", "poincare", "branches", "bifurcations")]
    wanted += ["workflow", "report"]
    empty = [w for w in wanted if not (REPORT / f"{w}.rst").is_file() or not (REPORT / f"{w}.rst").read_text().strip()]
    assert not empty, f"missing or empty captions under workflow/report/: {empty}"


def test_captions_render_without_rst_errors():
    """Snakemake renders each caption with Jinja, then docutils: a stray |x| or `x` is an error there."""
    import io

    import jinja2
    from docutils.core import publish_parts

    class Snakemake:  # what the captions use of the job (sweep figures: params.name; tables: wildcards)
        params = type("P", (), {"name": "speed"})
        wildcards = type("W", (), {"sweep": "speed", "csweep": "speed_continuation"})
        config = {"cases": {"soft": {}, "uncoated": {}}}

    for path in sorted(REPORT.rglob("*.rst")):
        text = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(path.read_text()).render(
            snakemake=Snakemake)
        warnings = io.StringIO()
        html = publish_parts(text, writer="html", settings_overrides={"warning_stream": warnings})["body"]
        assert not warnings.getvalue(), f"{path.relative_to(ROOT)}: {warnings.getvalue()}"
        assert html.strip(), path


MODULE_SNAKEFILE = """
configfile: {config!r}


module coatgear:
    snakefile:
        {snakefile!r}
    config:
        config


use rule * from coatgear


import json, os
from snakemake.io import is_flagged

_report = []
for _rule in workflow.rules:
    for _f in _rule.output:
        if is_flagged(_f, "report"):
            _c = _f.flags["report"].caption
            _report.append([_rule.name, str(_f), None if _c is None else _c.get_path_or_uri(secret_free=True)])
with open("rules.json", "w") as _out:
    json.dump({{"source": os.environ.get("COATGEAR_SOURCE"), "report": _report,
               "script": {{r.name: r.is_script for r in workflow.rules}},
               "target": {{r.name: r.norun for r in workflow.rules}},
               "conda": {{r.name: None if r.conda_env is None else str(r.conda_env) for r in workflow.rules}},
               "resources": {{r.name: sorted(r.resources) for r in workflow.rules}}}}, _out)
"""


def test_workflow_as_a_module_from_another_directory(tmp_path):
    """`module coatgear: snakefile: <checkout>/Snakefile` + `use rule * from coatgear` plans every job."""
    (tmp_path / "Snakefile").write_text(MODULE_SNAKEFILE.format(config=str(ROOT / "config" / "config.yaml"),
                                                                snakefile=str(ROOT / "Snakefile")))
    env = dict(os.environ)  # the session's numba and parsed-import caches (conftest.py)
    env.pop("COATGEAR_SOURCE", None)
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "-j1", "all"], cwd=tmp_path, env=env,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    planned = dict(re.findall(r"^(\w+)\s+(\d+)$", out.stdout, re.M))
    for rule in ("stiffness", "warm_numba", "simulate", "analyse", "summary", "figures", "report", "sweep_gather"):
        assert int(planned.get(rule, 0)) >= 1, f"{rule} not planned:\n{out.stdout[-2000:]}"
    assert not (tmp_path / "results").exists() or not any((tmp_path / "results").rglob("*.parquet"))

    rules = json.loads((tmp_path / "rules.json").read_text())
    assert Path(rules["source"]) == ROOT  # where the conda environments install coatgear from
    assert {Path(f).name for _, f, _ in rules["report"]} >= {"report.html", "summary.parquet", "claims.parquet"}
    for rule, path, caption in rules["report"]:
        assert caption and Path(caption).is_file() and Path(caption).read_text().strip(), (rule, path, caption)
    svg = [f for _, f, _ in rules["report"] if f.endswith(".svg") and "sweep_" in f]
    assert svg, "the sweep figures' SVGs are in the report"
    for rule, is_target in rules["target"].items():
        if not is_target:
            assert {"mem_mb", "disk_mb", "runtime"} <= set(rules["resources"][rule]), rule
    for rule, is_script in rules["script"].items():
        if is_script:
            conda = rules["conda"][rule]
            assert conda and (ROOT / "workflow" / "rules" / conda).resolve().is_file(), (rule, conda)
