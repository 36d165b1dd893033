"""Parquet input/output in one place: deterministic bytes, JSON metadata.

Every table coatgear writes goes through :func:`write_table`: fixed
compression, format version, row-group size and no pandas index, and the
schema metadata holds one sorted JSON document under the key ``coatgear``.
No timestamps, hostnames or absolute paths are written, so the same inputs
give byte-identical files.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from ._version import __version__

# pandas and pyarrow are imported where a table is read or written, so that code
# which only needs canonical JSON or an atomic path (config planning in the
# Snakemake process, file copies) does not pay for them.

METADATA_KEY = b"coatgear"


def _jsonable(value: Any) -> Any:
    """Convert numpy scalars/arrays and tuples into plain JSON types."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return value


def canonical_json(value: Any) -> str:
    """Sorted, compact JSON: the same mapping always gives the same string."""
    try:  # plain config data (str keys, builtin values) needs no conversion: the common, fast case
        return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=True)
    except TypeError:
        return json.dumps(_jsonable(value), sort_keys=True, separators=(",", ":"), allow_nan=True)


FILE_MODE = 0o644  # mkstemp creates 0600; outputs are meant to be shared


def atomic_path(path: str | os.PathLike) -> tuple[Path, Path]:
    """A temporary sibling of *path* to write to, then rename (no half-written file)."""
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".part", dir=final.parent)
    os.close(fd)
    os.chmod(tmp, FILE_MODE)
    return Path(tmp), final


def write_table(df, path: str | os.PathLike, metadata: dict[str, Any] | None = None) -> Path:
    """Write the DataFrame *df* to Parquet deterministically with *metadata* (JSON) in the schema.

    The file appears atomically: it is written to a temporary sibling and renamed.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    meta = dict(metadata or {})
    meta.setdefault("coatgear_version", __version__)
    table = pa.Table.from_pandas(df, preserve_index=False)
    # pandas' own metadata block is dropped: it carries library versions only.
    table = table.replace_schema_metadata({METADATA_KEY: canonical_json(meta).encode()})
    tmp, final = atomic_path(path)
    try:
        pq.write_table(
            table,
            tmp,
            compression="zstd",
            compression_level=3,
            version="2.6",
            row_group_size=1 << 20,
            use_dictionary=False,
            write_statistics=True,
            store_schema=True,
        )
        os.replace(tmp, final)
    finally:
        if tmp.exists():
            tmp.unlink()
    record_checksum(final)
    return final


def write_text(text: str, path: str | os.PathLike) -> Path:
    """Write a text file (UTF-8, LF) atomically, with its checksum record."""
    tmp, final = atomic_path(path)
    try:
        tmp.write_text(text, encoding="utf-8", newline="\n")
        os.replace(tmp, final)
    finally:
        if tmp.exists():
            tmp.unlink()
    record_checksum(final)
    return final


def read_table(path: str | os.PathLike):
    """Read a coatgear Parquet file: (DataFrame, metadata mapping)."""
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    raw = (table.schema.metadata or {}).get(METADATA_KEY, b"{}")
    return table.to_pandas(), json.loads(raw)


def read_metadata(path: str | os.PathLike) -> dict[str, Any]:
    """Only the metadata mapping of a coatgear Parquet file."""
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    return json.loads((schema.metadata or {}).get(METADATA_KEY, b"{}"))


# --------------------------------------------------------------------------- integrity records
CHECKSUM_DIR = ".checksums"


def checksum_record_path(path: str | os.PathLike) -> Path:
    """Where the record of *path* lives: ``<dir>/.checksums/<name>.json`` (hidden, one per file)."""
    p = Path(path)
    return p.parent / CHECKSUM_DIR / f"{p.name}.json"


def file_sha256(path: str | os.PathLike) -> str:
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def record_checksum(path: str | os.PathLike) -> Path:
    """Record the sha256, size and modification time of a file just written (atomically)."""
    p = Path(path)
    st = p.stat()
    record = {"sha256": file_sha256(p), "size": st.st_size, "mtime_ns": st.st_mtime_ns}
    tmp, final = atomic_path(checksum_record_path(p))
    tmp.write_text(json.dumps(record, sort_keys=True) + "\n")
    os.replace(tmp, final)
    return final


def integrity_problem(path: str | os.PathLike, full: bool = False) -> str | None:
    """Why *path* cannot be trusted (missing, no record, truncated, edited), or None.

    A file whose size and modification time match its record is trusted without
    reading it, as git trusts its index; ``full=True`` always compares the sha256.
    A file whose sha256 matches but whose modification time does not (Snakemake touches
    a job's outputs after it ends) gets its record refreshed with the new time, as
    ``git status`` refreshes its index, so the next check trusts it without reading it.
    """
    p = Path(path)
    rec_path = checksum_record_path(p)
    if not p.is_file():
        return "deleted" if rec_path.is_file() else "missing"
    try:
        record = json.loads(rec_path.read_text())
    except (OSError, ValueError):
        return "has no checksum record (written by an interrupted job or another tool)"
    st = p.stat()
    if st.st_size != record["size"]:
        return f"is {st.st_size} bytes, {record['size']} were written (truncated or edited)"
    if full or st.st_mtime_ns != record["mtime_ns"]:
        if file_sha256(p) != record["sha256"]:
            return "was changed after it was written (sha256 differs from its record)"
        if st.st_mtime_ns != record["mtime_ns"]:
            _refresh_record(rec_path, dict(record, mtime_ns=st.st_mtime_ns))
    return None


def _refresh_record(rec_path: Path, record: dict) -> None:
    """Rewrite a verified record (atomically); a read-only results folder just keeps the old one."""
    tmp = None
    try:
        tmp, final = atomic_path(rec_path)
        tmp.write_text(json.dumps(record, sort_keys=True) + "\n")
        os.replace(tmp, final)
    except OSError:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
