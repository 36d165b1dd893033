"""The per-pair mesh model (dynamics.mesh_model: per_pair; docs/model.md §7).

References independent of the per-pair kernel: the paper model's kernel (the identity with the
paper's STE written for every pair), the built-in loaded tooth contact analysis (quasi-static δ and
load shares), the closed-form quasi-static solution of the kernel's own linear springs with gaps
(:func:`coatgear.stiffness.ltca.water_fill`), and central differences of the flow (monodromy).

The tests that integrate the per-pair model compile its integrator (≈ 50 CPU-s cold, more than the paper
model's two kernels together) and run in CI's extended step (``python -m pytest -m extended``); the default
run checks the per-pair force law at given states (the response tables' code), which compiles in seconds.
"""

import numpy as np
import pytest
from checks import assert_same_run, monodromy_errors

from coatgear.analysis import analyse
from coatgear.dynamics import DynamicsParams, SolverSettings
from coatgear.dynamics import orbits as ob
from coatgear.dynamics import pair_kernel as pk
from coatgear.dynamics.params import P_B, P_CM, P_PB, P_SSTART, P_TMESH, pack
from coatgear.dynamics.simulate import run, static_initial_state
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Coating, Material, builtin_stiffness_table
from coatgear.stiffness.ltca import builtin_ltca, water_fill
from coatgear.tooth_modifications import (
    FlankModifications, PairModifications, ProfileRelief, ProfileStart, TipRounding, pair_separation, resolve_pair,
)
from conftest import STIFFNESS_V2

V2 = BuiltinStiffnessSettings(**STIFFNESS_V2)

STEEL = Material(210e9, 0.3)
PAPER_COATINGS = {"uncoated": None, "soft": Coating(55e-6, 105e9, 0.3), "stiff": Coating(55e-6, 420e9, 0.3)}


def long_tip_relief(g, amount_m):
    """Harris's long linear relief on both gears: from the single-contact boundary to the tip."""
    start_p = ProfileStart("roll_angle", g.s_single_end_m / g.base_radius_pinion_m)
    start_g = ProfileStart("roll_angle", (g.loa_length_m - g.s_single_begin_m) / g.base_radius_gear_m)
    return PairModifications(FlankModifications(tip_relief=ProfileRelief(amount_m, start_p)),
                             FlankModifications(tip_relief=ProfileRelief(amount_m, start_g)))


def rounded_relieved(radius_m=0.2e-3, relief_m=10e-6):
    flank = FlankModifications(tip_edge=TipRounding(radius_m),
                               tip_relief=ProfileRelief(relief_m, ProfileStart("length", 3e-3)))
    return PairModifications(flank, flank)


@pytest.fixture(scope="module")
def tables(paper_geometry):
    # model version 2's independent pairs: the per-pair kernel's springs are independent, so only there is the
    # LTCA the kernel's own quasi-static model (the coupled body: docs/model.md §7), and the features at 4500 Hz
    # were located on it
    return {name: builtin_stiffness_table(paper_geometry, STEEL, c, 60.0, V2)[0]
            for name, c in PAPER_COATINGS.items()}


# --- the identity: zero modifications and the paper's STE written for every pair -----------------

# the metrics compared: physical quantities (the settle and periodicity diagnostics are differences of
# nearly equal numbers, whose relative agreement says nothing)
METRICS = ("delta_m_mean", "delta_m_rms", "delta_m_p2p", "delta_m_max", "delta_m_min", "W_N_mean", "W_N_rms",
           "W_N_max", "W_N_min", "dynamic_factor", "f_delta_m_mean", "f_delta_m_p2p", "y_p_m_mean", "y_p_m_p2p",
           "x_p_m_p2p", "frac_teeth_apart", "frac_back_contact")


@pytest.mark.extended  # the per-pair integrator's compile (≈ 50 CPU-s cold): CI's extended step
@pytest.mark.parametrize("case,mesh_frequency_Hz", [("uncoated", 400.0), ("soft", 400.0), ("stiff", 400.0),
                                                    ("uncoated", 4500.0)])
def test_identity_with_the_paper_model(paper_geometry, tables, case, mesh_frequency_Hz):
    """The per-pair kernel reproduces the paper kernel to 1e-9 on the state, the exact per-period statistics,
    the Poincaré section and the metrics; at 4.5 kHz with contact loss and back-side impacts (both pairs
    switch together, events located per pair)."""
    table = tables[case]
    speed = 2 * np.pi * mesh_frequency_Hz / paper_geometry.spec.z_pinion
    solver = SolverSettings(rtol=1e-11, span_mesh_periods=40, samples_per_mesh_period=64)
    a = run(table, paper_geometry, DynamicsParams(speed_pinion_rad_per_s=speed), solver)
    b = run(table, paper_geometry, DynamicsParams(speed_pinion_rad_per_s=speed, mesh_model="per_pair",
                                                  per_pair_sine_ste=True), solver)
    if mesh_frequency_Hz > 1000:
        assert a.meta["stats"]["backlash_events"] > 100  # the check covers events
    assert_same_run(a, b)
    ma, mb = analyse(a, 20), analyse(b, 20)
    for key in METRICS:
        assert mb[key] == pytest.approx(ma[key], rel=1e-9, abs=1e-15), key


@pytest.mark.extended  # the per-pair integrator's compile (≈ 50 CPU-s cold): CI's extended step
def test_per_pair_without_sine_has_no_ste(paper_geometry, tables):
    """Without per_pair_sine_ste the unmodified pair is excited by its stiffness alone: e ≡ 0."""
    solver = SolverSettings(span_mesh_periods=4, samples_per_mesh_period=16)
    r = run(tables["uncoated"], paper_geometry, DynamicsParams(mesh_model="per_pair"), solver)
    assert np.all(r.response["e_m"] == 0.0)
    assert np.all(r.response["g_pair0_m"] == 0.0)  # the sharp pair's separation on the path


# --- quasi-static: the loaded tooth contact analysis ------------------------------------------------

QS_MODIFICATIONS = {
    "unmodified": lambda g: PairModifications(),
    "long_relief_10um": lambda g: long_tip_relief(g, 10e-6),
    "rounded_relieved": lambda g: rounded_relieved(),
    "rounded_0.3mm": lambda g: PairModifications(FlankModifications(tip_edge=TipRounding(0.3e-3)),
                                                 FlankModifications(tip_edge=TipRounding(0.3e-3))),
}


@pytest.fixture(scope="module")
def quasi_static(paper_geometry, tables):
    """One mesh period at f_m = 5 Hz (T_m = 0.2 s ≫ the mesh mode's decay, 0.2 ms), μ = 0 (the LTCA has no
    friction), after three periods; sampled on the LTCA's 360 phases."""
    g = paper_geometry
    out = {}
    for name, mods in QS_MODIFICATIONS.items():
        m = mods(g)
        params = DynamicsParams(mesh_model="per_pair", modifications=m, friction_coefficient=0.0,
                                speed_pinion_rad_per_s=2 * np.pi * 5.0 / g.spec.z_pinion)
        r = run(tables["uncoated"], g, params, SolverSettings(rtol=1e-9, span_mesh_periods=4,
                                                               samples_per_mesh_period=360))
        out[name] = (r.response.iloc[3 * 360:4 * 360].reset_index(drop=True),
                     builtin_ltca(g, STEEL, None, 60.0, m, V2))
    return out


def _linear_quasi_static(table, ltca):
    """The kernel's own quasi-static solution: linear springs of the table's pair stiffness (held at their end
    values past the path, as packed) with the LTCA's gaps, loaded by W₀ (water filling)."""
    k0, k1 = table["k_pair0_N_per_m"].to_numpy(), table["k_pair1_N_per_m"].to_numpy().copy()
    single = table["n_pairs"].to_numpy() == 1
    k1[single] = k1[np.flatnonzero(~single)[-1]]  # pair 1 past s_end: its value at the end of double contact
    k = np.column_stack([np.full_like(k0, k0[0]), k0, k1])
    return water_fill(ltca.gap_m, 1.0 / k, ltca.normal_force_N)


@pytest.mark.extended  # the per-pair integrator's compile (≈ 50 CPU-s cold): CI's extended step
@pytest.mark.parametrize("name", list(QS_MODIFICATIONS))
def test_quasi_static_matches_the_ltca(paper_geometry, tables, quasi_static, name):
    """δ − b and each pair's load share at 5 Hz against the built-in LTCA at the same torque.

    Tolerances: the kernel solves its own model — linear springs k_j(s) from the stiffness table with
    the LTCA's gaps — to 2e-4 of δ and 2e-3 in load share (the dynamic remainder at 5 Hz; samples
    within 12 phases after a jump of the quasi-static LTE, where the mesh mode rings down, left out).
    What separates that model from the LTCA is its stiffness: the table's is the sharp pair's secant
    stiffness at the sharp pair's load split, the LTCA's compliance depends on each pair's own load
    (Hertz, relative slope ≈ 0.1) and on the rounding's curvature. For the unmodified pair the two
    coincide (docs/modifications.md §3), so there the kernel must match the LTCA itself to 2e-4;
    modified, the kernel may differ from the LTCA by at most that model's own difference (+2e-4), and
    by at most 3 % of the mean LTE and 0.025 in load share (measured: 2.2 %, 0.017).
    """
    resp, ltca = quasi_static[name]
    b = 10e-6
    delta = resp["delta_m"].to_numpy() - b
    forces = np.column_stack([resp["W_pairm1_N"], resp["W_pair0_N"], resp["W_pair1_N"]])
    shares = forces / resp["W_N"].to_numpy()[:, None]
    d_lin, f_lin = _linear_quasi_static(tables["uncoated"], ltca)
    jumps = np.flatnonzero(np.abs(np.diff(np.r_[d_lin[-1], d_lin])) > 0.05e-6)
    keep = np.ones(d_lin.size, bool)
    for j in jumps:
        keep[j:j + 12] = False
    assert keep.sum() > 0.7 * keep.size
    scale = ltca.lte_m.mean()
    assert np.max(np.abs(delta - d_lin)[keep]) < 2e-4 * scale
    assert np.max(np.abs(shares - f_lin / ltca.normal_force_N)[keep]) < 2e-3
    err_kernel = np.max(np.abs(delta - ltca.lte_m)[keep])
    err_share = np.max(np.abs(shares - ltca.load_share)[keep])
    if name == "unmodified":
        assert err_kernel < 2e-4 * scale and err_share < 2e-3
    else:
        assert err_kernel <= np.max(np.abs(d_lin - ltca.lte_m)[keep]) + 2e-4 * scale
        assert err_kernel < 0.03 * scale and err_share < 0.025
    assert np.ptp(delta) == pytest.approx(np.ptp(ltca.lte_m), rel=0.08)


@pytest.mark.extended  # the per-pair integrator's compile (≈ 50 CPU-s cold): CI's extended step
def test_extended_contact_on_the_tip_rounding(quasi_static, paper_geometry):
    """A 0.3 mm rounding: the next pair touches before s_start under load (pair −1), as the LTCA finds."""
    resp, ltca = quasi_static["rounded_0.3mm"]
    assert (resp["contact_pairm1"] == 1).any() and (resp["W_pairm1_N"] > 0).any()
    early_kernel = np.mean(resp["W_pairm1_N"] > 0)
    early_ltca = np.mean(ltca.load_N[:, 0] > 0)
    assert early_ltca > 0.01
    assert early_kernel == pytest.approx(early_ltca, abs=3 / 360)


@pytest.mark.extended  # the per-pair integrator's compile (≈ 50 CPU-s cold): CI's extended step
def test_tip_relief_lowers_the_excitation(paper_geometry, tables, quasi_static):
    """Long tip relief halves the loaded TE's peak-to-peak (the LTCA) and the per-pair dynamics follows:
    at low speed δ's peak-to-peak falls in the LTCA's ratio, and the mesh force's peak-to-peak falls, at low
    speed and at the paper's 400 Hz."""
    lte_ratio = np.ptp(quasi_static["long_relief_10um"][1].lte_m) / np.ptp(quasi_static["unmodified"][1].lte_m)
    assert lte_ratio < 0.6
    dte_ratio = (np.ptp(quasi_static["long_relief_10um"][0]["delta_m"])
                 / np.ptp(quasi_static["unmodified"][0]["delta_m"]))
    assert dte_ratio == pytest.approx(lte_ratio, rel=0.05)
    w_p2p = {name: np.ptp(quasi_static[name][0]["W_N"]) for name in ("unmodified", "long_relief_10um")}
    assert w_p2p["long_relief_10um"] < 0.5 * w_p2p["unmodified"]
    g = paper_geometry
    solver = SolverSettings(span_mesh_periods=60, samples_per_mesh_period=128)
    w400 = {}
    for name, mods in (("unmodified", PairModifications()), ("long_relief_10um", long_tip_relief(g, 10e-6))):
        r = run(tables["uncoated"], g, DynamicsParams(mesh_model="per_pair", modifications=mods), solver,
                stats_from_period=40)
        w400[name] = float((r.periods["W_N_max"] - r.periods["W_N_min"]).iloc[-1])
    assert w400["long_relief_10um"] < 0.5 * w400["unmodified"]


# --- events, variational equations, orbits ----------------------------------------------------------

@pytest.fixture(scope="module")
def relieved_orbits(paper_geometry, tables):
    out = {}
    for f_m in (400.0, 4500.0):
        params = DynamicsParams(mesh_model="per_pair", modifications=rounded_relieved(),
                                speed_pinion_rad_per_s=2 * np.pi * f_m / paper_geometry.spec.z_pinion)
        table = tables["uncoated"]
        p, curve = pack(paper_geometry, params, SolverSettings(rtol=1e-12), table)
        y0 = ob.to_kernel(p, static_initial_state(p, float(table.k_mesh_N_per_m.mean()), params))
        y = ob.settle(p, curve, y0, 100)
        orb = ob.find_periodic_orbit(p, curve, y, 1, tol=1e-10)
        assert orb.converged
        out[f_m] = (p, curve, orb)
    return out


@pytest.mark.extended  # the per-pair variational kernel's compile (≈ 21 CPU-s): CI's extended step
def test_each_pair_contact_change_is_a_located_event(paper_geometry, relieved_orbits):
    """With tip relief every pair starts and ends its contact at δ = b + g(s_j): two located events per
    period, each where the pair's own boundary is crossed (to 1e-12 of b)."""
    p, curve, orb = relieved_orbits[400.0]
    assert orb.n_events == 2
    fl = ob.flow(p, curve, orb.y0, 1, variational=False, record=True)
    rt, rh, ry, rk, rd = fl.records
    modes = rd[:, 4].astype(np.int64)
    changes = np.flatnonzero(modes[1:] & pk.CONTACT_MASK != modes[:-1] & pk.CONTACT_MASK) + 1
    assert changes.size >= 2
    flanks = resolve_pair(paper_geometry, rounded_relieved())
    n_checked = 0
    for i in changes:
        if (modes[i] >> pk.IV_SHIFT) != (modes[i - 1] >> pk.IV_SHIFT):
            continue  # a breakpoint, not an event
        old, new = modes[i - 1] & pk.CONTACT_MASK, modes[i] & pk.CONTACT_MASK
        y = ry[i]  # the state at the start of the step after the event
        delta = y[1] - y[3] + y[4]
        phase = rt[i] / p[P_TMESH] - rd[i, 0]
        s0 = p[P_SSTART] + phase * p[P_PB]
        changed = [q for q in range(2) if (old >> 2 * q) & 3 != (new >> 2 * q) & 3]
        for q in changed:
            off = 0.0 if q == 0 else p[pk.PP_IV + pk.IV_W * int(modes[i] >> pk.IV_SHIFT) + 3]
            g = pair_separation(paper_geometry, flanks, np.array([s0 + off * p[P_PB]])).gap_m[0]
            assert abs(delta - (p[P_B] + g)) < 1e-12 * p[P_B] + 1e-9 * g
            n_checked += 1
    assert n_checked >= 2


@pytest.mark.extended  # the per-pair variational kernel's compile (≈ 21 CPU-s): CI's extended step
@pytest.mark.parametrize("mesh_frequency_Hz", [400.0, 4500.0])
def test_per_pair_saltation_matches_finite_differences(relieved_orbits, mesh_frequency_Hz):
    """Monodromy with the saltation at each pair's contact event (time-dependent surface δ = b + g(s(t)))
    against central differences of the flow; without saltation it is wrong."""
    p, curve, orb = relieved_orbits[mesh_frequency_Hz]
    assert orb.n_events >= 2
    with_saltation, without = monodromy_errors(ob, p, curve, orb.y0)
    assert with_saltation < 1e-6 and without > 1e-4


@pytest.mark.extended  # the per-pair variational kernel's compile (≈ 21 CPU-s): CI's extended step
def test_per_pair_orbit_agrees_with_brute_force(paper_geometry, tables, relieved_orbits):
    """The shooting orbit's metrics against a brute-force run that settled onto it."""
    p, curve, orb = relieved_orbits[400.0]
    met = ob.orbit_metrics(p, curve, orb.y0, 1)
    params = DynamicsParams(mesh_model="per_pair", modifications=rounded_relieved())
    r = run(tables["uncoated"], paper_geometry, params, SolverSettings(rtol=1e-10, span_mesh_periods=200),
            stats_from_period=199)
    last = r.periods.iloc[-1]
    assert met["delta_m_max"] == pytest.approx(last["delta_m_max"], rel=1e-6)
    assert met["delta_m_min"] == pytest.approx(last["delta_m_min"], rel=1e-6)
    assert met["W_N_max"] == pytest.approx(last["W_N_max"], rel=1e-5)
    assert met["frac_teeth_apart"] == 0.0 and met["n_events"] == 2
    assert ob.grazing_gap(p, curve, orb.y0, 1) > 0  # no pair grazes its boundary at 400 Hz


@pytest.mark.extended  # the per-pair variational kernel's compile (≈ 21 CPU-s): CI's extended step
def test_per_pair_continuation_in_mesh_frequency(paper_geometry, tables):
    """Pseudo-arclength continuation of a per-pair orbit (the parameter column by central differences)."""
    from coatgear.dynamics.continuation import ContinuationSettings, continue_case

    params = DynamicsParams(mesh_model="per_pair", modifications=rounded_relieved())
    df, meta = continue_case(tables["uncoated"], paper_geometry, params, SolverSettings(rtol=1e-9),
                             "mesh_frequency_Hz", 3000.0, 3300.0, ContinuationSettings(step=0.05, step_max=0.1),
                             settle_periods=200)
    ok = df[df["status"] == "converged"]
    assert len(ok) >= 4 and ok["value"].max() > 3200.0
    assert (ok["newton_iterations"] <= 4).all() and (ok["n_events"] == 2).all()


@pytest.mark.extended  # the per-pair variational kernel's compile (≈ 21 CPU-s): CI's extended step
def test_a_per_pair_case_runs_through_the_stages(tmp_path):
    """A configured per-pair case (0.2 mm rounding + 10 µm relief at 420 GPa) through the stiffness, dynamics
    and analysis stages: metrics from its orbit, with uncertainties, and the per-pair response columns."""
    from coatgear import api

    flank = {"tip_rounding_radius_mm": 0.2,
             "tip_relief": {"amount_um": 10, "shape": "linear", "start": {"length_mm": 3.0}}}
    cfg = {"cases": {"modified_420": {"label": "m", "coating": {"E_GPa": 420.0}, "dynamics": {"mesh_model": "per_pair"},
                                      "gear_pair": {"modifications": {"pinion": flank, "gear": flank}}}},
           "solver": {"span_mesh_periods": 200, "samples_per_mesh_period": 64}}
    res = api.run_case(cfg, "modified_420")
    m = res.metrics.iloc[0]
    assert m["metrics_source"] == "orbit" and m["delta_periodicity"] == "period-1"
    assert 1.0 < m["dynamic_factor"] < 1.05 and m["dynamic_factor_unc"] < 1e-4
    r = res.response
    assert {"W_pairm1_N", "g_pair0_m", "contact_pair1", "n_pairs_contact"} <= set(r.columns)
    assert np.allclose(r["W_pairm1_N"] + r["W_pair0_N"] + r["W_pair1_N"], r["W_N"], rtol=1e-12, atol=1e-9)


# --- the per-pair force law at given states (no integration: the default run's fast per-pair check) ----------

def _quasi_static_states(p, delta_m, n_samples):
    """Rest states (all velocities 0) with mesh deflection δ = y_p − y_g + u at every sample."""
    states = np.zeros((n_samples, 10))
    states[:, 1], states[:, 3] = -2e-6, 1e-6
    states[:, 4] = delta_m - states[:, 1] + states[:, 3]
    return states


def test_per_pair_force_law_at_given_states(paper_geometry, tables):
    """The per-pair mesh force at prescribed states, without integrating (the response tables' own code:
    :func:`coatgear.dynamics.simulate.response_frame`): unmodified, each pair in contact carries
    k_j (δ − b) and together they carry the paper model's W at the same state; with long tip relief
    each pair's separation is :func:`pair_separation`'s g(s_j) and its force k_j (δ − b − g_j) plus the damping
    of its moving separation (−c_j ġ_j), and a pair whose δ − b is below its g carries none. The integrated identity and quasi-static tests (above) are
    CI's extended step: they compile the per-pair integrator (≈ 50 CPU-s)."""
    from coatgear.dynamics.simulate import response_frame

    g = paper_geometry
    table = tables["uncoated"]
    n_per = 90  # samples per mesh period, on the table's phase grid (every 4th phase of 360)
    solver = SolverSettings(span_mesh_periods=1, samples_per_mesh_period=n_per)
    phase = np.arange(n_per) / n_per
    s0 = g.s_start_m + phase * g.base_pitch_m
    grid = table.iloc[::len(table) // n_per].reset_index(drop=True)
    k0, k1 = grid["k_pair0_N_per_m"].to_numpy(), grid["k_pair1_N_per_m"].to_numpy()
    b = DynamicsParams().backlash_half_m

    # unmodified, with the paper's STE written for every pair: per-pair against the paper model at the same states
    p_paper, c_paper = pack(g, DynamicsParams(), solver, table)
    p_pp, c_pp = pack(g, DynamicsParams(mesh_model="per_pair", per_pair_sine_ste=True), solver, table)
    states = _quasi_static_states(p_pp, b + 30e-6, n_per)
    paper = response_frame(p_paper, c_paper, states, np.ones(n_per, np.int8), n_per)
    both = np.where(k1 > 0, 5, 1).astype(np.int8)  # slot A (pair 0) in drive contact, and slot B where it holds pair 1
    pp = response_frame(p_pp, c_pp, states, both, n_per)
    d, d_dot = pp["delta_m"].to_numpy(), pp["delta_dot_m_per_s"].to_numpy()
    np.testing.assert_allclose(d, paper["delta_m"], rtol=1e-12)
    assert np.ptp(d) > 1e-6 and d.min() > b  # the STE moves δ; every pair stays in contact
    # f_j = δ − b and c_j = c_m k_j / k_mesh: W_j = k_j (δ − b + c_m δ̇ / k_mesh)
    k_mesh = grid["k_mesh_N_per_m"].to_numpy()
    f_eff = d - b + p_pp[P_CM] * d_dot / k_mesh
    assert np.max(np.abs(p_pp[P_CM] * d_dot / k_mesh)) > 1e-8  # the damping term counts
    np.testing.assert_allclose(pp["W_pair0_N"], k0 * f_eff, rtol=1e-9)
    np.testing.assert_allclose(pp["W_pair1_N"], k1 * f_eff, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(pp["W_N"], paper["W_N"], rtol=1e-9)
    np.testing.assert_allclose(pp["W_N"], k_mesh * f_eff, rtol=1e-9)
    np.testing.assert_allclose(pp["F_fric_N"], paper["F_fric_N"], rtol=1e-9, atol=1e-9)
    assert np.all(pp["g_pair0_m"] == 0.0) and np.all(pp["W_pairm1_N"] == 0.0)
    assert np.array_equal(pp["n_pairs_contact"], np.where(k1 > 0, 2, 1))

    # long tip relief: each pair's own separation and force
    mods = long_tip_relief(g, 10e-6)
    p_m, c_m = pack(g, DynamicsParams(mesh_model="per_pair", modifications=mods), solver, table)
    sep = resolve_pair(g, mods)
    gap = lambda s: pair_separation(g, sep, np.minimum(s, g.s_end_m)).gap_m  # noqa: E731
    s1 = s0 + g.base_pitch_m
    g0, g1 = gap(s0), gap(s1)
    delta_m = b + 4e-6  # below the relief's largest separation (10 µm): pairs near their tips are apart (no STE)
    bits0 = (delta_m >= b + g0).astype(np.int64)
    bits1 = np.where(k1 > 0, (delta_m >= b + g1).astype(np.int64), 0)
    assert 0 < bits0.sum() < n_per and bits1.sum() < np.count_nonzero(k1)  # both states occur
    recorded = (bits0 | (bits1 << 2)).astype(np.int8)  # the driver's mode_out dtype
    # the driver records a sample on a breakpoint with the interval before (pair_kernel.sample_mode): at phase 0
    # slot A still holds the pair that becomes pair 1, and slot B is empty (single contact at the period's end)
    assert k1[-1] == 0
    recorded[0] = bits1[0]
    r = response_frame(p_m, c_m, _quasi_static_states(p_m, delta_m, n_per), recorded, n_per)
    np.testing.assert_allclose(r["g_pair0_m"], g0, rtol=1e-6, atol=1e-12)
    assert np.all(r["e_m"] == 0.0)  # no STE without per_pair_sine_ste
    # at rest δ̇ = 0, but a relieved pair's separation moves with its contact point: ḟ_j = −ġ_j = −g'(s_j) ṡ
    s_dot = g.base_pitch_m / p_m[P_TMESH]
    h = 1e-8
    c_per_k = p_m[P_CM] / k_mesh
    for s, k, gj, bits, col in ((s0, k0, g0, bits0, "W_pair0_N"), (s1, k1, g1, bits1, "W_pair1_N")):
        # forward differences (right-continuous in time, as the samples: a relief's start is a kink of g),
        # backward at the path's end
        lo = np.where(s + h > g.s_end_m, s - h, s)
        dg = (gap(lo + h) - gap(lo)) / h
        want = np.where(bits == 1, k * (delta_m - b - gj - c_per_k * dg * s_dot), 0.0)
        assert np.max(np.abs(r[col] - want)) < 1e-6 * np.max(np.abs(want)) + 1e-9, col
    assert np.array_equal(r["contact_pair0"], bits0) and np.array_equal(r["contact_pair1"], bits1)
    sharp = k_mesh * (delta_m - b)  # the unmodified pair at this δ
    assert np.all(r["W_N"] <= sharp * (1 + 1e-9)) and np.any(r["W_N"] < 0.9 * sharp)  # relief only unloads


def test_per_pair_packs_the_pairs_own_stiffness_where_the_table_has_it(paper_geometry, smooth_table):
    """A table with each pair's own stiffness (an FE table of a modified pair, stiffness.table.OWN_COLUMNS):
    the per-pair model packs those columns, with the mesh damping of their mean; the paper model packs the
    table's k_pair, which hold the separations, unchanged."""
    from coatgear.dynamics.params import P_CM, pair_curve_from_table
    from coatgear.stiffness.table import own_stiffness_table, with_own_stiffness

    g, solver = paper_geometry, SolverSettings()
    k0, k1 = smooth_table["k_pair0_N_per_m"].to_numpy(), smooth_table["k_pair1_N_per_m"].to_numpy()
    table = with_own_stiffness(smooth_table, 1.3 * k0, 1.1 * k1)
    own = own_stiffness_table(table)
    assert own["k_mesh_N_per_m"].to_numpy() == pytest.approx(1.3 * k0 + 1.1 * np.where(smooth_table["n_pairs"] > 1, k1, 0))
    per_pair = DynamicsParams(mesh_model="per_pair", modifications=rounded_relieved())
    p_pp, curve_pp = pack(g, per_pair, solver, table)
    ref_pp, ref_curve = pack(g, per_pair, solver, own)
    np.testing.assert_array_equal(p_pp, ref_pp)
    np.testing.assert_array_equal(curve_pp, ref_curve)
    assert p_pp[P_CM] > pack(g, per_pair, solver, smooth_table)[0][P_CM]
    p_paper, curve_paper = pack(g, DynamicsParams(), solver, table)
    np.testing.assert_array_equal(curve_paper[:3], pair_curve_from_table(smooth_table, g)[0])
    np.testing.assert_array_equal(p_paper, pack(g, DynamicsParams(), solver, smooth_table)[0])
