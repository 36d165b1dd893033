"""Hostile configurations (issue #24): each refused at plan time, in one line naming the key the
user wrote, with no traceback and nothing written under results/.

The numeric keys are generated from the schema itself, so a key added to
src/coatgear/config/schema.yaml is covered without touching this file.
"""

from __future__ import annotations

import copy
import math
import os
import re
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
NON_FINITE = (math.nan, math.inf, -math.inf, "nan", "-inf", ".nan", "-.inf", ".Inf")  # strings: what `--config` passes


def problems(exc: ConfigError) -> list[str]:
    return [ln.strip() for ln in str(exc).splitlines() if ln.strip() and ln.strip() != "invalid configuration:"]


MIN_ITEMS: dict = {}  # array path -> its minItems


def _numeric_paths(schema: dict, root: dict, path: tuple):
    if "$ref" in schema:  # a local JSON pointer: "#/$defs/sweep", "#/properties/dynamics/properties/friction"
        target = root
        for part in schema["$ref"].removeprefix("#/").split("/"):
            target = target[part]
        schema = target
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
    MIN_ITEMS.update({("cases", "soft") + k: v for k, v in list(MIN_ITEMS.items()) if k[0] in BASE_SECTIONS})  # arrays in a case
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
        x = float(value.replace(".", "")) if isinstance(value, str) else value
        assert problems(err.value) == [f"{w}: must be a finite number, got {x!r}" for w in wheres], value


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


def snakemake_dry_run(workdir: Path, config: dict, *args: str) -> subprocess.CompletedProcess:
    (workdir / "config").mkdir(exist_ok=True)
    (workdir / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    env = dict(os.environ, MPLBACKEND="Agg", COATGEAR_CACHE_DIR=str(workdir / ".cache"))
    return subprocess.run([sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-n", "-j1", *args], cwd=workdir,
                          env=env, capture_output=True, text=True, timeout=300)


def test_snakemake_refuses_nan_from_the_config_file_and_from_config_at_plan_time(tmp_path):
    proc = snakemake_dry_run(tmp_path, {"cases": {"soft": {"coating": {"E_GPa": math.nan}}}, "reference_case": "soft"},
                             "--config", "solver={rtol: .nan}")
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "coatgear: invalid configuration:\n  solver.rtol: must be a finite number, got nan\n  " \
           "cases.soft.coating.E_GPa: must be a finite number, got nan\n" in proc.stderr, proc.stderr
    assert not (tmp_path / "results").exists()


# --------------------------------------------------------------------------- names
BAD_NAMES = {
    "../../escaped": "a name starts with a letter or a digit and holds only letters, digits and _ . - @ ,",
    "..": "a name starts with a letter or a digit",
    "a/b": "holds only letters, digits and _ . - @ ,",
    "a..b": "a name must not contain '..'",
    "soft..": "a name must not contain '..'",
    "-x": "a name starts with a letter or a digit",
    "": "a name starts with a letter or a digit",
    "café": "holds only letters, digits",
    "a b": "holds only letters, digits",
    "x" * 65: "it is 65 characters long, and a name is at most 64 characters",
    "y" * 300: "(300 characters) does not match the rule for names (they become folder names): it is 300 characters "
               "long, and a name is at most 64 characters",
    "c" * 20: "it ends in 'c' repeated 20 times, and Snakemake refuses",
    "run" + "ab" * 20: "it ends in 'ab' repeated 20 times",
}


def named(section: str, name) -> dict:
    cfg = copy.deepcopy(MINIMAL)
    if section == "cases":
        cfg["cases"][name] = {}
    else:
        cfg[section] = {name: copy.deepcopy(SWEEP)}
    return cfg


@pytest.mark.parametrize("section", ["cases", "sweeps", "sweeps_full"])
@pytest.mark.parametrize("name", list(BAD_NAMES), ids=lambda n: repr(n[:20]))
def test_every_name_that_becomes_a_path_follows_one_rule_said_in_words(section, name):
    with pytest.raises(ConfigError) as err:
        validate_config(named(section, name))
    [line] = problems(err.value)
    assert line.startswith(f"{section}: ") and "does not match the rule for names (they become folder names): " \
        in line and BAD_NAMES[name] in line, line
    assert "^[" not in line  # words, not a regular expression


@pytest.mark.parametrize("name", ["a", "soft", "soft@3000rpm,100Nm", "v1.2-b_c", "a" + "0123456789" * 6 + "xyz", "c" * 19, "0"])
def test_good_names_are_accepted(name):
    validate_config(named("cases", name))
    validate_config(named("sweeps", name))


def test_the_derived_case_name_limit_is_the_name_limit():
    from coatgear import api
    from coatgear.config.schema import MAX_NAME

    assert api.MAX_CASE_NAME == MAX_NAME == 64


def test_non_string_yaml_keys_are_refused_by_config_path(tmp_path, capsys):
    path = tmp_path / "keys.yaml"
    path.write_text("cases:\n  soft: {}\n  1: {}\n  ~: {}\n  yes: {}\n  2.5: {}\nreference_case: soft\n"
                    "gear_pair: {3: 4}\nsweeps:\n  null: {parameter: mesh_frequency_Hz, values: [1000.0], "
                    "cases: [soft]}\n")
    assert cli.main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [f"coatgear: {path}: {line}" for line in (
        'cases: the name 1 (line 3) is a YAML integer, not a string; write it in quotes ("1") to use it as a name',
        'cases: the name ~ (line 4) is a YAML null (null, ~ or nothing), not a string; write it in quotes ("~") '
        'to use it as a name',
        'cases: the name yes (line 5) is a YAML boolean (true, false, yes, no, on, off), not a string; write it in '
        'quotes ("yes") to use it as a name',
        'cases: the name 2.5 (line 6) is a YAML number, not a string; write it in quotes ("2.5") to use it as a name',
        "gear_pair: the key 3 (line 8) is a YAML integer, not a string",
        'sweeps: the name null (line 10) is a YAML null (null, ~ or nothing), not a string; write it in quotes '
        '("null") to use it as a name')]
    # a mapping given directly (Snakemake's own loader, the API) is checked the same way
    with pytest.raises(ConfigError) as exc:
        validate_config({"cases": {"soft": {}, 7: {}, None: {}}, "reference_case": "soft"})
    assert problems(exc.value) == [
        'cases: the name 7 is a YAML integer, not a string; write it in quotes ("7") to use it as a name',
        'cases: the name None is a YAML null (null, ~ or nothing), not a string; write it in quotes ("None") to '
        'use it as a name']


def test_one_and_true_are_two_keys_and_a_sequence_key_is_refused(tmp_path):
    from coatgear.config import read_yaml

    (tmp_path / "a.yaml").write_text("cases:\n  1: {}\n  true: {}\n")
    with pytest.raises(ConfigError) as err:
        read_yaml(tmp_path / "a.yaml")
    assert len(problems(err.value)) == 2  # both refused; not one silently kept
    (tmp_path / "b.yaml").write_text("cases:\n  ? [a, b]\n  : {}\n")
    with pytest.raises(ConfigError, match=r"b.yaml:2: a key is a YAML sequence; a key must be a string"):
        read_yaml(tmp_path / "b.yaml")


def test_snakemake_refuses_a_sweep_named_to_escape_results_at_plan_time(tmp_path):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    proc = snakemake_dry_run(work, {"cases": {"soft": {}}, "reference_case": "soft",
                                    "sweeps": {"../../escaped": SWEEP, "..": SWEEP}})
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "coatgear: invalid configuration:\n" in proc.stderr
    assert "config/config.yaml: sweeps: '../../escaped' does not match the rule for names" in proc.stderr
    assert "config/config.yaml: sweeps: '..' does not match the rule for names" in proc.stderr
    assert not (work / "results").exists() and not (tmp_path / "escaped").exists()


# --------------------------------------------------------------------------- the config file itself
def _alias_bomb(levels: int = 9) -> str:
    lines = ["l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 10)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\ncases: {soft: {}}\n"


FILES = {  # name: (bytes, the one message after "<path>: ")
    "list.yaml": (b"- a\n- b\n", "the configuration must be a mapping of sections (gear_pair:, cases:, …), not a "
                                 "YAML sequence"),
    "scalar.yaml": (b"hello\n", "the configuration must be a mapping of sections (gear_pair:, cases:, …), not a "
                                "YAML string"),
    "number.yaml": (b"42\n", "the configuration must be a mapping of sections (gear_pair:, cases:, …), not a "
                             "YAML integer"),
    "utf16.yaml": ("cases: {soft: {}}\n".encode("utf-16"), "the configuration is UTF-16 text; save it as UTF-8"),
    "utf16le.yaml": ("cases: {soft: {}}\n".encode("utf-16-le"), "the configuration is not text (it holds NUL "
                                                                 "bytes: a binary or UTF-16 file?); save it as UTF-8"),
    "utf32.yaml": ("cases: {soft: {}}\n".encode("utf-32"), "the configuration is UTF-32 text; save it as UTF-8"),
    "binary.yaml": (bytes(range(256)) * 4, "the configuration is not text (it holds NUL bytes: a binary or UTF-16 "
                                           "file?); save it as UTF-8"),
    "latin1.yaml": ("cases: {café: {}}\n".encode("latin-1"), "the configuration is not UTF-8 text (byte 0xe9 at "
                                                              "offset 11); save it as UTF-8"),
    "big.yaml": (b"cases: {soft: {}}\n" + b"#" * 1_500_000 + b"\n", "the configuration is 1.5 MB; at most 1 MB is "
                                                                    "read"),
    "bomb.yaml": (_alias_bomb().encode(), re.compile(r"YAML aliases \(\*name\) would expand the configuration from "
                                                     r"\d+ to 1\.\d+e\+09 nodes; at most 100,000 more are allowed "
                                                     r"\(an alias bomb\?\)")),
    "recursive.yaml": (b"cases: &c {soft: *c}\n", None),
    "deep.yaml": (b"a: " + b"[" * 3000 + b"]" * 3000 + b"\n", "the configuration is nested too deeply"),
}


# A guard against a hang, not a speed target: an unguarded loader takes minutes on these inputs
# (the alias bomb: 1e9 nodes); how fast they are refused is benchmarks/bench_hostile_loader.py's.
HANG_GUARD_S = 60.0


def _within(seconds: float, fn, *args):
    """fn(*args) in a daemon thread: its result, or a failure (not a hung test run) if it takes longer."""
    import threading

    out = {}

    def work():
        try:
            out["value"] = fn(*args)
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            out["error"] = exc

    worker = threading.Thread(target=work, daemon=True)
    worker.start()
    worker.join(timeout=seconds)
    assert not worker.is_alive(), f"{getattr(fn, '__name__', fn)}{args} took more than {seconds} s"
    if "error" in out:
        raise out["error"]
    return out["value"]


@pytest.mark.parametrize("name", list(FILES))
def test_a_hostile_config_file_is_refused_in_one_line(name, tmp_path, capsys):
    data, message = FILES[name]
    path = tmp_path / name
    path.write_bytes(data)
    assert _within(HANG_GUARD_S, cli.main, ["check", str(path)]) == 2
    [line] = capsys.readouterr().err.splitlines()
    if message is None:  # a recursive alias: named by line
        assert line == f"coatgear: {path}:1: an alias refers to a node that holds it (a recursive structure); a " \
                       f"configuration is a tree"
    elif isinstance(message, re.Pattern):
        assert message.fullmatch(line.removeprefix(f"coatgear: {path}: ")), line
    else:
        assert line == f"coatgear: {path}: {message}"


def test_paths_that_are_not_files_are_refused_without_being_opened(tmp_path, capsys):
    from coatgear.config import read_yaml

    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    (tmp_path / "dir.yaml").mkdir()
    (tmp_path / "link.yaml").symlink_to(tmp_path / "gone.yaml")
    cases = [(fifo, "a FIFO (named pipe)"), (tmp_path / "dir.yaml", "a directory"),
             (Path("/dev/null"), "a character device"), (tmp_path / "link.yaml", "a broken symbolic link")]
    for path, kind in cases:
        with pytest.raises(ConfigError) as err:
            _within(HANG_GUARD_S, read_yaml, path)
        assert str(err.value) == f"{path}: the configuration is {kind}, not a file"
    assert _within(HANG_GUARD_S, cli.main, ["check", str(fifo)]) == 2
    assert capsys.readouterr().err == f"coatgear: {fifo}: the configuration is a FIFO (named pipe), not a file\n"


def test_a_config_that_is_not_a_mapping_is_refused_by_validate_config_too():
    for value in ([1, 2], "text", 3):
        with pytest.raises(ConfigError) as err:
            validate_config(value)
        assert str(err.value).startswith("<top>: the configuration must be a mapping of sections")


def test_utf8_with_a_bom_and_merge_keys_are_valid_yaml(tmp_path):
    from coatgear.config import load_config

    text = (
        "coating: &c {thickness_um: 20.0, poisson: 0.3}\n"
        "cases:\n"
        "  soft: {coating: {<<: *c, E_GPa: 105.0}}\n"
        "  stiff:\n    coating:\n      <<: *c\n      E_GPa: 420.0\n      thickness_um: 30.0\n"
        "reference_case: soft\n")
    path = tmp_path / "merge.yaml"
    path.write_bytes(text.encode("utf-8-sig"))
    cfg = load_config(path)
    assert cfg["cases"]["soft"]["coating"] == {"thickness_um": 20.0, "poisson": 0.3, "E_GPa": 105.0}
    assert cfg["cases"]["stiff"]["coating"] == {"thickness_um": 30.0, "poisson": 0.3, "E_GPa": 420.0}
    # a key given twice is still refused beside a merge key, and an alias may be used a few times
    path.write_text("coating: &c {poisson: 0.3}\ncases:\n  soft: {coating: {<<: *c, E_GPa: 1.0, E_GPa: 2.0}}\n")
    with pytest.raises(ConfigError, match="key 'E_GPa' is given twice"):
        load_config(path)
    path.write_text("v: &v [1.0, 2.0, 3.0]\n" + "".join(f"x{i}: *v\n" for i in range(1000)))
    from coatgear.config import read_yaml

    assert len(read_yaml(path)) == 1001


# --------------------------------------------------------------------------- reference case and physical bounds
@pytest.mark.parametrize("ref, kind", [(["soft"], "a YAML sequence"), (1, "a YAML integer"),
                                       (None, "a YAML null (null, ~ or nothing)"), ({"a": 1}, "a YAML mapping"),
                                       (True, "a YAML boolean (true, false, yes, no, on, off)")])
def test_reference_case_must_be_a_string_naming_a_case(ref, kind):
    with pytest.raises(ConfigError) as err:
        validate_config(dict(MINIMAL, reference_case=ref))
    assert problems(err.value) == [f"reference_case: must be the name of a case (a string), got {kind} {ref!r} "
                                   f"(cases: ['soft'])"]
    with pytest.raises(ConfigError) as err:
        validate_config(dict(MINIMAL, reference_case="nosuch"))
    assert problems(err.value) == ["reference_case: no case named 'nosuch' (cases: ['soft'])"]


def test_face_width_is_at_most_30_modules_named_by_the_key_the_user_wrote(tmp_path):
    from coatgear.config import plan_workflow

    cfg = {"gear_pair": {"face_width_mm": 1.0e6}, "reference_case": "soft",
           "cases": {"soft": {}, "stiff": {"coating": {"E_GPa": 420.0}},
                     "wide": {"gear_pair": {"face_width_mm": 136.0}},
                     "fine": {"gear_pair": {"module_mm": 1.0, "face_width_mm": 135.0}}}}
    with pytest.raises(ConfigError) as err:
        plan_workflow(validate_config(cfg), tmp_path)
    lines = problems(err.value)
    assert lines[0] == ("gear_pair.face_width_mm=1e+06: the face is 2.222e+05 modules wide (module_mm=4.5); at most "
                        "30 modules, 135 mm (the model spreads the load evenly across the face; config/README.md, "
                        "gear_pair)")  # once, for the base key, though two cases inherit it
    assert lines[1].startswith("cases.wide.gear_pair.face_width_mm=136: the face is 30.22 modules wide")
    assert lines[2].startswith("cases.fine.gear_pair.face_width_mm=135: the face is 135 modules wide (module_mm=1)")
    assert len(lines) == 3
    ok = {"gear_pair": {"face_width_mm": 135.0}, "reference_case": "soft", "cases": {"soft": {}}}
    plan_workflow(validate_config(ok), tmp_path)  # exactly 30 modules: accepted
    from coatgear.config.reference import reference_markdown

    assert "at most 30 module_mm (b/m <= 30)" in reference_markdown()


def _body_keys() -> list[str]:
    props = load_schema()["properties"]["dynamics"]["properties"]
    keys = [k for k in props if k.startswith(("mass_", "inertia_")) or k.endswith("stiffness_N_per_m")]
    assert len(keys) >= 5
    return keys


@pytest.mark.parametrize("key", _body_keys())
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf, "-inf", 0])
def test_masses_inertias_and_stiffnesses_are_finite_and_positive(key, value):
    for where, cfg in ((f"dynamics.{key}", dict(MINIMAL, dynamics={key: value})),
                       (f"cases.soft.dynamics.{key}", {"reference_case": "soft",
                                                       "cases": {"soft": {"dynamics": {key: value}}}})):
        with pytest.raises(ConfigError) as err:
            validate_config(cfg)
        [line] = problems(err.value)
        assert line.startswith(f"{where}: ") and ("finite" in line or "less than or equal to the minimum of 0" in line)


# --------------------------------------------------------------------------- stiffness tables
EXAMPLE = (REPO / "config" / "examples" / "fe_table.yaml")


def _table_config(path) -> dict:
    table = dict(yaml.safe_load(EXAMPLE.read_text())["cases"]["fe_table"]["stiffness_table"], path=path)
    return {"reference_case": "soft", "cases": {"soft": {}, "fe": {"stiffness_table": table}}}


def _table_problems(cfg: dict, base_dir: Path) -> list[str]:
    from coatgear.config import plan_cases

    with pytest.raises(ConfigError) as err:
        _within(HANG_GUARD_S, plan_cases, validate_config(cfg), base_dir)
    return problems(err.value)


def test_a_table_path_the_system_cannot_open_is_refused_in_one_line(tmp_path):
    where = "cases.fe.stiffness_table.path"
    os.mkfifo(tmp_path / "fifo.csv")
    (tmp_path / "dir.csv").mkdir()
    long = "t" * 5000 + ".csv"
    for path, message in [
        (5, "must be a file name (a non-empty string), got 5"), ("", "must be a file name (a non-empty string), got ''"),
        (["a.csv"], "must be a file name (a non-empty string), got ['a.csv']"),
        ("fifo.csv", "'fifo.csv' is a FIFO (named pipe), not a table file"),
        ("dir.csv", "'dir.csv' is a directory, not a table file"),
        ("/dev/zero", "'/dev/zero' is a character device, not a table file"),
        (long, f"{long[:40]!r}… (5004 characters) is a path the system cannot use (File name too long), not a "
               f"table file"),
        ("a\x00b.csv", "'a\\x00b.csv' holds a NUL character, which no file name can"),
    ]:
        assert _table_problems(_table_config(path), tmp_path) == [f"{where}: {message}"], path


def test_a_table_with_more_than_a_million_rows_is_refused(tmp_path):
    import numpy as np
    import pandas as pd

    n = 1_000_001
    theta = np.linspace(0.0, 22.5, n)
    table = pd.DataFrame({"theta_p_deg": theta, "k_mesh_N_per_mm": 3.6e5 + 0 * theta})
    table.to_csv(tmp_path / "long.csv", index=False)
    assert _table_problems(_table_config("long.csv"), tmp_path) == [
        "cases.fe.stiffness_table.path: 'long.csv' has more than 1,000,000 rows; a stiffness table has at most "
        "1,000,000 (a mesh period is resampled to a few hundred phases; resample it)"]
    table.to_parquet(tmp_path / "long.parquet")  # the same table (not read back from the CSV: 1 CPU-s less)
    assert _table_problems(_table_config("long.parquet"), tmp_path) == [
        "cases.fe.stiffness_table.path: 'long.parquet' has 1,000,001 rows; a stiffness table has at most "
        "1,000,000 (a mesh period is resampled to a few hundred phases; resample it)"]
    # a table of exactly the limit is not refused for its length
    table.iloc[:1_000_000].to_parquet(tmp_path / "limit.parquet")
    assert not any("rows" in p for p in _refusal_lines(_table_config("limit.parquet"), tmp_path))


def _refusal_lines(cfg: dict, base_dir: Path) -> list[str]:
    from coatgear.config import plan_cases

    try:
        _within(HANG_GUARD_S, plan_cases, validate_config(cfg), base_dir)
    except ConfigError as exc:
        return problems(exc)
    return []


# --------------------------------------------------------------------------- sweeps validated like cases
def _plan_problems(cfg: dict) -> list[str]:
    from coatgear.config import plan_workflow

    with pytest.raises(ConfigError) as err:
        plan_workflow(validate_config(cfg))
    return problems(err.value)


@pytest.mark.parametrize("sweep, line", [
    ({"parameter": "coating_E_GPa", "values": [105.0, 210.0, -100.0]},
     "sweeps.s: point 3 coating_E_GPa = -100: must be > 0 (as coating.E_GPa of a case)"),
    ({"parameter": "coating_E_GPa", "start": 100.0, "step": 1000.0, "stop": 3100.0},
     "sweeps.s: point 4 coating_E_GPa = 3100: must be <= 2000 (as coating.E_GPa of a case)"),
    ({"parameter": "coating_thickness_um", "start": -10.0, "step": 10.0, "stop": 30.0},
     "sweeps.s: point 1 coating_thickness_um = -10: must be >= 0 (as coating.thickness_um of a case)"),
    ({"parameter": "torque_pinion_Nm", "values": [-60.0]},
     "sweeps.s: point 1 torque_pinion_Nm = -60: must be > 0 (as operating.torque_pinion_Nm of a case)"),
    ({"parameter": "mesh_frequency_Hz", "values": [0.0, 1000.0]},
     "sweeps.s: point 1 mesh_frequency_Hz = 0: must be > 0 (as operating.mesh_frequency_Hz of a case)"),
    ({"parameter": "mesh_frequency_Hz", "values": [1000.0], "parameter_y": "coating_E_GPa", "values_y": [-1.0]},
     "sweeps.s: point 1 coating_E_GPa = -1: must be > 0 (as coating.E_GPa of a case)"),
    ({"parameter": "torque_pinion_Nm", "values": [50.0, 60.0, 50.0]},
     "sweeps.s.values: point 3 torque_pinion_Nm = 50 repeats point 1; give each value once"),
    ({"parameter": "mesh_frequency_Hz", "values": [1000.0], "parameter_y": "torque_pinion_Nm",
      "values_y": [60.0, 60.0]}, "sweeps.s.values_y: point 2 torque_pinion_Nm = 60 repeats point 1; give each value once"),
    ({"method": "continuation", "parameter": "mesh_frequency_Hz", "start": 500.0, "stop": 1000.0,
      "coating_E_GPa_values": [100.0, 5000.0]},
     "sweeps.s.coating_E_GPa_values: point 2 coating_E_GPa = 5000: must be <= 2000 (as coating.E_GPa of a case)"),
], ids=lambda v: v if isinstance(v, str) and len(v) < 30 else None)
def test_every_sweep_point_is_checked_against_the_range_of_the_key_it_sets(sweep, line):
    cfg = {"reference_case": "soft", "cases": {"soft": {}}, "sweeps": {"s": dict(sweep, cases=["soft"])}}
    assert _plan_problems(cfg) == [line]


# --------------------------------------------------------------------------- show reads only verified files
def test_show_reports_a_corrupted_store_file_with_the_command_that_recomputes_it(tmp_path, monkeypatch, capsys):
    import pandas as pd

    from coatgear import io
    from coatgear.api import plan_single

    monkeypatch.chdir(tmp_path)
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump({"cases": {"uncoated": {}},
                                                                     "reference_case": "uncoated"}))
    plan = plan_single({"cases": {"uncoated": {}}, "reference_case": "uncoated"}, "uncoated")
    store = tmp_path / "results" / "store"
    metrics = store / "analysis" / plan.analysis_key / "metrics.parquet"
    stiffness = store / "stiffness" / f"{plan.stiffness_key}.parquet"
    for path in (metrics, stiffness):
        path.parent.mkdir(parents=True, exist_ok=True)
        io.write_table(pd.DataFrame({"x": [1.0]}), path)
    metrics.write_bytes(b"garbage, not Parquet")
    assert cli.main(["show", "uncoated"]) == 1
    [line] = capsys.readouterr().err.splitlines()
    assert line.startswith(f"coatgear: case 'uncoated': {metrics.relative_to(tmp_path)} is 20 bytes, ") and \
        "(truncated or edited); it is not shown. Recompute it: coatgear run uncoated" in line, line


def test_a_geometry_error_of_the_base_pair_names_the_base_key_once():
    cfg = {"gear_pair": {"tip_diameter_pinion_mm": 60.0}, "reference_case": "soft",
           "cases": {"soft": {}, "stiff": {"coating": {"E_GPa": 420.0}}}}
    [line] = _plan_problems(cfg)
    assert line == ("gear_pair.tip_diameter_pinion_mm=60: the pinion's tip circle lies inside its base circle (d_b = "
                    "67.6579 mm), so its teeth have no involute flank"), line
    cfg["cases"]["stiff"]["gear_pair"] = {"tip_diameter_pinion_mm": 61.0}
    lines = _plan_problems(cfg)
    assert [ln.split(":")[0] for ln in lines] == ["gear_pair.tip_diameter_pinion_mm=60",
                                                 "cases.stiff.gear_pair.tip_diameter_pinion_mm=61"], lines


# --------------------------------------------------------------------------- what a figure job needs, at plan time
def test_a_coating_map_without_the_uncoated_column_is_refused_at_plan_time():
    """The map's change figure draws every point against E_c = E_s: without that column the
    points would all compute and then the figures job would fail."""
    sweep = {"parameter": "coating_E_GPa", "values": [105.0, 420.0], "parameter_y": "mesh_frequency_Hz",
             "values_y": [1000.0, 2000.0], "cases": ["soft"]}
    cfg = {"reference_case": "soft", "cases": {"soft": {}}, "sweeps": {"m": sweep}}
    assert _plan_problems(cfg) == ["sweeps.m: the coating-modulus axis (105, 420 GPa) must include the substrate "
                                   "modulus E_s = 210 GPa (the uncoated pair, the reference of the map's change "
                                   "figure)"]
    from coatgear.config import plan_workflow

    cfg["sweeps"]["m"]["values"] = [105.0, 209.0, 420.0]  # within 1 % of E_s: the figure's own tolerance
    assert "m" in plan_workflow(validate_config(cfg)).sweeps["sweeps"].specs


# --------------------------------------------------------------------------- the coating against the tooth
K = 1 / 4.5
MODULE_1 = {"module_mm": 1.0, "centre_distance_mm": 91.5 * K, "tip_diameter_pinion_mm": 88.77 * K,
            "tip_diameter_gear_mm": 112.5 * K, "face_width_mm": 20 * K, "bore_diameter_pinion_mm": 45 * K,
            "bore_diameter_gear_mm": 65 * K}  # the paper's pair scaled to module 1 mm: root thickness 2.574 mm
THICK = ("the coating is 5.83 % of the gear's tooth thickness at the root (2.574 mm); at most 5 %, 128.7 um (the "
         "model carries the layer as a thin skin on a substrate core; config/README.md, coating)")


def test_a_coating_thicker_than_a_twentieth_of_the_tooth_root_is_refused_by_the_key_the_user_wrote():
    from coatgear.config import plan_workflow

    cases = {"soft": {"coating": {"E_GPa": 105.0}}, "stiff": {"coating": {"E_GPa": 420.0}}}
    base = {"reference_case": "soft", "gear_pair": MODULE_1, "cases": cases}
    assert _plan_problems(dict(base, coating={"thickness_um": 150.0})) == [f"coating.thickness_um=150: {THICK}"]
    own = copy.deepcopy(base)
    own["cases"]["soft"]["coating"]["thickness_um"] = 150.0
    assert _plan_problems(own) == [f"cases.soft.coating.thickness_um=150: {THICK}"]
    # the base's 150 um on the paper's pair, and on a case of module 1 mm: named by that case's gear_pair
    moved = {"reference_case": "soft", "coating": {"thickness_um": 150.0},
             "cases": dict(cases, small={"gear_pair": MODULE_1, "coating": {"E_GPa": 105.0}})}
    assert _plan_problems(moved) == [f"cases.small.gear_pair: with coating.thickness_um=150, {THICK}"]
    plan_workflow(validate_config(dict(base, coating={"thickness_um": 128.0})))  # below the bound
    # an uncoated pair (E_c = E_s) carries no layer: its thickness is not checked
    plan_workflow(validate_config({"reference_case": "u", "gear_pair": MODULE_1, "coating": {"thickness_um": 400.0},
                                   "cases": {"u": {}}}))
    # the paper's pair allows the schema's 500 um
    plan_workflow(validate_config({"reference_case": "soft", "coating": {"thickness_um": 500.0}, "cases": cases}))


@pytest.mark.parametrize("sweep, line", [
    ({"parameter": "coating_thickness_um", "values": [50.0, 100.0, 150.0]},
     f"sweeps.s: point 3 coating_thickness_um = 150: {THICK}"),
    ({"parameter": "coating_E_GPa", "values": [105.0, 210.0], "parameter_y": "coating_thickness_um",
      "values_y": [10.0, 150.0]}, f"sweeps.s: point 2 coating_thickness_um = 150: {THICK}"),
    ({"parameter": "torque_pinion_Nm", "start": 100.0, "step": 50.0, "stop": 400.0},
     "sweeps.s: point 3 torque_pinion_Nm = 200: nominal line load 5986 N/mm is above 5000 N/mm, beyond any steel "
     "flank (allowed: up to 167.056 N m)"),
    ({"parameter": "mesh_frequency_Hz", "values": [1000.0], "parameter_y": "torque_pinion_Nm",
      "values_y": [10.0, 5000.0]}, "sweeps.s: point 2 torque_pinion_Nm = 5000: nominal line load 1.496e+05 N/mm is "
                                   "above 5000 N/mm, beyond any steel flank (allowed: up to 167.056 N m)"),
    ({"method": "continuation", "parameter": "torque_pinion_Nm", "start": 50.0, "stop": 5000.0},
     "sweeps.s: stop torque_pinion_Nm = 5000: nominal line load 1.496e+05 N/mm is above 5000 N/mm, beyond any "
     "steel flank (allowed: up to 167.056 N m)"),
], ids=["thickness", "map", "torque", "torque-map", "continuation"])
def test_every_sweep_point_is_checked_as_a_case_would_be(sweep, line):
    """Each point resolved as a case: its operating limits and its coating against the teeth, by point number."""
    cfg = {"reference_case": "soft", "gear_pair": MODULE_1, "cases": {"soft": {"coating": {"E_GPa": 105.0}}},
           "sweeps": {"s": dict(sweep, cases=["soft"])}}
    assert _plan_problems(cfg) == [line]


def test_a_sweep_that_coats_an_uncoated_case_checks_the_case_thickness_at_each_point():
    """An uncoated case's thickness is not checked, but a modulus sweep of it coats it: each point is."""
    prefix = "with coating.thickness_um = 150 of case 'u', "
    for sweep, at in (({"parameter": "coating_E_GPa", "values": [210.0, 420.0]}, "point 2 coating_E_GPa = 420"),
                      ({"method": "continuation", "parameter": "mesh_frequency_Hz", "start": 500.0, "stop": 900.0,
                        "coating_E_GPa_values": [210.0, 105.0]}, "coating_E_GPa_values point 2 coating_E_GPa = 105")):
        cfg = {"reference_case": "u", "gear_pair": MODULE_1, "coating": {"thickness_um": 150.0}, "cases": {"u": {}},
               "sweeps": {"s": dict(sweep, cases=["u"])}}
        assert _plan_problems(cfg) == [f"sweeps.s: {at}: {prefix}{THICK}"]


# --------------------------------------------------------------------------- messages name the key the user wrote
@pytest.mark.parametrize("section, value, line", [
    ("gear_pair", {"shift_gear": -2.0},
     "gear_pair.shift_gear=-2: the gear's teeth come to a point at a diameter of 109.359 mm, inside "
     "tip_diameter_gear_mm=112.5; raise shift_gear or lower tip_diameter_gear_mm"),
    ("gear_pair", {"tip_diameter_gear_mm": 200.0},
     "gear_pair.tip_diameter_gear_mm=200: the gear's tip reaches past the interference point of the pinion (the "
     "tangency of its base circle); at most 123.202 mm at centre_distance_mm=91.5"),
    ("gear_pair", {"bore_diameter_pinion_mm": 80.0},
     "gear_pair.bore_diameter_pinion_mm=80: not below the pinion's root diameter 68.427 mm (from module_mm=4.5, "
     "shift_pinion=0.853 and rack_dedendum_coeff=1.25)"),
    ("gear_pair", {"centre_distance_mm": 50.0},
     "gear_pair.centre_distance_mm=50: the teeth mesh only at a centre distance above (r_b,pinion + r_b,gear) = "
     "84.5723 mm (module_mm=4.5, z_pinion=16, z_gear=24, pressure_angle_deg=20)"),
    ("gear_pair", {"tip_diameter_pinion_mm": 86.0, "tip_diameter_gear_mm": 108.0},
     "gear_pair: the contact ratio of tip_diameter_pinion_mm=86, tip_diameter_gear_mm=108 at centre_distance_mm=91.5 "
     "and module_mm=4.5 is 0.7594; only spur pairs with 1 <= contact ratio < 2 are supported"),
    ("operating", {"speed_pinion_rpm": 1e6},
     "operating.speed_pinion_rpm=1e+06: mesh frequency 2.667e+05 Hz is above 50000 Hz, outside the lumped model's "
     "validity (allowed: 37.5 to 187500 rpm)"),
    ("operating", {"mesh_frequency_Hz": 60000.0},
     "operating.mesh_frequency_Hz=60000: mesh frequency 6e+04 Hz is above 50000 Hz, outside the lumped model's "
     "validity (allowed: 10 to 50000 Hz)"),
    ("operating", {"torque_pinion_Nm": 6000.0},
     "operating.torque_pinion_Nm=6000: nominal line load 8868 N/mm is above 5000 N/mm, beyond any steel flank "
     "(allowed: up to 3382.89 N m)"),
    ("operating", {"torque_gear_Nm": 100.0},
     "operating.torque_gear_Nm=100.0: steady running at constant speed needs T_g = T_p z_g/z_p = 90 N m "
     "(docs/model.md)"),
    ("solver", {"span_mesh_periods": 10 ** 7},
     "solver.span_mesh_periods=10000000: with samples_per_mesh_period=64 the response would hold 6.4e+08 rows "
     "(1.382e+05 MB), above limits.max_response_MB=4000; lower span_mesh_periods or samples_per_mesh_period, or "
     "raise the limit"),
], ids=lambda v: "-".join(v) if isinstance(v, dict) else None)
def test_a_base_section_error_names_the_base_key_once_in_the_configs_units(section, value, line):
    cfg = {"reference_case": "soft", section: value,
           "cases": {"soft": {"coating": {"E_GPa": 105.0}}, "stiff": {"coating": {"E_GPa": 420.0}}}}
    assert _plan_problems(cfg) == [line]  # once, for the base key, though both cases inherit it
    assert not re.search(r"\d m\b", line)  # lengths in mm, as the config gives them
    # the same value given by a case is named by the case's key
    cfg = {"reference_case": "soft", "cases": {"soft": {"coating": {"E_GPa": 105.0}, section: value}}}
    assert _plan_problems(cfg) == [f"cases.soft.{line}"]


def test_a_tooth_that_comes_to_a_point_is_named_by_the_tip_the_case_wrote():
    cfg = {"reference_case": "soft", "cases": {"soft": {"gear_pair": {"tip_diameter_pinion_mm": 95.0}}}}
    assert _plan_problems(cfg) == ["cases.soft.gear_pair.tip_diameter_pinion_mm=95: the pinion's teeth come to a "
                                   "point at a diameter of 89.4602 mm (shift_pinion=0.853); the tip diameter must be "
                                   "below it"]


@pytest.mark.parametrize("options, line", [
    (["--thickness", "150"], "run: --thickness 150 (case soft@150um): " + THICK),
    (["--rpm", "1e6"], "run: --rpm 1e+06 (case soft@1000000rpm): mesh frequency 2.667e+05 Hz is above 50000 Hz, "
                       "outside the lumped model's validity (allowed: 37.5 to 187500 rpm)"),
    (["--thickness", "600"], "run: --thickness (case soft@600um): 600.0 is greater than the maximum of 500 (value: "
                             "600.0)"),
])
def test_a_derived_case_is_refused_by_the_option_the_user_gave(options, line, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(
        {"reference_case": "soft", "gear_pair": MODULE_1, "cases": {"soft": {"coating": {"E_GPa": 105.0}}}}))
    assert cli.main(["run", "soft", *options, "-n"]) == 2
    assert capsys.readouterr().err.splitlines() == [f"coatgear: {line}"]
    assert not (tmp_path / "results").exists()


def test_an_fe_plan_problem_is_named_in_the_configs_keys_and_units_once_for_the_base():
    thin = ("stiffness.model = fe: coating.thickness_um=2: layer thinner than the mesh allows "
            "(stiffness.fe.elements_through_layer=3 elements through it would be 0.667 µm < 1 µm; the FE model "
            "needs t ≥ 3 µm)")
    cases = {"soft": {"coating": {"E_GPa": 105.0}}, "stiff": {"coating": {"E_GPa": 420.0}}}
    base = {"reference_case": "soft", "stiffness": {"model": "fe"}, "coating": {"thickness_um": 2.0}, "cases": cases}
    assert _plan_problems(base) == [thin]  # once, though both cases inherit it
    own = {"reference_case": "soft", "cases": {"soft": {"coating": {"E_GPa": 105.0}}, "fe": {
        "stiffness": {"model": "fe"}, "coating": {"E_GPa": 420.0, "thickness_um": 2.0}}}}
    assert _plan_problems(own) == [f"cases.fe: {thin}"]
    budget = {"reference_case": "soft", "stiffness": {"model": "fe", "fe": {"max_elements": 1000}}, "cases": cases}
    [line] = _plan_problems(budget)
    assert line.startswith("stiffness.model = fe: pinion: the mesh would need about ") and line.endswith(
        "triangles > stiffness.fe.max_elements=1000 (coating.thickness_um=55, stiffness.fe.contact_size_um=12, "
        "stiffness.fe.elements_through_layer=3)"), line


def test_a_coating_sweep_of_a_case_with_an_ingested_table_is_refused():
    """Its stiffness is the table's at every point: the sweep would repeat one point, silently."""
    from coatgear.config import plan_workflow

    cfg = _table_config(str(REPO / "config" / "examples" / "fe_mesh_stiffness.csv"))
    for sweep, parameter in (({"parameter": "coating_E_GPa", "values": [105.0, 420.0]}, "coating_E_GPa"),
                             ({"parameter": "mesh_frequency_Hz", "values": [1000.0], "parameter_y":
                               "coating_thickness_um", "values_y": [10.0, 20.0]}, "coating_thickness_um")):
        with pytest.raises(ConfigError) as err:
            plan_workflow(validate_config(dict(cfg, sweeps={"s": dict(sweep, cases=["soft", "fe"])})), REPO)
        assert problems(err.value) == [
            f"sweeps.s: case 'fe' takes its stiffness from a table (cases.fe.stiffness_table), which has no coating "
            f"in it: every {parameter} of the sweep would be the same point"]
    torque = {"s": {"parameter": "torque_pinion_Nm", "values": [50.0, 60.0], "cases": ["fe"]}}
    plan_workflow(validate_config(dict(cfg, sweeps=torque)), REPO)  # the table held fixed: the dynamics vary
