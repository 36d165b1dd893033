"""Checksum records: a file touched after it was written is verified once, then trusted by its stat."""

import json
import os

import pandas as pd

from coatgear import io


def test_a_touched_output_is_verified_once_and_its_record_refreshed(tmp_path, monkeypatch):
    path = tmp_path / "t.parquet"
    io.write_table(pd.DataFrame({"x": [1.0, 2.0]}), path)
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 16_000_000))  # as Snakemake touches outputs
    assert io.integrity_problem(path) is None  # read once: the content is the recorded one
    record = json.loads(io.checksum_record_path(path).read_text())
    assert record["mtime_ns"] == path.stat().st_mtime_ns
    assert not list(io.checksum_record_path(path).parent.glob("*.part"))

    def no_read(_path):
        raise AssertionError("a file whose stat matches its record must not be read")

    monkeypatch.setattr(io, "file_sha256", no_read)
    assert io.integrity_problem(path) is None  # trusted by size and time now


def test_an_edit_that_keeps_the_size_is_still_found_and_not_refreshed(tmp_path):
    path = tmp_path / "t.parquet"
    io.write_table(pd.DataFrame({"x": [1.0, 2.0]}), path)
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))  # same size, new time
    before = io.checksum_record_path(path).read_text()
    assert "sha256 differs" in io.integrity_problem(path)
    assert io.checksum_record_path(path).read_text() == before
    assert "sha256 differs" in io.integrity_problem(path, full=True)

