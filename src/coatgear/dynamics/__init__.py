"""The 6-DOF nonlinear dynamics stage (paper §2, Eqs. 1–9; docs/model.md)."""

import os as _os


def _default_numba_cache() -> None:
    """Give numba a cache of its own for this state of the package's source, unless one is chosen.

    numba checks a cached function against its own file only: a kernel of kernel.py cached before an edit
    of a function it inlines from friction.py or pair_kernel.py would keep the old code, silently. The
    workflow (its Snakefile) and the tests set ``NUMBA_CACHE_DIR`` per source state themselves; for the
    API and the command line this does, before any kernel module is imported: the user cache directory,
    ``coatgear/numba/<hash of this package's *.py>`` (all the numba code is in this package). If that
    folder cannot be made, numba's own default stays.
    """
    if "NUMBA_CACHE_DIR" in _os.environ:
        return
    import hashlib
    from pathlib import Path

    h = hashlib.sha256()
    for f in sorted(Path(__file__).parent.glob("*.py")):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    base = _os.environ.get("XDG_CACHE_HOME") or _os.path.join(_os.path.expanduser("~"), ".cache")
    path = _os.path.join(base, "coatgear", "numba", h.hexdigest()[:16])
    try:
        _os.makedirs(path, exist_ok=True)
    except OSError:
        return
    _os.environ["NUMBA_CACHE_DIR"] = path
    import sys

    if "numba" in sys.modules:  # imported before coatgear's kernels: it read its settings already
        from numba.core import config

        config.reload_config()


_default_numba_cache()

from .params import DynamicsParams, SolverSettings  # noqa: E402
from .simulate import DynamicsError, simulate  # noqa: E402

__all__ = ["DynamicsParams", "SolverSettings", "DynamicsError", "simulate"]
