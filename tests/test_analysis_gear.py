"""Periodicity of the gear model itself: period-1 at the paper's point, period-2 near resonance."""

import numpy as np
import pytest

from coatgear.analysis import analyse_response
from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table
from conftest import STIFFNESS_V2


@pytest.fixture(scope="module")
def uncoated_table(paper_geometry):
    return builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, 60.0,
                                   BuiltinStiffnessSettings(**STIFFNESS_V2))[0]


def analyse(table, geom, params, n_periods=300):
    resp, meta = simulate(table, geom, params, SolverSettings(span_mesh_periods=n_periods, samples_per_mesh_period=64))
    return analyse_response(resp, 64, meta["mesh_frequency_Hz"], meta["nominal_force_N"],
                            transient_periods=n_periods // 2)["metrics"].iloc[0]


def test_paper_operating_point_is_period_one(paper_geometry, uncoated_table):
    m = analyse(uncoated_table, paper_geometry, DynamicsParams())
    assert bool(m["settled"])
    assert (m["delta_periodicity"], m["x_p_periodicity"], m["y_p_periodicity"]) == ("period-1",) * 3
    assert m["frac_teeth_apart"] == 0.0
    # superharmonics: δ has clear content at mesh orders 1, 2 and 3
    assert min(m["delta_m_h1_amp"], m["delta_m_h2_amp"], m["delta_m_h3_amp"]) > 0.05e-6


def test_near_primary_resonance_is_period_two(paper_geometry, uncoated_table):
    speed = 2 * np.pi * 6500.0 / paper_geometry.spec.z_pinion  # mesh frequency 6.5 kHz
    m = analyse(uncoated_table, paper_geometry, DynamicsParams(speed_pinion_rad_per_s=speed))
    assert m["delta_periodicity"] == "period-2"
    assert m["frac_teeth_apart"] > 0.1  # the teeth separate: the backlash nonlinearity acts
