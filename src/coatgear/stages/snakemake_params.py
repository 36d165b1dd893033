"""Snakemake's handling of job params, without importing pandas while no param can be a pandas object.

Snakemake 9 imports pandas (and tries polars) whenever it is installed, in two places a
run of this workflow always passes, though no param of it is a table:

- comparing a job's params with those recorded (its persistence's ``_serialize_param``
  picks ``_serialize_param_pandas``, which imports pandas): every call, a no-op rerun
  included, paid about 0.5 of a no-op's 2 CPU-s for it;
- storing a script job's params for the job's process
  (``iocontainers.Snakemake._safely_store_params``): the first script job of a run paid
  about 0.6 CPU-s in the Snakemake process for it.

Until pandas (or polars) is imported no param can be one of their objects, so both then do
exactly what the builtin path does: :func:`compare_params_without_pandas` makes Snakemake
take that path until then, and its own once either is imported (by anything). The Snakefile
calls it once; where Snakemake's internals are not the ones described here it changes nothing.
"""

from __future__ import annotations

import sys

SERIALIZERS = ("_serialize_param_pandas", "_serialize_param_builtin")


def _tables_imported() -> bool:
    return "pandas" in sys.modules or "polars" in sys.modules


def _serializer(self):
    return self._serialize_param_pandas if "pandas" in sys.modules else self._serialize_param_builtin


def _store_params_for(original, params_class):
    def _safely_store_params(self, params):
        if _tables_imported():
            return original(self, params)
        try:
            import numpy as np
        except ModuleNotFoundError:  # as Snakemake's own
            np = None
        # Snakemake's own with pandas and polars absent: only numpy arrays become lists
        self._params_store = params_class(toclone=list(params))
        self._params_types = dict()
        for i, value in enumerate(params):
            if np and isinstance(value, np.ndarray):
                self._params_store[i] = value.tolist()
                self._params_types[i] = "np.ndarray"
        self._params_store._take_names(params._get_names())

    _safely_store_params.__wrapped__ = original
    return _safely_store_params


def compare_params_without_pandas() -> list[str]:
    """Patch Snakemake as described above; the names of what was patched."""
    patched = []
    try:
        import snakemake.iocontainers as iocontainers
        import snakemake.persistence as persistence
    except ImportError:
        return patched
    for cls in list(vars(persistence).values()):  # PersistenceBase (Snakemake 9), Persistence before
        if not (isinstance(cls, type) and isinstance(cls.__dict__.get("_serialize_param"), property)):
            continue
        if all(callable(getattr(cls, n, None)) for n in SERIALIZERS):
            cls._serialize_param = property(_serializer)
            patched.append(f"{cls.__name__}._serialize_param")
    smk, params_class = getattr(iocontainers, "Snakemake", None), getattr(iocontainers, "Params", None)
    original = getattr(smk, "_safely_store_params", None)
    if callable(original) and params_class is not None and not hasattr(original, "__wrapped__"):
        smk._safely_store_params = _store_params_for(original, params_class)
        patched.append("Snakemake._safely_store_params")
    return patched
