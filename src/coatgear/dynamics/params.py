"""Parameters of the 6-DOF model (paper Table 3) and their packing for the kernel.

Dataclasses live here, at the edge; the numba kernel sees one float64 array
``p`` whose slots are named by the ``P_*`` indices below, plus the single-pair
stiffness curve on a uniform grid in the contact position ``s``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
import pandas as pd

from ..geometry import MeshGeometry
from ..stiffness.table import own_stiffness_table
from . import friction as fric
from ..tooth_modifications import SEPARATION_MAX_KINKS, PairModifications

MESH_MODELS = ("paper", "per_pair")


@dataclass(frozen=True)
class DynamicsParams:
    """Physical inputs of the dynamic model; defaults are the paper's Table 3."""

    mass_pinion_kg: float = 0.676
    mass_gear_kg: float = 1.084
    inertia_pinion_kg_m2: float = 4.07e-4
    inertia_gear_kg_m2: float = 1.168e-3
    speed_pinion_rad_per_s: float = 50.0 * np.pi
    torque_pinion_Nm: float = 60.0
    torque_gear_Nm: float = 90.0
    support_stiffness_N_per_m: float = 6.56e7  # k_px = k_py = k_gx = k_gy
    support_damping_N_s_per_m: float = 1.8e5
    ste_amplitude_m: float = 10e-6  # e_a of Eq. (9)
    ste_phase_rad: float = 0.0  # φ_e
    backlash_half_m: float = 10e-6  # b of Eq. (7); Table 3 read as 2b = 20 µm
    damping_ratio: float = 0.07  # ξ of Eq. (6)
    friction_coefficient: float = 0.067  # μ
    mesh_damping_mass: str = "translational"  # Eq. (6) as printed; or "torsional"
    # "paper": W = k(t) f(δ) + c_m δ̇ with one contact mode (Eqs. 5, 7); "per_pair": each tooth pair with its
    # own no-load separation from ``modifications``, contact and friction (docs/model.md §7)
    mesh_model: str = "paper"
    # per_pair only: add the paper's sine STE (ste_amplitude_m, ste_phase_rad) to every pair's separation
    per_pair_sine_ste: bool = False
    modifications: PairModifications = field(default_factory=PairModifications)  # per_pair only
    # a lubricated friction model per pair (docs/friction.md); None: the constant μ = friction_coefficient
    friction: fric.FrictionSettings | None = None
    contact_modulus_Pa: float = 0.0  # E* of the flanks for the Hertz pressure of a lubricated model

    def __post_init__(self):
        if self.mesh_model not in MESH_MODELS:
            raise ValueError(f"mesh_model={self.mesh_model!r}: use one of {MESH_MODELS}")
        if self.lubricated:
            if not self.contact_modulus_Pa > 0.0:
                raise ValueError(f"contact_modulus_Pa={self.contact_modulus_Pa}: a lubricated friction model "
                                 f"needs the flanks' E* > 0")

    @property
    def lubricated(self) -> bool:
        """Whether μ_j is evaluated per pair in the kernel (a model other than ``constant``)."""
        return self.friction is not None and self.friction.model != "constant"

    @property
    def sine_ste(self) -> bool:
        """Whether the kernel carries the sine STE e(t) of Eq. (9)."""
        return self.mesh_model == "paper" or self.per_pair_sine_ste

    def as_dict(self) -> dict:
        d = asdict(self)
        if self.mesh_model == "paper":  # the paper's runs keep the metadata they had
            for name in ("mesh_model", "per_pair_sine_ste", "modifications"):
                d.pop(name)
        if not self.lubricated:  # and so do the constant-μ runs
            d.pop("friction")
            d.pop("contact_modulus_Pa")
        return d


@dataclass(frozen=True)
class SolverSettings:
    """Integration and output grid.

    The paper's fixed step π/(150 ω_p) is far above the stability limit, so it is
    never a step here: the adaptive Dormand–Prince pair chooses the step, and
    the output is sampled on ``samples_per_mesh_period`` points per mesh period.
    """

    rtol: float = 1e-6
    span_mesh_periods: int | None = None  # None: the paper's 100π/ω_p
    samples_per_mesh_period: int = 64
    initial_state: str = "static"  # "static" equilibrium estimate or "zero"
    max_steps: int = 50_000_000
    max_abs_delta_m: float = 1e-3  # a deflection beyond this is a diverged run
    first_step_s: float = 0.0  # 0: chosen automatically

    def as_dict(self) -> dict:
        return asdict(self)


# --- packed parameter array: named slots -----------------------------------
P_MP, P_MG, P_IP, P_IG = 0, 1, 2, 3
P_RBP, P_RBG, P_LOA = 4, 5, 6
P_KB, P_CB = 7, 8
P_MU, P_CM = 9, 10
P_B, P_EA, P_WE, P_PHE = 11, 12, 13, 14
P_TMESH = 15  # mesh period, s
P_SSTART, P_SEND, P_SPITCH, P_PB = 16, 17, 18, 19
P_AT = 20  # torsional forcing r_bp T_p/I_p + r_bg T_g/I_g, m/s²
P_CT = 21  # torsional compliance r_bp²/I_p + r_bg²/I_g, 1/kg
P_MODEL = 22  # mesh model: MODEL_PAPER (0) or MODEL_PER_PAIR (1)
P_DS = 23  # stiffness-grid spacing p_b/n_phase, m
P_PHI0 = 24  # mesh phase at t = 0
P_DMAX = 25  # divergence bound on |δ|
P_RTOL = 26
P_ATOL_X, P_ATOL_V = 27, 28
P_H0 = 29
# reciprocals, so the right-hand side multiplies instead of dividing
P_INV_MP, P_INV_MG, P_INV_DS, P_RBP_IP, P_RBG_IG = 30, 31, 32, 33, 34
# stiffness zones (see pair_curve_from_table): LOA origin and number of cells of each
P_ZORIGIN, P_ZCELLS = 35, 38  # three slots each
N_PARAMS = 41
# --- lubricated friction (docs/friction.md): slots after the paper model's N_PARAMS ---------------------
# nominal rotation speeds (the kinematics of every pair come from them, as λ_j does), 1/face width, then
# the friction model packed by friction.pack (its slots F_* from P_FR_C). The per-pair model appends the
# whole block (N_PARAMS_FRICTION slots, the paper's layout) after its N_PARAMS_PER_PAIR (driver.friction_arg).
P_FR_OMEGA_P, P_FR_OMEGA_G, P_FR_INV_B = 41, 42, 43
P_FR_C = 44
N_PARAMS_FRICTION = P_FR_C + fric.N_FRICTION
ZONE_DOUBLE, ZONE_SINGLE, ZONE_LEAVING = 0, 1, 2
MODEL_PAPER, MODEL_PER_PAIR = 0.0, 1.0

# --- per-pair mesh model (dynamics/per_pair.py packs it, dynamics/pair_kernel.py reads it) ---------------
# Slots after N_PARAMS. The separation g(s) of a tooth pair is a chain of cubic zones between its kinks;
# the breakpoints (the paper's, the kinks and the ends of reach, as mesh phases) cut the mesh period into
# intervals, over each of which every slot's pair, stiffness zone, separation zone and λ are fixed.
PP_NBP = 41  # number of breakpoints
PP_MAX_BP = SEPARATION_MAX_KINKS + 8  # the paper's 3, the ends of reach, the kinks
PP_BP = 42  # sorted breakpoint phases in [0, 1), PP_MAX_BP slots
PP_IV = PP_BP + PP_MAX_BP  # per interval IV_W values, PP_MAX_BP intervals
(IV_KZONE_A, IV_GZONE_A, IV_LAM_A, IV_OFF_B, IV_KZONE_B, IV_GZONE_B, IV_LAM_B, IV_ONPATH_B, IV_SRC_A,
 IV_SRC_B) = range(10)
IV_W = 10
# IV_SRC_*: where a slot's contact state comes from as its interval starts: from the state (a pair new to the
# slot), or carried over from slot A or slot B of the interval before
SRC_NEW, SRC_A, SRC_B = 0, 1, 2
PP_SEP = PP_IV + IV_W * PP_MAX_BP  # per separation zone: origin (m), 1/spacing (1/m), cells
PP_KZ = PP_SEP + 3 * PP_MAX_BP  # per stiffness zone (the 5 below): LOA origin (m), cells
N_PARAMS_PER_PAIR = PP_KZ + 2 * 5
# curve zones beyond the three of the paper: a pair's stiffness held at its value at s_start (the next pair
# touching early, on the gear's tip edge) and at s_end (the old pair touching late, on the pinion's tip
# edge), then the separation zones
ZONE_K_BEFORE, ZONE_K_AFTER, ZONE_SEP0 = 3, 4, 5

# Index of each state in the integrated vector (docs/model.md, "The rigid-body mode"):
# u = r_bp θ_p − r_bg θ_g is the relative torsional coordinate along the LOA.
STATE_NAMES = ("x_p_m", "y_p_m", "x_g_m", "y_g_m", "u_m",
               "x_p_dot_m_per_s", "y_p_dot_m_per_s", "x_g_dot_m_per_s", "y_g_dot_m_per_s", "u_dot_m_per_s")
N_STATE = 10


def mesh_period_s(geom: MeshGeometry, params: DynamicsParams) -> float:
    """T_m = 2π / (z_p ω_p)."""
    return 2.0 * np.pi / (geom.spec.z_pinion * params.speed_pinion_rad_per_s)


def equivalent_torsional_mass_kg(geom: MeshGeometry, params: DynamicsParams) -> float:
    """m_e = 1 / (r_bp²/I_p + r_bg²/I_g): the mass of the relative torsional mode."""
    return 1.0 / (geom.base_radius_pinion_m**2 / params.inertia_pinion_kg_m2
                  + geom.base_radius_gear_m**2 / params.inertia_gear_kg_m2)


def mesh_damping_N_s_per_m(k_mean_N_per_m: float, geom: MeshGeometry, params: DynamicsParams) -> float:
    """Eq. (6): c_m = 2ξ sqrt(k_mm / (1/m_p + 1/m_g)), total for the mesh.

    ``mesh_damping_mass="torsional"`` uses the equivalent torsional mass m_e
    instead of the translational masses the paper prints.
    """
    if params.mesh_damping_mass == "translational":
        m_red = 1.0 / (1.0 / params.mass_pinion_kg + 1.0 / params.mass_gear_kg)
    elif params.mesh_damping_mass == "torsional":
        m_red = equivalent_torsional_mass_kg(geom, params)
    else:
        raise ValueError(f"mesh_damping_mass={params.mesh_damping_mass!r}: use 'translational' or 'torsional'")
    return 2.0 * params.damping_ratio * np.sqrt(k_mean_N_per_m * m_red)


def not_a_knot_cells(y: np.ndarray) -> np.ndarray:
    """Not-a-knot cubic spline through y at unit spacing: (n − 1, 4) cell coefficients.

    Cell i: y(x) = c0 + c1 f + c2 f² + c3 f³, f = x − i — the spline of
    ``scipy.interpolate.CubicSpline(..., bc_type="not-a-knot")`` (de Boor,
    *A Practical Guide to Splines*, ch. IV), solved here for the second
    derivatives M_i with numpy alone: importing scipy.interpolate costs every
    simulation job about half a CPU-second. Interior rows M_(i−1) + 4 M_i + M_(i+1)
    = 6 Δ²y_i; not-a-knot rows (continuous y‴ at the second and the last-but-one
    node) M_0 − 2 M_1 + M_2 = 0 and its mirror. Three nodes: the parabola through
    them; two: the line.
    """
    y = np.asarray(y, dtype=float)
    n = y.size
    if n == 2:
        m = np.zeros(2)
    elif n == 3:
        m = np.full(3, y[0] - 2.0 * y[1] + y[2])
    else:
        a = np.zeros((n, n))
        rhs = np.zeros(n)
        i = np.arange(1, n - 1)
        a[i, i - 1], a[i, i], a[i, i + 1] = 1.0, 4.0, 1.0
        rhs[i] = 6.0 * (y[i + 1] - 2.0 * y[i] + y[i - 1])
        a[0, :3] = (1.0, -2.0, 1.0)
        a[-1, -3:] = (1.0, -2.0, 1.0)
        m = np.linalg.solve(a, rhs)
    dy = np.diff(y)
    return np.column_stack([y[:-1], dy - (2.0 * m[:-1] + m[1:]) / 6.0, 0.5 * m[:-1], (m[1:] - m[:-1]) / 6.0])


def pair_curve_from_table(table: pd.DataFrame, geom: MeshGeometry) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One tooth pair's stiffness over its engagement, as three cubic splines.

    Zones between the breakpoints, each with its own not-a-knot spline (C² inside,
    and no ringing across the jumps that load sharing puts at the zone ends):

    - 0, pair 0 in double contact: φ ∈ [0, ε−1), s from s_start;
    - 1, pair 0 in single contact: φ ∈ [ε−1, 1);
    - 2, pair 1 (entered a period earlier) until it leaves at s_end: φ ∈ [0, ε−1).

    All on the table's uniform grid (spacing p_b/n_phase). Returns the
    coefficients (3, n_cells_max, 4) — k = c0 + c1 f + c2 f² + c3 f³ with f the
    fraction of a cell, extrapolated over the part cell at a zone's ends — and
    each zone's LOA origin and number of cells.
    """
    k0 = table["k_pair0_N_per_m"].to_numpy(dtype=float)
    k1 = table["k_pair1_N_per_m"].to_numpy(dtype=float)
    n = len(table)
    m = int(np.count_nonzero(table["n_pairs"].to_numpy() >= 2))  # rows with phase < ε − 1
    ds = geom.base_pitch_m / n
    zones = [(k0[:m], geom.s_start_m), (k0[m:], geom.s_start_m + m * ds), (k1[:m], geom.s_start_m + geom.base_pitch_m)]
    coef = np.zeros((3, max(n, 2), 4))
    origins, cells = np.zeros(3), np.zeros(3)
    for z, (nodes, origin) in enumerate(zones):
        if nodes.size == 0:  # ε = 1 exactly: no double contact
            nodes = k0[:1]
        if nodes.size == 1:
            c = np.array([[nodes[0], 0.0, 0.0, 0.0]])
        else:
            c = not_a_knot_cells(nodes)
        coef[z, :c.shape[0]] = c
        origins[z], cells[z] = origin, c.shape[0]
    return np.ascontiguousarray(coef), origins, cells


def check_torque_balance(geom: MeshGeometry, params: DynamicsParams, rtol: float = 1e-6) -> None:
    """T_g must equal T_p·r_bg/r_bp (= T_p z_g/z_p): the model runs at constant mean speed.

    The rigid-body rotation is prescribed (docs/model.md §2), so unbalanced
    torques would not accelerate the drive: they would silently shift the mean
    mesh force to an inertia-weighted blend of T_p/r_bp and T_g/r_bg.
    """
    expected = params.torque_pinion_Nm * geom.base_radius_gear_m / geom.base_radius_pinion_m
    if abs(params.torque_gear_Nm - expected) > rtol * expected:
        raise ValueError(f"torque_gear_Nm={params.torque_gear_Nm}: steady running at constant speed needs "
                         f"T_g = T_p z_g/z_p = {expected:.6g} N m")


def pack(geom: MeshGeometry, params: DynamicsParams, solver: SolverSettings, table: pd.DataFrame,
         pair_curve: tuple | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Pack the dataclasses and the table once into the kernel's arrays.

    ``params.mesh_model == "per_pair"`` appends the per-pair slots (PP_*) and curve zones
    (:func:`.per_pair.pack_per_pair`); the first N_PARAMS slots mean the same in both models.
    ``pair_curve``: :func:`pair_curve_from_table` of this table and geometry, already built (read only), for a
    caller that packs many operating points of one table (its splines are most of the cost of a pack). With
    ``per_pair`` the pairs' own stiffness columns replace the table's where it has them
    (:func:`coatgear.stiffness.table.own_stiffness_table`); a ``pair_curve`` must then be built from that.
    """
    check_torque_balance(geom, params)
    if params.mesh_model == "per_pair":
        table = own_stiffness_table(table)  # the pairs' own stiffness: the kernel adds their separations
    k_mean = float(table["k_mesh_N_per_m"].mean())
    t_mesh = mesh_period_s(geom, params)
    n_phase = len(table)
    p = np.zeros(N_PARAMS)
    p[P_MP], p[P_MG] = params.mass_pinion_kg, params.mass_gear_kg
    p[P_IP], p[P_IG] = params.inertia_pinion_kg_m2, params.inertia_gear_kg_m2
    p[P_RBP], p[P_RBG], p[P_LOA] = geom.base_radius_pinion_m, geom.base_radius_gear_m, geom.loa_length_m
    p[P_KB], p[P_CB] = params.support_stiffness_N_per_m, params.support_damping_N_s_per_m
    p[P_MU] = params.friction_coefficient
    p[P_CM] = mesh_damping_N_s_per_m(k_mean, geom, params)
    p[P_B], p[P_EA] = params.backlash_half_m, params.ste_amplitude_m
    p[P_WE] = 2.0 * np.pi / t_mesh  # ω_e = z_p ω_p
    p[P_PHE] = params.ste_phase_rad
    p[P_TMESH] = t_mesh
    p[P_SSTART], p[P_SEND], p[P_SPITCH], p[P_PB] = geom.s_start_m, geom.s_end_m, geom.s_pitch_m, geom.base_pitch_m
    rbp, rbg = geom.base_radius_pinion_m, geom.base_radius_gear_m
    p[P_AT] = rbp * params.torque_pinion_Nm / params.inertia_pinion_kg_m2 + rbg * params.torque_gear_Nm / params.inertia_gear_kg_m2
    p[P_CT] = rbp**2 / params.inertia_pinion_kg_m2 + rbg**2 / params.inertia_gear_kg_m2
    p[P_DS] = geom.base_pitch_m / n_phase
    p[P_PHI0] = 0.0
    p[P_DMAX] = solver.max_abs_delta_m
    p[P_RTOL] = solver.rtol
    w_nominal = params.torque_pinion_Nm / rbp
    x_scale = max(w_nominal / k_mean, params.backlash_half_m, 1e-7)
    p[P_ATOL_X] = solver.rtol * x_scale
    p[P_ATOL_V] = solver.rtol * x_scale * p[P_WE]
    p[P_H0] = solver.first_step_s
    p[P_INV_MP], p[P_INV_MG] = 1.0 / p[P_MP], 1.0 / p[P_MG]
    p[P_INV_DS] = 1.0 / p[P_DS]
    p[P_RBP_IP], p[P_RBG_IG] = rbp / p[P_IP], rbg / p[P_IG]
    curve, origins, cells = pair_curve if pair_curve is not None else pair_curve_from_table(table, geom)
    p[P_ZORIGIN:P_ZORIGIN + 3], p[P_ZCELLS:P_ZCELLS + 3] = origins, cells
    if params.mesh_model == "per_pair":
        from .per_pair import pack_per_pair

        if not params.sine_ste:
            p[P_EA] = 0.0  # the excitation is the geometry's
        q, curve = pack_per_pair(p, curve, geom, params.modifications, n_phase)
        if params.lubricated:  # the friction block in the paper's layout after the per-pair slots
            block = _friction_block(q, geom, params)
            # of its first N_PARAMS slots the friction code reads P_LOA only (the rest from the per-pair slots):
            # no second copy of T_m, ω_e, … to go stale when orbits.with_mesh_frequency edits p
            block[:N_PARAMS] = 0.0
            block[P_LOA] = q[P_LOA]
            q = np.concatenate([q, block])
        return q, curve
    if params.lubricated:
        return _friction_block(p, geom, params), curve
    return p, curve


def _friction_block(p: np.ndarray, geom: MeshGeometry, params: DynamicsParams) -> np.ndarray:
    """p[:N_PARAMS] followed by the lubricated model's slots P_FR_* (N_PARAMS_FRICTION values)."""
    q = np.zeros(N_PARAMS_FRICTION)
    q[:N_PARAMS] = p[:N_PARAMS]
    q[P_FR_OMEGA_P] = params.speed_pinion_rad_per_s
    q[P_FR_OMEGA_G] = params.speed_pinion_rad_per_s * geom.base_radius_pinion_m / geom.base_radius_gear_m
    q[P_FR_INV_B] = 1.0 / geom.spec.face_width_m
    q[P_FR_C:] = fric.pack(params.friction, params.contact_modulus_Pa)
    return q
