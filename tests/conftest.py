"""Shared fixtures: the paper's gear pair and a smooth synthetic stiffness table.

The synthetic table keeps the dynamics tests independent of the stiffness
model; the end-to-end tests use the built-in model.

One numba cache and one parsed-import cache for the whole test run (see ``numba_cache``), and
the pipeline runs that several tests share (tests/shared_runs.py), in one process or over
pytest-xdist's workers.
"""

import atexit
import os
import shutil
import tempfile
import warnings

# Set before anything imports numba or coatgear.dynamics: njit(cache=True) fixes its cache
# locator when the kernel module is imported. The kernels this process compiles (the
# in-process tests) and those of every subprocess (Snakemake jobs, fresh interpreters)
# go to and load from the same folder, so each compiles once per test run. A fresh folder
# per run: numba's index checks only the source file of each kernel, not what it inlines
# from other files, so a cache kept between runs could run yesterday's code. A run given
# COATGEAR_TEST_SESSION_DIR uses (and keeps) that folder instead: test processes started
# by this one (pytest-xdist's workers) inherit it, and CI's two test steps share one, on
# the same checkout.
_OWN_SESSION_DIR = not os.environ.get("COATGEAR_TEST_SESSION_DIR")
if _OWN_SESSION_DIR:
    os.environ["COATGEAR_TEST_SESSION_DIR"] = tempfile.mkdtemp(prefix="coatgear-tests-")
    # removed when this process ends (pytest-xdist's controller ends after its workers)
    atexit.register(shutil.rmtree, os.environ["COATGEAR_TEST_SESSION_DIR"], True)
_SESSION_CACHE = os.environ["COATGEAR_TEST_SESSION_DIR"]
os.environ["NUMBA_CACHE_DIR"] = os.path.join(_SESSION_CACHE, "numba")
# The code hash's parsed imports, keyed by the sha256 of each module's source (content-
# addressed, so sharing is exact): each Snakemake call in a fresh directory would otherwise
# parse every module again (about 1.5 s a call).
os.environ["COATGEAR_CACHE_DIR"] = os.path.join(_SESSION_CACHE, "coatgear")
# Every Snakemake call loads the SLURM executor plugin (the [cluster] extra), and where SLURM's
# commands are installed it runs `scontrol show config` at import (docs/cluster.md); with no
# controller running, as on a machine where CI's .ci/slurm has run, that waits 9-10 s per call.
# The tests' Snakemake runs are local: for them SLURM's commands read a configuration whose
# controller refuses the connection at once, so the probe fails in milliseconds instead (it
# fails either way; the plugin then does what it does without the probe).
_SLURM_CONF = os.path.join(_SESSION_CACHE, "slurm.conf")
if not os.path.exists(_SLURM_CONF):  # written once (atomically): the workers find it
    with open(f"{_SLURM_CONF}.{os.getpid()}", "w") as _conf:
        _conf.write("# The coatgear tests' (tests/conftest.py): no controller here.\n"
                    "ClusterName=coatgear-tests\nSlurmctldHost=localhost(127.0.0.1)\nMessageTimeout=1\n")
    os.replace(_conf.name, _SLURM_CONF)
os.environ["SLURM_CONF"] = _SLURM_CONF

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from shared_runs import SHARED_RUNS, kernel_warm_up  # noqa: E402

from coatgear.geometry import GearPairSpec, mesh_geometry  # noqa: E402
from coatgear.stiffness.table import (  # noqa: E402
    pair_positions_m, phase_grid, table_from_pair_curve, table_from_pairs)


#: The built-in model before version 3 (Sainsot's foundation fit, independent pairs). The dynamics tests that look
#: at a feature at a given frequency (a fold, a period doubling, a grazing dip) located it on this model's table;
#: they test the integrator and the analysis, not the stiffness model, so they keep their table.
STIFFNESS_V2 = {"foundation": "sainsot", "body_coupling": False}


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


# A run of this many test modules compiles the kernels before its first test (shared_runs below);
# a smaller one compiles them where a test first needs them.
BROAD_RUN_MODULES = 5


@pytest.hookimpl(tryfirst=True)  # before pytest-xdist's own hook reads the groups
def pytest_collection_modifyitems(config, items):
    """Groups and order for pytest-xdist (``--dist loadgroup --no-loadscope-reorder``).

    Each module's tests form one group, run by one worker (its module fixtures are computed
    once), except the workflow tests: each runs a pipeline of its own or works on a copy of
    the shared base run, so each is a group of its own and they spread over the workers.
    The workers take the groups in this order: those with a ``slow`` test first, so that no
    long test is left for the end, then the others; in each, first those that need no shared
    run (which is running meanwhile), then those that do. Without xdist the same order applies.
    """
    groups: dict[str, list] = {}
    for item in items:
        mark = item.get_closest_marker("xdist_group")
        if mark is not None:
            name = mark.args[0] if mark.args else mark.kwargs.get("name", "default")
        elif item.module.__name__ == "test_workflow":
            name = item.nodeid  # no group: xdist schedules it alone
        else:
            name = item.module.__name__
            item.add_marker(pytest.mark.xdist_group(name))
        groups.setdefault(name, []).append(item)

    def rank(group):
        needs_shared_run = any(name in item.fixturenames for item in group for name in SHARED_RUNS)
        return not any(item.get_closest_marker("slow") for item in group), needs_shared_run

    items[:] = [item for group in sorted(groups.values(), key=rank) for item in group]  # a stable sort


@pytest.fixture(scope="session", autouse=True)
def shared_runs(request, tmp_path_factory):
    """The shared runs (tests/shared_runs.py), in a folder all processes of this pytest run see.

    A run of several test modules (or of a test of a shared run) compiles the numba kernels
    first, in the background, and this process waits for that before its first test: the
    kernels are then loaded from the session's cache, not compiled again here. Then the
    shared runs its tests need start, in the background (their tests wait for them).
    """
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent  # the controller's basetemp: one per pytest run, above the workers'
    items = request.session.items
    runs = {name: make(root) for name, make in SHARED_RUNS.items()}
    wanted = [run for name, run in runs.items() if any(name in item.fixturenames for item in items)]
    if wanted or len({item.module.__name__ for item in items}) >= BROAD_RUN_MODULES:
        warm_up = kernel_warm_up(root)
        if warm_up.wait() != 0:  # the kernel tests fail with their own errors
            warnings.warn(f"the numba warm-up failed:\n{warm_up.log_tail(3000)}")
    for run in wanted:
        run.start_once()
    return runs


@pytest.fixture(scope="session")
def numba_cache():
    """The session's numba cache (this process's ``NUMBA_CACHE_DIR``), for the subprocess runs:
    the kernels compile once per test run (the warm-up of ``shared_runs``, or in a small run
    in whichever process needs them first) and load everywhere else."""
    return os.environ["NUMBA_CACHE_DIR"]
