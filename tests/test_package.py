"""The workflow inside the package, and ``coatgear init``: what a wheel needs to run with no clone.

The wheel itself, installed into a fresh venv and run there (``coatgear init x && cd x &&
coatgear run soft && coatgear show soft``), is CI's step ``.ci/wheel``; these tests check what
decides it and is cheap to check: that the package's links lead to the repository's one copy of
the workflow, that every file of it is declared package data, and what ``init`` writes and refuses.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import yaml

from coatgear import cli

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "src" / "coatgear"
#: what the package links to: the repository's workflow, its one copy
LINKS = {"Snakefile": "Snakefile", "workflow": "workflow", "profiles": "profiles",
         "config/config.yaml": "config/config.yaml"}


def test_the_package_links_to_the_repositorys_one_workflow():
    for inside, target in LINKS.items():
        link = PACKAGE / inside
        assert link.is_symlink() and link.resolve() == (REPO / target).resolve(), inside
        assert not os.path.isabs(os.readlink(link)), inside  # relative: it holds in any clone
    assert cli.packaged_snakefile().resolve() == (REPO / "Snakefile").resolve()


def test_every_file_of_the_workflow_is_package_data():
    patterns = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["coatgear"]
    declared = {p.resolve() for pattern in patterns for p in PACKAGE.glob(pattern) if p.is_file()}
    files = {p.resolve() for folder in ("workflow", "profiles") for p in (REPO / folder).rglob("*")
             if p.is_file() and "__pycache__" not in p.parts}
    files |= {(REPO / "Snakefile").resolve(), (REPO / "config" / "config.yaml").resolve()}
    assert len(files) > 50
    assert files - declared == set(), f"not in [tool.setuptools.package-data] (the wheel would lack them): " \
                                      f"{sorted(str(p.relative_to(REPO)) for p in files - declared)}"


def test_the_cli_runs_the_packaged_workflow_where_there_is_no_snakefile(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli.find_snakefile(None) == cli.packaged_snakefile().resolve()
    (tmp_path / "Snakefile").write_text("")
    assert cli.find_snakefile(None) == (tmp_path / "Snakefile").resolve()  # a clone's own comes first


def test_init_writes_a_project_that_checks_and_plans_the_papers_cases(tmp_path, monkeypatch, capsys):
    project = tmp_path / "a" / "study"
    assert cli.main(["init", str(project)]) == 0
    out = capsys.readouterr().out
    assert "cd " in out and "coatgear run soft" in out and "coatgear show soft" in out
    assert sorted(str(p.relative_to(project)) for p in project.rglob("*") if p.is_file()) == \
        ["README.md", "config/README.md", "config/config.yaml"]
    config = (project / "config" / "config.yaml").read_text()
    assert config == (REPO / "config" / "config.yaml").read_text()
    assert yaml.safe_load(config)["cases"].keys() == {"soft", "uncoated", "stiff", "modified_soft", "modified_uncoated",
                                                      "modified_stiff"}
    readme = (project / "README.md").read_text()
    assert str(cli.packaged_snakefile()) in readme and "coatgear run soft" in readme
    monkeypatch.chdir(project)
    assert cli.main(["check"]) == 0
    assert "6 cases (modified_soft, modified_stiff, modified_uncoated, soft, stiff, uncoated)" in capsys.readouterr().out
    # the commented example case is a valid case once uncommented
    example = config.replace("  # hard_thin:", "  hard_thin:").replace("  #   ", "    ")
    (project / "config" / "config.yaml").write_text(example)
    assert cli.main(["check"]) == 0
    assert "7 cases (hard_thin, modified_soft, modified_stiff, modified_uncoated, soft, stiff, uncoated)" in \
        capsys.readouterr().out


def test_init_overwrites_nothing(tmp_path, capsys):
    (tmp_path / "README.md").write_text("mine\n")
    assert cli.main(["init", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{tmp_path / 'README.md'} already exists; nothing written" in err, err
    assert (tmp_path / "README.md").read_text() == "mine\n" and not (tmp_path / "config").exists()
    (tmp_path / "file").write_text("")
    assert cli.main(["init", str(tmp_path / "file")]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err


def test_a_run_outside_the_repository_plans_through_the_packaged_workflow(tmp_path, numba_cache):
    """`coatgear run -n soft` in an init'ed folder: the packaged Snakefile, its profile and rules plan."""
    assert cli.main(["init", str(tmp_path)]) == 0
    env = dict(os.environ, NUMBA_CACHE_DIR=numba_cache)
    proc = subprocess.run([sys.executable, "-m", "coatgear", "run", "soft", "-n", "-v"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    text = proc.stdout + proc.stderr
    assert f"-s {cli.packaged_snakefile().resolve()}" in text
    # the default profile beside the Snakefile (force-use-threads for the run: rules, a quiet console)
    assert f"workflow specific profile {cli.packaged_snakefile().resolve().parent / 'profiles' / 'default'}" in text
    assert "simulate: soft" in text and "This was a dry-run" in text
