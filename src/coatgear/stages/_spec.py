"""Stage parameters arrive from Snakemake as canonical JSON (key-sorted), so the config's key order never reruns a job."""

from __future__ import annotations

import json
from typing import Mapping


def as_params(spec: str | Mapping) -> dict:
    """A stage's parameter mapping from its canonical JSON text (or the mapping itself)."""
    return json.loads(spec) if isinstance(spec, str) else dict(spec)
