"""A contact loss that begins and ends inside one integration step is an event too.

Near grazing δ can dip past the backlash boundary and come back within one step.
Checked only at step ends, such a dip is missed: the brute-force map then depends
on the tolerance (at 9.5 kHz the uncoated pair read period-8 at rtol 1e-6 and
period-4 at 1e-9). With the dip located on the dense output both tolerances agree.
"""

import numpy as np

from coatgear.analysis import analyse
from coatgear.dynamics import DynamicsParams, SolverSettings
from coatgear.dynamics.simulate import run
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table
from conftest import STIFFNESS_V2


def test_in_step_dips_make_the_map_independent_of_the_tolerance(paper_geometry):
    table, _ = builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, 60.0,
                                   BuiltinStiffnessSettings(**STIFFNESS_V2))
    params = DynamicsParams(speed_pinion_rad_per_s=2 * np.pi * 9500.0 / 16)
    rows, events = [], []
    for rtol in (1e-6, 1e-9):
        result = run(table, paper_geometry, params, SolverSettings(rtol=rtol, span_mesh_periods=400),
                     stats_from_period=200, keep_response=False)
        rows.append(analyse(result, 200))
        events.append(result.meta["stats"]["backlash_events"])
    assert rows[0]["delta_periodicity"] == rows[1]["delta_periodicity"] == "period-4"
    assert events[0] == events[1]  # every contact loss counted at both tolerances
    assert abs(rows[0]["delta_m_p2p"] / rows[1]["delta_m_p2p"] - 1.0) < 1e-4


def _dip_by_bisection(y, y_new, h, k_stages, b, mode):
    """The dip search without the reach shortcut: bisect every sign change of δ̇ (reference).

    The step's interpolant is the kernel's compiled dense_eval (the search, not the interpolant, is under test;
    its Python version made this test take 11 CPU-s instead of 0.5)."""
    from coatgear.dynamics import kernel

    r0, r1 = y[6] - y[8] + y[9], y_new[6] - y_new[8] + y_new[9]
    if r0 * r1 >= 0.0:
        return 1.0, mode
    out = np.empty(10)
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        kernel.dense_eval(y, h, k_stages, mid, out)
        if (out[6] - out[8] + out[9]) * r0 > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13:
            break
    theta = 0.5 * (lo + hi)
    kernel.dense_eval(y, h, k_stages, theta, out)
    mode_ext = kernel.mode_of.py_func(out[1] - out[3] + out[4], b)
    return (theta, mode_ext) if mode_ext != mode else (1.0, mode)


def test_the_dip_shortcut_never_skips_a_dip():
    """Where the step's δ quartic provably stays in its mode the bisection is skipped; it
    must then agree with the full bisection, on steps that graze the boundary too."""
    from coatgear.dynamics import kernel

    rng = np.random.default_rng(7)
    b = 10e-6
    p = np.zeros(64)
    found = skipped = 0
    dp_c = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])  # the stages' times in the step
    h = 1e-5
    for _ in range(3000):
        mode = int(rng.choice([kernel.MODE_DRIVE, kernel.MODE_APART, kernel.MODE_BACK]))
        # δ at the step's start just inside its mode, and a step along which δ̇ = A (t − h/2):
        # δ dips by A h²/8 towards the boundary and comes back, as near grazing
        gap = abs(rng.normal(0.0, 2e-7))
        near_upper = mode == kernel.MODE_BACK or (mode == kernel.MODE_APART and rng.random() < 0.5)
        edge = -b - gap if mode == kernel.MODE_BACK else (b - gap if near_upper else b + gap)
        if mode == kernel.MODE_APART and not near_upper:
            edge = gap - b
        accel = abs(rng.normal(0.0, 2e4)) * (-1.0 if near_upper else 1.0)
        y = rng.normal(0.0, 1e-6, 10)
        y[[3, 4]] = 0.0
        y[1] = edge
        y[[6, 8, 9]] = (-0.5 * h * accel, 0.0, 0.0)
        k = rng.normal(0.0, 1e-3, (7, 10))
        k[:, [3, 4, 8, 9]] = 0.0
        k[:, 1] = -0.5 * h * accel + accel * h * dp_c
        k[:, 6] = accel
        y_new = np.empty(10)
        kernel.dense_eval(y, h, k, 1.0, y_new)
        if kernel.mode_of(y[1] - y[3] + y[4], b) != mode or kernel.mode_of(y_new[1] - y_new[3] + y_new[4], b) != mode:
            continue
        got = kernel.in_step_dip(y, y_new, h, k, p, b, mode, np.empty(10))
        want = _dip_by_bisection(y, y_new, h, k, b, mode)
        assert got == want
        found += want[1] != mode
        skipped += want[1] == mode
    assert found > 50 and skipped > 50  # both outcomes were exercised
