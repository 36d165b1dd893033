"""The hostile-config corpus (issue #24): every input of tests/hostile_corpus/ ends in exit code 2 and one
line naming the file and the config path, with no traceback and nothing written.

`coatgear check` runs in-process for each entry (milliseconds each); a few run through `snakemake -n`
too, as the workflow plans them (one Snakemake call costs seconds, so the default run holds one and
the extended run the others). The index, tests/hostile_corpus/index.yaml, gives each input's expected
message and where it comes from; a few inputs cannot be files in git (a FIFO, a directory, a file
above 1 MB, a table above a million rows) and are made by the test (MADE).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import yaml

from coatgear import cli

CORPUS = Path(__file__).resolve().parent / "hostile_corpus"
INDEX = yaml.safe_load((CORPUS / "index.yaml").read_text())
SNAKEFILE = Path(__file__).resolve().parents[1] / "Snakefile"
BASE = "reference_case: soft\ncases:\n  soft: {coating: {E_GPa: 105.0}}\n"


def _fifo(tmp: Path) -> Path:
    os.mkfifo(tmp / "fifo.yaml")
    return tmp / "fifo.yaml"


def _directory(tmp: Path) -> Path:
    (tmp / "dir.yaml").mkdir()
    return tmp / "dir.yaml"


def _big(tmp: Path) -> Path:
    (tmp / "big.yaml").write_text(BASE + "#" * 1_500_000 + "\n")
    return tmp / "big.yaml"


def _million_rows(tmp: Path) -> Path:
    rows = "".join(f"{22.5 * i / 1_000_000:.8f},360000\n" for i in range(1_000_001))
    (tmp / "long.csv").write_text("theta_p_deg,k_mesh_N_per_mm\n" + rows)
    (tmp / "long.yaml").write_text(BASE + "  fe: {stiffness_table: {path: long.csv, theta_column: theta_p_deg, "
                                          "k_column: k_mesh_N_per_mm, theta_unit: deg, k_unit: N/mm}}\n")
    return tmp / "long.yaml"


MADE = {  # name: (how the input is made in a temporary folder, the start of its message); from issue 24
    "fifo": (_fifo, "the configuration is a FIFO (named pipe), not a file"),
    "directory": (_directory, "the configuration is a directory, not a file"),
    "above_1_MB": (_big, "the configuration is 1.5 MB; at most 1 MB is read"),
    "table_above_a_million_rows": (_million_rows, "cases.fe.stiffness_table.path: 'long.csv' has more than "
                                                  "1,000,000 rows; a stiffness table has at most 1,000,000"),
}


def test_the_index_names_every_file_of_the_corpus_and_nothing_else():
    files = {p.name for p in CORPUS.iterdir() if p.name != "index.yaml"}
    assert files == set(INDEX)
    assert all(set(entry) == {"from", "expect"} and entry["from"] in ("issue 24", "new") and entry["expect"]
               for entry in INDEX.values())
    assert len(INDEX) + len(MADE) >= 60
    assert sum(e["from"] == "new" for e in INDEX.values()) >= 20  # beyond the issue's own inputs


def _check(path: Path, cwd: Path, capsys, monkeypatch) -> list[str]:
    """`coatgear check <path>` in-process from *cwd*: its stderr lines (exit code 2 asserted).

    The 60 s limit guards against a hang (an unguarded loader takes minutes on the bombs and
    the FIFO); it is not a speed target (benchmarks/bench_hostile_loader.py measures those).
    """
    monkeypatch.chdir(cwd)
    out = {}

    def work():
        try:
            out["code"] = cli.main(["check", str(path)])
        except BaseException as exc:  # noqa: BLE001 - a traceback is the failure this test looks for
            out["error"] = exc

    worker = threading.Thread(target=work, daemon=True)
    worker.start()
    worker.join(timeout=60.0)
    assert not worker.is_alive(), f"coatgear check {path.name} did not end within 60 s"
    assert "error" not in out, f"coatgear check {path.name} raised {out.get('error')!r}"
    captured = capsys.readouterr()
    assert out["code"] == 2, captured
    assert captured.out == "" and "Traceback" not in captured.err
    return captured.err.splitlines()


def _one_line(lines: list[str], path: Path) -> str:
    """The one message of *lines*, after ``coatgear: <path>:`` (a line number may follow: ``4: key …``)."""
    assert len(lines) == 1, lines
    prefix = f"coatgear: {path}:"
    assert lines[0].startswith(prefix), lines[0]
    return lines[0][len(prefix):].lstrip()


@pytest.mark.parametrize("name", sorted(INDEX))
def test_a_corpus_input_ends_in_exit_code_2_and_one_line(name, tmp_path, capsys, monkeypatch):
    before = sorted(p.name for p in CORPUS.iterdir())
    path = CORPUS / name
    message = _one_line(_check(path, tmp_path, capsys, monkeypatch), path)
    assert message.startswith(INDEX[name]["expect"]), message
    assert list(tmp_path.iterdir()) == []  # nothing written: no results/, no half-made folder
    assert sorted(p.name for p in CORPUS.iterdir()) == before


@pytest.mark.parametrize("name", sorted(MADE))
def test_a_made_input_ends_in_exit_code_2_and_one_line(name, tmp_path, capsys, monkeypatch):
    make, expect = MADE[name]
    path = make(tmp_path)
    made = sorted(p.name for p in tmp_path.iterdir())
    message = _one_line(_check(path, tmp_path, capsys, monkeypatch), path)
    assert message.startswith(expect), message
    assert sorted(p.name for p in tmp_path.iterdir()) == made  # nothing written beside the input


def _dry_run(tmp_path: Path, name: str) -> subprocess.CompletedProcess:
    """`snakemake -n` on corpus input *name* as the config file, in a fresh folder."""
    (tmp_path / "config").mkdir()
    shutil.copyfile(CORPUS / name, tmp_path / "config" / "config.yaml")
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-n", "-j1"], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=300)
    return proc


def _assert_refused_at_plan_time(tmp_path: Path, name: str) -> None:
    proc = _dry_run(tmp_path, name)
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr and "Error in rule" not in proc.stderr, proc.stderr
    coatgear = [ln.strip() for ln in proc.stderr.splitlines() if ln.startswith(("coatgear:", "  "))]
    expect = INDEX[name]["expect"]
    assert any(expect in ln for ln in coatgear), proc.stderr
    assert not (tmp_path / "results").exists()


def test_snakemake_refuses_the_issues_base_section_geometry_error_at_plan_time(tmp_path):
    """The issue's `shift_gear: -2`, named by the key the user wrote, in one line, by a dry run."""
    _assert_refused_at_plan_time(tmp_path, "shift_gear_minus_2.yaml")


@pytest.mark.extended
@pytest.mark.parametrize("name", ["coating_map_without_substrate_modulus.yaml", "sweep_negative_modulus.yaml",
                                  "coating_thicker_than_the_tooth.yaml", "sweep_named_to_escape.yaml",
                                  "alias_bomb.yaml", "utf16.yaml", "sweep_torque_line_load.yaml"])
def test_snakemake_refuses_a_corpus_input_at_plan_time(name, tmp_path):
    _assert_refused_at_plan_time(tmp_path, name)


@pytest.mark.extended
def test_snakemake_refuses_a_fifo_as_its_config_file_without_waiting(tmp_path):
    """The Snakefile reads config/config.yaml with coatgear's loader before its `configfile:` directive
    (a FIFO there made Snakemake wait forever); a --configfile it cannot guard (docs/architecture.md)."""
    (tmp_path / "config").mkdir()
    os.mkfifo(tmp_path / "config" / "config.yaml")
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-n", "-j1"], cwd=tmp_path,
                          env=dict(os.environ, MPLBACKEND="Agg"), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "coatgear: config/config.yaml: the configuration is a FIFO (named pipe), not a file" in proc.stderr
    assert not (tmp_path / "results").exists()
