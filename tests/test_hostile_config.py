"""Hostile configurations (issue #24): each refused at plan time, in one line naming the key the
user wrote, with no traceback and nothing written under results/.

The numeric keys are generated from the schema itself, so a key added to
src/coatgear/config/schema.yaml is covered without touching this file.
"""

from __future__ import annotations

import copy
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from coatgear import cli
from coatgear.config import ConfigError, validate_config
from coatgear.config.schema import BASE_SECTIONS, load_schema

REPO = Path(__file__).resolve().parents[1]
SNAKEFILE = REPO / "Snakefile"
MINIMAL = {"reference_case": "soft", "cases": {"soft": {}}}
SWEEP = {"parameter": "mesh_frequency_Hz", "cases": ["soft"], "values": [1000.0]}
NON_FINITE = (math.nan, math.inf, -math.inf, "nan", "-inf")  # strings: what `--config key=nan` passes


def problems(exc: ConfigError) -> list[str]:
    return [ln.strip() for ln in str(exc).splitlines() if ln.strip() and ln.strip() != "invalid configuration:"]


MIN_ITEMS: dict = {}  # array path -> its minItems


def _numeric_paths(schema: dict, root: dict, path: tuple):
    if "$ref" in schema:
        schema = root["$defs"][schema["$ref"].split("/")[-1]]
    types = schema.get("type", ())
    types = {types} if isinstance(types, str) else set(types)
    if types & {"number", "integer"}:
        yield path
    for key, sub in schema.get("properties", {}).items():
        yield from _numeric_paths(sub, root, path + (key,))
    if isinstance(schema.get("items"), dict):
        MIN_ITEMS[path] = schema.get("minItems", 1)
        yield from _numeric_paths(schema["items"], root, path + (0,))
    if isinstance(schema.get("additionalProperties"), dict):  # sweeps.<name>
        yield from _numeric_paths(schema["additionalProperties"], root, path + ("s",))
    for branch in schema.get("oneOf", []) + schema.get("anyOf", []):
        yield from _numeric_paths(branch, root, path)


def numeric_paths() -> list[tuple]:
    """Every numeric key of the schema: base sections, sweeps, and each base key again as a case override."""
    schema = load_schema()
    base = sorted(set(_numeric_paths(schema, schema, ())))
    cases = [("cases", "soft") + p for p in base if p[0] in BASE_SECTIONS]
    return base + cases


def config_with(path: tuple, value) -> dict:
    cfg = copy.deepcopy(MINIMAL)
    if path[0] in ("sweeps", "sweeps_full"):
        cfg[path[0]] = {"s": copy.deepcopy(SWEEP)}
    node = cfg
    for key, nxt in zip(path, path[1:]):
        if isinstance(nxt, int):
            node[key] = [None] * MIN_ITEMS[path[:-1]]
        elif not isinstance(node.get(key), dict):
            node[key] = {}
        node = node[key]
    if isinstance(path[-1], int):
        node[:] = [value] * len(node)
    else:
        node[path[-1]] = value
    return cfg


def test_the_schema_walk_finds_every_kind_of_numeric_key():
    paths = {".".join(map(str, p)) for p in numeric_paths()}
    for key in ("gear_pair.z_pinion", "coating.E_GPa", "stiffness.fe.contact_size_um", "sweeps.s.start",
                "sweeps.s.values.0", "sweeps_full.s.step_y", "cases.soft.coating.E_GPa",
                "cases.soft.stiffness.fe.max_elements", "cases.soft.dynamics.mass_pinion_kg"):
        assert key in paths
    assert len(paths) > 100
    validate_config(MINIMAL)
    validate_config(config_with(("sweeps", "s", "start"), 1000.0))


@pytest.mark.parametrize("path", numeric_paths(), ids=lambda p: ".".join(map(str, p)))
def test_every_numeric_key_refuses_nan_and_infinity_by_its_config_path(path):
    wheres = [".".join(map(str, path))]
    if isinstance(path[-1], int):  # an array of numbers, all of its (minItems) items non-finite
        wheres = [".".join(map(str, path[:-1] + (i,))) for i in range(MIN_ITEMS[path[:-1]])]
    for value in NON_FINITE:
        with pytest.raises(ConfigError) as err:
            validate_config(config_with(path, value))
        assert problems(err.value) == [f"{w}: must be a finite number, got {float(value)!r}" for w in wheres], value


def test_a_non_finite_number_is_refused_wherever_it_stands():
    cfg = copy.deepcopy(MINIMAL)
    cfg["cases"]["soft"]["stiffness_table"] = {"path": "t.csv", "scale": math.nan}
    cfg["limits"] = {"max_jobs": math.inf}
    with pytest.raises(ConfigError) as err:
        validate_config(cfg)
    assert problems(err.value) == ["limits.max_jobs: must be a finite number, got inf",
                                   "cases.soft.stiffness_table.scale: must be a finite number, got nan"]


def test_check_refuses_a_nan_config_in_one_line_per_key(tmp_path, capsys):
    path = tmp_path / "nan.yaml"
    path.write_text("coating: {E_GPa: .inf}\ncases:\n  soft: {coating: {E_GPa: .nan}}\nreference_case: soft\n"
                    "sweeps:\n  s: {parameter: mesh_frequency_Hz, start: .nan, step: 1.0, stop: .inf, cases: [soft]}\n"
                    "  t: {parameter: coating_E_GPa, values: [105.0, .nan], cases: [soft]}\n")
    assert cli.main(["check", str(path)]) == 2
    assert sorted(capsys.readouterr().err.splitlines()) == sorted(f"coatgear: {path}: {line}" for line in (
        "coating.E_GPa: must be a finite number, got inf", "cases.soft.coating.E_GPa: must be a finite number, got nan",
        "sweeps.s.start: must be a finite number, got nan", "sweeps.s.stop: must be a finite number, got inf",
        "sweeps.t.values.1: must be a finite number, got nan"))


@pytest.mark.parametrize("option", ["--rpm", "--mesh-frequency", "--torque", "--coating-E", "--thickness"])
@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN", "1e400"])
def test_cli_options_refuse_nan_and_infinity(option, value, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        cli.main(["run", "soft", f"{option}={value}", "-n"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"coatgear: run: argument {option}: must be a finite number, got {value!r} "
                   f"(see coatgear run --help)"]
    assert not (tmp_path / "results").exists()


def snakemake_dry_run(workdir: Path, config: dict) -> subprocess.CompletedProcess:
    (workdir / "config").mkdir(exist_ok=True)
    (workdir / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    env = dict(os.environ, MPLBACKEND="Agg", COATGEAR_CACHE_DIR=str(workdir / ".cache"))
    return subprocess.run([sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-n", "-j1"], cwd=workdir,
                          env=env, capture_output=True, text=True, timeout=300)
