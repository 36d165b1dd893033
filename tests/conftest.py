"""Shared fixtures: the paper's gear pair and a smooth synthetic stiffness table.

The synthetic table keeps the dynamics tests independent of the stiffness
model; the end-to-end tests use the built-in model.

One numba cache and one parsed-import cache for the whole test run (see ``numba_cache``).
"""

import os
import shutil
import tempfile

# Set before anything imports numba or coatgear.dynamics: njit(cache=True) fixes its cache
# locator when the kernel module is imported. The kernels this process compiles (the
# in-process tests) and those of every subprocess (Snakemake jobs, fresh interpreters)
# go to and load from the same folder, so each compiles once per test run. A fresh folder
# per run: numba's index checks only the source file of each kernel, not what it inlines
# from other files, so a cache kept between runs could run yesterday's code.
_SESSION_CACHE = tempfile.mkdtemp(prefix="coatgear-tests-")
os.environ["NUMBA_CACHE_DIR"] = os.path.join(_SESSION_CACHE, "numba")
# The code hash's parsed imports, keyed by the sha256 of each module's source (content-
# addressed, so sharing is exact): each Snakemake call in a fresh directory would otherwise
# parse every module again (about 1.5 s a call).
os.environ["COATGEAR_CACHE_DIR"] = os.path.join(_SESSION_CACHE, "coatgear")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from coatgear.geometry import GearPairSpec, mesh_geometry  # noqa: E402
from coatgear.stiffness.table import (  # noqa: E402
    pair_positions_m, phase_grid, table_from_pair_curve, table_from_pairs)


@pytest.fixture(scope="session")
def paper_geometry():
    return mesh_geometry(GearPairSpec())


def synthetic_table(geom, k_base=2.0e8, k_bump=1.2e8, n_phase=360, constant=False):
    """A smooth single-pair curve laid onto the phase grid.

    ``constant=True`` gives a constant *mesh* stiffness k_base: the pair curve
    ramps up as sin² over the first double-contact zone and down as cos² over
    the last, so the two pairs in contact always sum to k_base.
    """
    if constant:
        # evaluated exactly at the grid positions: interpolation would break the sum
        phase = phase_grid(n_phase)
        s0, s1 = pair_positions_m(geom, phase)
        zone = geom.s_end_m - geom.s_start_m - geom.base_pitch_m

        def k_of(s):
            up = np.clip((s - geom.s_start_m) / zone, 0, 1)
            down = np.clip((geom.s_end_m - s) / zone, 0, 1)
            return k_base * np.sin(0.5 * np.pi * up) ** 2 * np.sin(0.5 * np.pi * down) ** 2

        return table_from_pairs(geom, phase, k_of(s0), k_of(np.minimum(s1, geom.s_end_m)))
    s = np.linspace(geom.s_start_m, geom.s_end_m, 4001)
    x = (s - geom.s_start_m) / (geom.s_end_m - geom.s_start_m)
    return table_from_pair_curve(geom, s, k_base + k_bump * np.sin(np.pi * x), n_phase)


@pytest.fixture(scope="session")
def smooth_table(paper_geometry):
    return synthetic_table(paper_geometry)


def pytest_unconfigure(config):
    shutil.rmtree(_SESSION_CACHE, ignore_errors=True)


@pytest.fixture(scope="session")
def numba_cache():
    """The session's numba cache (this process's ``NUMBA_CACHE_DIR``), for the subprocess runs:
    the kernels compile once per test run, in whichever process needs them first."""
    return os.environ["NUMBA_CACHE_DIR"]
