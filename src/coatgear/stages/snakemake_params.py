"""Snakemake's comparison of job params, without importing pandas while no param can be a pandas object.

Snakemake 9 serialises every job's params through pandas whenever pandas is installed
(its persistence's ``_serialize_param`` picks ``_serialize_param_pandas``, which imports
pandas), so a no-op rerun of this workflow imported pandas for that alone: about 0.5 of
its 2 CPU-s. Until pandas is imported no param can be a pandas object, and the pandas
serialiser then returns exactly what the builtin one does; once pandas is imported (a
``run:`` rule's gather, say), Snakemake's own choice applies again. The Snakefile calls
:func:`compare_params_without_pandas` once; where Snakemake's internals are not the ones
described here it changes nothing.
"""

from __future__ import annotations

import sys

NAMES = ("_serialize_param_pandas", "_serialize_param_builtin")


def _serializer(self):
    return self._serialize_param_pandas if "pandas" in sys.modules else self._serialize_param_builtin


def compare_params_without_pandas() -> list[str]:
    """Patch Snakemake's persistence classes as described above; the names of those patched."""
    try:
        import snakemake.persistence as persistence
    except ImportError:
        return []
    patched = []
    for cls in list(vars(persistence).values()):  # PersistenceBase (Snakemake 9), Persistence before
        if not (isinstance(cls, type) and isinstance(cls.__dict__.get("_serialize_param"), property)):
            continue
        if all(callable(getattr(cls, n, None)) for n in NAMES):
            cls._serialize_param = property(_serializer)
            patched.append(cls.__name__)
    return patched
