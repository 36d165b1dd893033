"""dynamics.borrow: a view without reference counting reads and writes the array it borrows."""

import numpy as np
from numba import njit

from coatgear.dynamics.borrow import borrowed


@njit(cache=False)
def _through_views(a, b, none):
    va, vb = borrowed(a), borrowed(b)
    vb[1, 2] = 7.0  # written through the view
    total = 0.0
    for i in range(va.shape[0]):
        total += va[i]
    return total, vb.shape[0], vb.shape[1], vb[0, 1], borrowed(none) is None


def test_a_borrowed_view_is_the_array():
    a = np.arange(5.0)
    base = np.arange(24.0).reshape(4, 6)
    b = base[::2, 1:]  # strided: the view keeps the strides
    total, n0, n1, b01, none_stays = _through_views(a, b, None)
    assert total == 10.0 and (n0, n1) == (2, 5) and b01 == 2.0 and none_stays
    changed = np.argwhere(base != np.arange(24.0).reshape(4, 6))
    assert changed.tolist() == [[2, 3]] and base[2, 3] == 7.0  # written through, to the one element
