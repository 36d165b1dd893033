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


def test_in_step_dips_make_the_map_independent_of_the_tolerance(paper_geometry):
    table, _ = builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, 60.0, BuiltinStiffnessSettings())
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
