"""Shared fixtures: the paper's gear pair and a smooth synthetic stiffness table.

The synthetic table keeps the dynamics tests independent of the stiffness
model; the end-to-end tests use the built-in model.
"""

import numpy as np
import pytest

from coatgear.geometry import GearPairSpec, mesh_geometry
from coatgear.stiffness.table import pair_positions_m, phase_grid, table_from_pair_curve, table_from_pairs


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


@pytest.fixture(scope="session")
def numba_cache(tmp_path_factory):
    """One numba cache for every Snakemake run of the session: the kernels compile once."""
    return str(tmp_path_factory.mktemp("numba_cache"))
