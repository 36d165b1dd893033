"""The configuration schema: loading, number normalisation, validation and defaults.

The schema (``schema.yaml`` beside this module, package data) gives every key's
type, unit, range and default. :func:`validate_config` lists *every* problem at
once, each with its config path and value, and returns the configuration with
defaults filled and numbers normalised, so the same physics written in any key
order or number format (``105``, ``105.0``, ``"1.05e2"`` from ``--config``)
resolves to identical values and identical content keys.
"""

from __future__ import annotations

import copy
import math
import re
from functools import lru_cache
from pathlib import Path

import jsonschema
import yaml

SCHEMA_PATH = Path(__file__).resolve().parent / "schema.yaml"
BASE_SECTIONS = ("gear_pair", "substrate", "coating", "stiffness", "stiffness_table", "operating",
                 "dynamics", "solver", "analysis")


class ConfigError(ValueError):
    """Every problem found in a configuration, one per line, each with its path and value."""


#: Names that become paths (cases, derived cases, sweeps): at most this many characters, every
#: filesystem accepts that length for a directory name.
MAX_NAME = 64
NAME_CHARS = "letters, digits and _ . - @ ,"
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.@,-]*\Z")
_PERIODIC = re.compile(r"(.+?)\1{19,}\Z")  # Snakemake refuses a wildcard value ending in a part repeated 20 times
NAMED_SECTIONS = ("cases", "sweeps", "sweeps_full")


def _yaml_kind(value) -> str:
    if isinstance(value, YamlKey):
        return _yaml_kind(value.value)
    if isinstance(value, bool):
        return "a YAML boolean (true, false, yes, no, on, off)"
    if value is None:
        return "a YAML null (null, ~ or nothing)"
    if isinstance(value, int):
        return "a YAML integer"
    if isinstance(value, float):
        return "a YAML number"
    return {list: "a YAML sequence", dict: "a YAML mapping", str: "a YAML string"}.get(type(value), f"a {type(value).__name__}")


def _shown_key(key) -> str:
    if isinstance(key, YamlKey):
        return f"{key.text or '(empty)'} (line {key.line})"
    return repr(key)


def name_problem(where: str, name) -> str | None:
    """Why *name* (of a case, derived case or sweep under *where*) cannot name a folder, or None.

    One rule for every name that becomes a path: a string of at most :data:`MAX_NAME`
    characters, starting with a letter or digit, of :data:`NAME_CHARS` only, with no ``..``
    (so ``results/sweeps/<name>`` stays inside its folder), and not ending in a part repeated
    20 times (Snakemake refuses such a wildcard value as periodic).
    """
    if not isinstance(name, str):
        return (f"{where}: the name {_shown_key(name)} is {_yaml_kind(name)}, not a string; write it in quotes "
                f"(\"{name.text if isinstance(name, YamlKey) else name}\") to use it as a name")
    shown = repr(name) if len(name) <= 80 else f"{name[:40]!r}… ({len(name)} characters)"
    rule = f"{where}: {shown} does not match the rule for names (they become folder names)"
    if len(name) > MAX_NAME:
        return f"{rule}: it is {len(name)} characters long, and a name is at most {MAX_NAME} characters"
    if not _NAME.match(name):
        return f"{rule}: a name starts with a letter or a digit and holds only {NAME_CHARS}"
    if ".." in name:
        return f"{rule}: a name must not contain '..'"
    m = _PERIODIC.search(name)
    if m:
        return (f"{rule}: it ends in {m.group(1)!r} repeated {len(m.group(0)) // len(m.group(1))} times, and "
                f"Snakemake refuses a name that ends in a part repeated 20 times or more")
    return None


def key_problems(value, path: str = "") -> list[str]:
    """Every mapping key of *value* that is not a string (YAML ``1:``, ``null:``, ``yes:``), by config path,
    and every name of a case or sweep that cannot name a folder (:func:`name_problem`)."""
    out = []
    if isinstance(value, dict):
        for k, v in value.items():
            if path in NAMED_SECTIONS:
                problem = name_problem(path, k)
                if problem:
                    out.append(problem)
                    continue
            elif not isinstance(k, str):
                out.append(f"{path or '<top>'}: the key {_shown_key(k)} is {_yaml_kind(k)}, not a string")
                continue
            out += key_problems(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += key_problems(v, f"{path}.{i}")
    return out


@lru_cache(maxsize=1)
def load_schema() -> dict:
    """The schema, parsed once per process; treat it as read-only.

    With libyaml's parser where PyYAML has it: every Snakemake call parses the schema, and the
    pure-Python parser takes 0.1 s of a 2 s no-op run for it.
    """
    return yaml.load(SCHEMA_PATH.read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


#: A configuration file larger than this is refused before it is read (config/config.yaml is 4 kB).
MAX_CONFIG_BYTES = 1_000_000
#: Nodes that YAML aliases (``*name``) may add to a document beyond its own: enough for any use of
#: anchors and merge keys, not for an alias bomb ("billion laughs"), refused before it is expanded.
MAX_ALIAS_NODES = 100_000


def file_kind(path: Path) -> str | None:
    """What a path is if it is not a regular file ("a directory", "a FIFO (named pipe)", …), or None.

    From ``stat`` alone: a FIFO is never opened (opening one waits for a writer).
    """
    import stat

    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return "a broken symbolic link" if path.is_symlink() else None
    except OSError as exc:
        return f"a path the system cannot use ({exc.strerror})"
    for test, kind in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return kind
    return None if stat.S_ISREG(mode) else "not a regular file"


class _StrictLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """SafeLoader (libyaml's parser where PyYAML has it) that refuses a key given twice in one mapping
    (YAML would keep the last)."""


class YamlKey:
    """A mapping key YAML read as something other than a string (``1:``, ``null:``, ``yes:``), kept
    apart from its look-alikes (``1`` and ``true`` would be one Python key) until it is refused by path."""

    __slots__ = ("value", "line", "text")

    def __init__(self, value, line: int, text: str):
        self.value, self.line, self.text = value, line, text

    def __hash__(self):
        return hash((type(self.value), self.value))

    def __eq__(self, other):
        return isinstance(other, YamlKey) and type(other.value) is type(self.value) and other.value == self.value

    def __repr__(self):
        return repr(self.value)


def _strict_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":  # `<<: *anchor`: its keys may be overridden here
            continue
        key = loader.construct_object(key_node, deep=deep)
        line = key_node.start_mark.line + 1
        if isinstance(key, (list, dict, set)):
            raise ConfigError(f"{loader.name}:{line}: a key is {_yaml_kind(key)}; a key must be a string")
        ident = (type(key), key)  # 1 and true are two keys, though 1 == True
        if ident in seen:
            raise ConfigError(f"{loader.name}:{line}: key {key!r} is given twice "
                              f"(first on line {seen[ident]}); YAML would silently keep the second")
        seen[ident] = line
    loader.flatten_mapping(node)
    mapping = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if not isinstance(key, str):
            key = YamlKey(key, key_node.start_mark.line + 1, str(key_node.value))
        mapping[key] = loader.construct_object(value_node, deep=deep)
    return mapping


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _strict_mapping)


def _decoded(path: Path, data: bytes) -> str:
    """The text of a configuration file: UTF-8, with or without a byte-order mark; ConfigError otherwise."""
    for bom, name in ((b"\xff\xfe\x00\x00", "UTF-32"), (b"\x00\x00\xfe\xff", "UTF-32"), (b"\xff\xfe", "UTF-16"),
                      (b"\xfe\xff", "UTF-16")):
        if data.startswith(bom):
            raise ConfigError(f"{path}: the configuration is {name} text; save it as UTF-8")
    if b"\x00" in data:
        raise ConfigError(f"{path}: the configuration is not text (it holds NUL bytes: a binary or UTF-16 file?); "
                          f"save it as UTF-8")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: the configuration is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                          f"{exc.start}); save it as UTF-8") from None


def _check_aliases(path: Path, root) -> None:
    """Refuse a document whose aliases would expand it by more than :data:`MAX_ALIAS_NODES` nodes, or
    that refers to itself; counted on the composed nodes, each once, before anything is expanded."""
    sizes = {}

    def size(node) -> int:
        key = id(node)
        if key in sizes:
            if sizes[key] is None:
                raise ConfigError(f"{path}:{node.start_mark.line + 1}: an alias refers to a node that holds it "
                                  f"(a recursive structure); a configuration is a tree")
            return sizes[key]
        sizes[key] = None
        if isinstance(node, yaml.SequenceNode):
            n = 1 + sum(size(c) for c in node.value)
        elif isinstance(node, yaml.MappingNode):
            n = 1 + sum(size(k) + size(v) for k, v in node.value)
        else:
            n = 1
        sizes[key] = n
        return n

    total = size(root)
    if total - len(sizes) > MAX_ALIAS_NODES:
        raise ConfigError(f"{path}: YAML aliases (*name) would expand the configuration from {len(sizes):,} to "
                          f"{total:.3g} nodes; at most {MAX_ALIAS_NODES:,} more are allowed (an alias bomb?)")


def read_yaml(path: str | Path) -> dict:
    """A YAML configuration file, refusing duplicate keys; ConfigError names the file.

    Refused in one line, before anything can hang or blow up: a path that is not a regular file
    (a FIFO is never opened), a file above :data:`MAX_CONFIG_BYTES`, text that is not UTF-8 (a BOM
    is fine), aliases expanding beyond :data:`MAX_ALIAS_NODES`, and a top level that is not a mapping.
    YAML merge keys (``<<: *anchor``) are read as YAML defines them.
    """
    path = Path(path)
    kind = file_kind(path)
    if kind is not None:
        raise ConfigError(f"{path}: the configuration is {kind}, not a file")
    try:
        if path.stat().st_size > MAX_CONFIG_BYTES:
            raise ConfigError(f"{path}: the configuration is {path.stat().st_size / 1e6:.3g} MB; at most "
                              f"{MAX_CONFIG_BYTES / 1e6:g} MB is read")
        with path.open("rb") as f:
            data = f.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the configuration: {exc.strerror}") from None
    if len(data) > MAX_CONFIG_BYTES:
        raise ConfigError(f"{path}: the configuration is larger than {MAX_CONFIG_BYTES / 1e6:g} MB, the most read")
    text = _decoded(path, data)
    loader = _StrictLoader(text)
    loader.name = str(path)
    try:
        node = loader.get_single_node()
        if node is None:
            return {}
        _check_aliases(path, node)
        data = loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise ConfigError(yaml_error_line(path, exc)) from None
    except RecursionError:
        raise ConfigError(f"{path}: the configuration is nested too deeply") from None
    finally:
        loader.dispose()
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: {top_level_problem(data)}")
    problems = key_problems(data)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(f"{path}: {p}" for p in problems))
    return data


def yaml_error_line(path: Path, exc: yaml.YAMLError) -> str:
    """A YAML syntax error in one line, at the file, line and column it names (PyYAML's own text spans
    several lines and names a "<unicode string>")."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None)
    if mark is None or not problem:
        return f"{path}: not valid YAML: " + " ".join(str(exc).split())
    context = getattr(exc, "context", None)
    where = f"{path}:{mark.line + 1}:{mark.column + 1}"
    return f"{where}: not valid YAML: {problem}" + (f" ({context})" if context else "")


def top_level_problem(data) -> str:
    return (f"the configuration must be a mapping of sections (gear_pair:, cases:, …), not "
            f"{_yaml_kind(data)}")


def _number(value, integer: bool):
    """A number the schema expects, from a numeric string or int/float; None if it is not one."""
    if isinstance(value, bool):
        return None
    if isinstance(value, str):
        try:
            value = float(value.strip())
        except ValueError:
            return None
    if isinstance(value, (int, float)):
        if integer:
            return int(value) if float(value).is_integer() else None
        return float(value)
    return None


def _types(schema: dict) -> set:
    t = schema.get("type", ())
    return {t} if isinstance(t, str) else set(t)


def normalise(value, schema: dict, root: dict):
    """*value* with numbers as the schema types them: int for integer, float for number.

    Numeric strings (``snakemake --config solver.rtol=1e-7`` passes strings) become
    numbers; anything that is not a number is left for the validator to report.
    """
    schema = _resolve(schema, root)
    types = _types(schema)
    if isinstance(value, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        return {k: normalise(v, props.get(k, extra if isinstance(extra, dict) else {}), root) for k, v in value.items()}
    if isinstance(value, list):
        return [normalise(v, schema.get("items", {}), root) for v in value]
    if types & {"integer", "number"} and not (value is None and "null" in types):
        n = _number(value, integer="integer" in types and "number" not in types)
        return value if n is None else n
    return value


def _resolve(schema: dict, root: dict) -> dict:
    """The sub-schema a local ``$ref`` ("#/$defs/sweep", "#/properties/dynamics/properties/friction") points to."""
    if "$ref" not in schema:
        return schema
    node = root
    for part in schema["$ref"].removeprefix("#/").split("/"):
        node = node[part]
    return node


def non_finite(value, schema: dict, root: dict, path: str, out: dict) -> dict:
    """``{config path: message}`` of every NaN or infinite number in *value*.

    A range check ("minimum 0") is false for NaN, so the schema alone lets NaN through,
    and reports an infinity only as out of range; this names both as what they are. A
    float anywhere is checked, and a string where the schema wants a number (``--config
    solver.rtol=nan``, an integer key given ``1e400``).
    """
    schema = _resolve(schema, root)
    if isinstance(value, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        for k, v in value.items():
            non_finite(v, props.get(k, extra if isinstance(extra, dict) else {}), root,
                       f"{path}.{k}" if path else str(k), out)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            non_finite(v, schema.get("items", {}), root, f"{path}.{i}", out)
    else:
        x = value
        if isinstance(value, str) and _types(schema) & {"integer", "number"}:
            text = value.strip().lower()
            text = {".nan": "nan", ".inf": "inf", "+.inf": "inf", "-.inf": "-inf"}.get(text, text)  # YAML's spellings
            try:
                x = float(text)
            except ValueError:
                return out
        if isinstance(x, float) and not math.isfinite(x):
            out[path] = f"{path}: must be a finite number, got {x!r}"
    return out


def _unknown_keys(path: str, instance: dict, props: dict) -> list[str]:
    """One line per key the schema does not know, with the nearest known key if one is close (a typo)."""
    import difflib

    out = []
    for key in (k for k in instance if k not in props):
        near = difflib.get_close_matches(str(key), list(props), n=1, cutoff=0.6)
        hint = f"did you mean {near[0]}?" if near else "see config/README.md for the keys it takes"
        out.append(f"{path + '.' if path else ''}{key}: unknown key; {hint}")
    return out


def _alternative(branch: dict) -> str:
    """One branch of a oneOf/anyOf in words: ``values``, ``start, step and stop``, ``null``, ``a mapping with path``."""
    if "required" in branch and "type" not in branch:
        keys = branch["required"]
        return keys[0] if len(keys) == 1 else ", ".join(keys[:-1]) + f" and {keys[-1]}"
    kind = {"null": "null", "object": "a mapping", "array": "a list", "string": "a string", "number": "a number",
            "integer": "an integer", "boolean": "true or false"}.get(branch.get("type"), str(branch.get("type")))
    return kind + (f" with {', '.join(branch['required'])}" if branch.get("required") else "")


def _alternatives_line(path: str, err) -> str:
    """A oneOf/anyOf refusal in words (jsonschema's own message is the whole value): what to give instead."""
    options = [_alternative(b) for b in err.validator_value]
    said = " or ".join(options) if len(options) == 2 else ", ".join(options[:-1]) + f", or {options[-1]}"
    if "is valid under each of" in err.message:
        return f"{path}: give {said}, not both"
    value = err.instance if not isinstance(err.instance, dict) else "{…}"
    return f"{path}: must be {said} (value: {value!r})" if not all("required" in b and "type" not in b
                                                                   for b in err.validator_value) \
        else f"{path}: give {said}"


def _errors(instance: dict, schema: dict, prefix: str) -> list[str]:
    validator = jsonschema.Draft202012Validator(schema)
    out = []
    for err in sorted(validator.iter_errors(instance), key=lambda e: [str(p) for p in e.absolute_path]):
        path = ".".join([prefix] + [str(p) for p in err.absolute_path]) if prefix else ".".join(
            str(p) for p in err.absolute_path)
        if err.validator in ("oneOf", "anyOf") and all(isinstance(b, dict) for b in err.validator_value):
            out.append(_alternatives_line(path or "<top>", err))
            continue
        if err.validator == "additionalProperties" and isinstance(err.instance, dict) and err.validator_value is False:
            out += _unknown_keys(path, err.instance, err.schema.get("properties", {}))
            continue
        value = err.instance if not isinstance(err.instance, dict) else "{…}"
        out.append(f"{path or '<top>'}: {err.message.split(' is not valid under')[0]} (value: {value!r})")
    return out


def _fill_defaults(instance: dict, schema: dict) -> None:
    """Fill schema defaults into *instance* (top-level sections only, not into cases)."""
    for key, sub in schema.get("properties", {}).items():
        if key == "cases":
            continue
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        if isinstance(instance.get(key), dict) and sub.get("type") == "object":
            _fill_defaults(instance[key], sub)


def _one_per_path(problems: list[str]) -> list[str]:
    """A value the config's outline (a case's section types) and its section's schema both refuse is
    named once: the section's line, which says what to give, is kept over the bare type error."""
    def bare(line: str) -> bool:
        return "is not of type" in line.split(": ", 1)[-1]

    said = {p.split(": ", 1)[0] for p in problems if not bare(p)}  # paths with a line that says more
    return [p for p in problems if not (bare(p) and p.split(": ", 1)[0] in said)]


def deep_merge(base: dict, override: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in override.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def validate_config(config: dict) -> dict:
    """Validate the whole configuration; return it normalised, with defaults filled.

    Raises ConfigError listing *every* offending field (base sections and each
    case's overrides), with its path and value, before any job runs.
    """
    schema = load_schema()
    sections = schema["properties"]
    if config is not None and not isinstance(config, dict):
        raise ConfigError(f"<top>: {top_level_problem(config)}")
    problems = key_problems(config or {})
    if problems:  # before anything compares or sorts the keys
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(dict.fromkeys(problems)))
    cfg = normalise(copy.deepcopy(config or {}), schema, schema)
    cases = cfg.get("cases") if isinstance(cfg.get("cases"), dict) else {}
    for name, override in cases.items():
        if isinstance(override, dict):
            cases[name] = {s: normalise(v, sections[s], schema) if s in BASE_SECTIONS else v
                           for s, v in override.items()}
    problems = _errors(cfg, schema, "")
    infinite = non_finite({k: v for k, v in cfg.items() if k != "cases"}, schema, schema, "", {})
    for name, override in cases.items():
        for section, value in (override.items() if isinstance(override, dict) else ()):
            where = f"cases.{name}.{section}"
            if section in BASE_SECTIONS:
                problems += _errors(value, sections[section], where)
                non_finite(value, sections[section], schema, where, infinite)
            else:
                non_finite(value, {}, schema, where, infinite)
    # a NaN or an infinity is named as such, once, not also as out of range or of the wrong type
    problems = [p for p in problems if p.split(": ", 1)[0] not in infinite] + list(infinite.values())
    ref = cfg.get("reference_case", sections["reference_case"]["default"])
    if not isinstance(ref, str):
        problems = [p for p in problems if not p.startswith("reference_case: ")]
        problems.append(f"reference_case: must be the name of a case (a string), got {_yaml_kind(ref)} {ref!r} "
                        f"(cases: {sorted(cases)})")
    elif cases and ref not in cases:
        problems.append(f"reference_case: no case named {ref!r} (cases: {sorted(cases)})")
    problems = _one_per_path(problems)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(dict.fromkeys(problems)))
    _fill_defaults(cfg, schema)
    return cfg


def load_config(path: str | Path) -> dict:
    """Read (refusing duplicate keys) and validate one configuration file."""
    return validate_config(read_yaml(path))
