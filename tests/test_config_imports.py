"""No import cycle among the coatgear.config modules.

A cycle there once ran plan -> sweeps -> continuation -> plan, held together by imports
inside functions; every import counts here, as it does for the code hash. The graph is
read from the syntax trees, so nothing is imported to check it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import coatgear.config

CONFIG_DIR = Path(coatgear.config.__file__).parent
PACKAGE = "coatgear.config"


def config_imports(folder: Path = CONFIG_DIR) -> dict[str, set[str]]:
    """{module: the coatgear.config modules it imports}, module-level and in-function imports alike."""
    stems = {p.stem for p in folder.glob("*.py")}
    name = lambda stem: PACKAGE if stem == "__init__" else f"{PACKAGE}.{stem}"  # noqa: E731
    graph = {}
    for stem in sorted(stems):
        found = set()
        for node in ast.walk(ast.parse((folder / f"{stem}.py").read_text())):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:  # relative to this package: "." is coatgear.config, ".." coatgear
                    base = ".".join(PACKAGE.split(".")[: 3 - node.level] + ([base] if base else []))
                # `from pkg import x` may name a submodule x
                targets = [base] + [f"{base}.{a.name}" for a in node.names]
            else:
                continue
            for t in targets:
                rest = t.removeprefix(PACKAGE + ".").split(".")[0] if t.startswith(PACKAGE + ".") else None
                if rest in stems:
                    found.add(name(rest))
        graph[name(stem)] = found - {name(stem)}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as [a, b, ..., a], or None."""
    state, path = {}, []  # state: 1 on the current path, 2 done

    def visit(m):
        state[m] = 1
        path.append(m)
        for n in sorted(graph.get(m, ())):
            if state.get(n) == 1:
                return path[path.index(n):] + [n]
            if n not in state and (cycle := visit(n)):
                return cycle
        state[m] = 2
        path.pop()
        return None

    for m in sorted(graph):
        if m not in state and (cycle := visit(m)):
            return cycle
    return None


def test_no_import_cycle_among_config_modules():
    graph = config_imports()
    assert {"coatgear.config.plan", "coatgear.config.sweeps", "coatgear.config.continuation"} <= set(graph)
    assert "coatgear.config.keys" in graph["coatgear.config.sweeps"]  # the parser sees relative imports
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_check_finds_a_cycle_through_an_import_inside_a_function(tmp_path):
    (tmp_path / "a.py").write_text("from .b import f\n")
    (tmp_path / "b.py").write_text("def f():\n    from . import a\n")
    (tmp_path / "c.py").write_text("import coatgear.config.a\nfrom ..config.b import f\nfrom ..io import x\n")
    graph = config_imports(tmp_path)
    assert graph["coatgear.config.c"] == {"coatgear.config.a", "coatgear.config.b"}
    assert find_cycle(graph) == ["coatgear.config.a", "coatgear.config.b", "coatgear.config.a"]
