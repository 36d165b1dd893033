"""Which code can change a stage's bytes: the static import closure of its stage module.

A stage key hashes the source text of every coatgear module the stage's module
imports, directly or through others (imports inside functions included), found
by reading the modules' syntax trees, not by running them. Code that a stage
does not import — the test oracle, the example-table writer, the figures for a
simulation — cannot rekey it. Package ``__init__`` files are counted only where
they are imported by name; they hold re-exports, nothing that shapes the bytes.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path

PACKAGE = "coatgear"
PACKAGE_DIR = Path(__file__).resolve().parents[1]

# The module behind each stage (keyed stages hash it into their key; unkeyed ones
# carry it as a Snakemake param so a code change reruns them).
STAGE_MODULES = {
    "stiffness": "coatgear.stages.stiffness",
    "dynamics": "coatgear.stages.dynamics",
    "analysis": "coatgear.stages.analysis",
    "sweep": "coatgear.stages.sweep",
    "continuation": "coatgear.stages.continuation",
    "continuation_figures": "coatgear.stages.continuation_figures",
    "summary": "coatgear.stages.summary",
    "figures": "coatgear.stages.figures",
    "report": "coatgear.stages.report",
    "fe_validation": "coatgear.stages.fe_validation",
    "fe_validation_figures": "coatgear.stages.fe_validation_figures",
    "fe_twins": "coatgear.stages.fe_twins",
    "fe_stresses": "coatgear.stages.fe_stresses",
    "fe_stress_figures": "coatgear.stages.fe_stress_figures",
    "series_speeds": "coatgear.stages.series_speeds",
    "ltca": "coatgear.stages.ltca",
    "ltca_figures": "coatgear.stages.ltca_figures",
    "stresses": "coatgear.stages.stresses",
    "stresses_figures": "coatgear.stages.stresses_figures",
}

# Modules in no stage's closure: this registry says which code is hashed, it computes nothing a stage
# writes (the keys it helps to compute are already in the plan). So registering a new stage here rekeys
# no stage that imports the key helpers (the sweep stage does, through config.keys).
UNHASHED_MODULES = frozenset({"coatgear.config.codehash"})


@lru_cache(maxsize=None)
def module_file(module: str) -> Path | None:
    """The source file of a coatgear module (a package's ``__init__.py``), or None."""
    if module != PACKAGE and not module.startswith(PACKAGE + "."):
        return None
    rel = Path(*module.split(".")[1:])
    for candidate in (PACKAGE_DIR / rel.with_suffix(".py"), PACKAGE_DIR / rel / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _resolve(module: str, level: int, current: str, is_package: bool) -> str:
    if level == 0:
        return module
    base = current.split(".") if is_package else current.split(".")[:-1]
    base = base[: len(base) - (level - 1)]
    return ".".join(base + ([module] if module else []))


def _parsed_imports(module: str, source: bytes) -> list:
    """(level, module, names) of every import statement of a module's source, from its syntax tree."""
    out = []
    for node in ast.walk(ast.parse(source, module)):
        if isinstance(node, ast.Import):
            out.append([0, None, [a.name for a in node.names]])
        elif isinstance(node, ast.ImportFrom):
            out.append([node.level, node.module or "", [a.name for a in node.names]])
    return out


class _ImportCache:
    """Parsed import statements by the sha256 of a module's source, kept in ``$COATGEAR_CACHE_DIR``.

    Parsing every module's syntax tree costs about half a second per Snakemake start;
    the cache makes a no-op rerun pay it only for modules that changed. Without the
    variable (library use), or if the folder is not writable, nothing is stored.
    """

    def __init__(self):
        folder = os.environ.get("COATGEAR_CACHE_DIR")
        self.path = Path(folder) / "imports-v1.json" if folder else None
        self.entries, self.dirty = {}, False
        if self.path is not None and self.path.is_file():
            try:
                self.entries = json.loads(self.path.read_text())
            except (OSError, ValueError):
                self.entries = {}

    def imports(self, module: str, source: bytes) -> list:
        key = hashlib.sha256(source).hexdigest()
        if key not in self.entries:
            self.entries[key] = _parsed_imports(module, source)
            self.dirty = True
        return self.entries[key]

    def save(self) -> None:
        if self.path is None or not self.dirty:
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            tmp = self.path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(json.dumps(self.entries, sort_keys=True))
            os.replace(tmp, self.path)
            self.dirty = False
        except OSError:
            pass


_CACHE = None


def _cache() -> _ImportCache:
    global _CACHE
    if _CACHE is None:
        _CACHE = _ImportCache()
    return _CACHE


@lru_cache(maxsize=None)
def direct_imports(module: str) -> frozenset[str]:
    """The coatgear modules one module imports (a submodule wins over its package)."""
    path = module_file(module)
    statements = _cache().imports(module, path.read_bytes())
    is_package = path.name == "__init__.py"
    found = set()
    for level, base, names in statements:
        if base is None:
            found.update(names)
            continue
        target = _resolve(base, level, module, is_package)
        for name in names:
            sub = f"{target}.{name}"
            found.add(sub if module_file(sub) else target)
    return frozenset(m for m in found if module_file(m) is not None and m != module)


def import_closure(module: str) -> list[str]:
    """*module* and every coatgear module it reaches through imports, sorted."""
    seen, todo = set(), [module]
    while todo:
        m = todo.pop()
        if m not in seen and m not in UNHASHED_MODULES:
            seen.add(m)
            todo.extend(direct_imports(m))
    _cache().save()
    return sorted(seen)


@lru_cache(maxsize=None)
def source_hash(stage: str) -> str:
    """Hash of the source text of the modules a stage runs (sorted by module name).

    Cached for the life of the process: a plan is made from one state of the code.
    """
    h = hashlib.sha256()
    for m in import_closure(STAGE_MODULES[stage]):
        h.update(m.encode())
        h.update(module_file(m).read_bytes())
    return h.hexdigest()[:16]
