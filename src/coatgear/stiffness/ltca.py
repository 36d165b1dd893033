"""Loaded tooth contact analysis (LTCA) on the built-in compliances: load sharing with gaps.

At every mesh phase φ of the built-in table the tooth pairs that can touch are pair −1
(one base pitch before pair 0: it reaches contact early only on a rounded or chamfered gear
tip), pair 0 (entered at s_start) and pair 1 (one base pitch later).  Pair j has an unloaded
separation e_j ≥ 0 from the flank modifications and tip edges
(:func:`coatgear.tooth_modifications.pair_separation`, inf where it cannot touch) and a
load-dependent secant compliance c_j(F) = δ_j(F)/F from the built-in model: bending, shear,
axial and fillet foundation of both teeth (load free) plus the contact approach of both
bodies (:mod:`.coating`, layered Hertz/Weber, load dependent).  The gears approach each
other rigidly by δ (the loaded static transmission error along the LOA); then

    F_j ≥ 0,   g_j = δ − e_j − δ_j(F_j) ≤ 0,   F_j g_j = 0,   Σ_j F_j = W = T_p / r_bp

(a linear complementarity problem for constant c_j; Conry & Seireg 1971 for gears, here in
the 1-D form of one contact line per pair, e.g. Velex & Maatar 1996, Chaari et al. 2009).

Solution: for fixed compliances the load split is a water filling, exact and vectorised
over phases: sort the pairs by gap, take the first m, δ_m = (W + Σ e_i/c_i)/Σ 1/c_i, and the
active set is the largest m with e_(m) < δ_m.  The compliances are then updated at the new
loads, as the built-in model does (a contraction: the contact term grows like −ln F, its
relative slope is ≈ 0.1).  Iterated until the loads change by at most ``load_share_rtol`` W.

For the sharp unmodified pair e_j = 0 on the theoretical path and inf elsewhere: the
iteration is the built-in model's (F_j = W c_k/(c_j + c_k)), so the secant per-pair
stiffness F_j/(δ − e_j) and the secant mesh stiffness W/(δ − TE₀) are today's k_pair and
k_mesh (to the iteration's tolerance; tested to 1e-9).  The tangent mesh stiffness
dW/dδ = Σ_active 1/c_t,j with c_t,j = dδ_j/dF (central difference of δ_j(F) = F c_j(F),
relative step 1e-5) is larger than the secant (the Hertz term is softening in F).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..geometry import MeshGeometry
from ..tooth_modifications import PairModifications, pair_separation, resolve_pair
from .builtin import (
    GEARS,
    BuiltinStiffnessSettings,
    _build_model,
    _load_free_compliances,
    _sum_load_free,
    coupling_compliance_m_per_N,
)
from .coating import (
    coated_half_width_m,
    layered_approach_compliance_m_per_N,
    layered_contact_m_per_N,
    yang_lin_compliance_m_per_N,
)
from .materials import Coating, Material
from .table import phase_grid, pair_positions_m

#: pair offsets (in base pitches from pair 0) that the LTCA considers at every phase
PAIR_OFFSETS = (-1, 0, 1)
#: the smallest load (fraction of W) at which a pair's compliance is evaluated (the Hertz term is log-singular at 0)
LOAD_FLOOR_FRACTION = 1e-9
TANGENT_STEP = 1e-5


def water_fill(gap_m: np.ndarray, compliance_m_per_N: np.ndarray, normal_force_N) -> tuple[np.ndarray, np.ndarray]:
    """Exact load split of linear springs with gaps: (approach δ per row, loads per pair).

    gap_m, compliance_m_per_N: (n, m); inf gaps never touch.  Solves F_j = max(δ − e_j, 0)/c_j,
    Σ_j F_j = W row by row (the pairs sorted by gap enter one by one while their gap is below the
    approach the pairs before them give).
    """
    gap = np.asarray(gap_m, dtype=float)
    c = np.asarray(compliance_m_per_N, dtype=float)
    W = np.broadcast_to(np.asarray(normal_force_N, dtype=float), gap.shape[:1])
    order = np.argsort(gap, axis=1, kind="stable")
    e = np.take_along_axis(gap, order, 1)
    k = np.take_along_axis(1.0 / c, order, 1)
    finite = np.isfinite(e)
    ke = np.where(finite, k * np.where(finite, e, 0.0), 0.0)
    ksum = np.cumsum(np.where(finite, k, 0.0), axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        delta_m = (W[:, None] + np.cumsum(ke, axis=1)) / ksum
    enters = finite & (e < delta_m)
    enters[:, 0] = finite[:, 0]
    n_active = np.sum(np.cumprod(enters, axis=1), axis=1)
    if np.any(n_active == 0):
        raise ValueError(f"LTCA: no pair can touch at row {int(np.flatnonzero(n_active == 0)[0])}")
    delta = np.take_along_axis(delta_m, (n_active - 1)[:, None], 1)[:, 0]
    F = np.maximum(delta[:, None] - gap, 0.0) / c
    F = np.where(np.isfinite(gap), F, 0.0)
    return delta, F


@dataclass(frozen=True, eq=False)
class LTCAResult:
    """Per phase (rows) and candidate pair (columns, offsets PAIR_OFFSETS).

    lte_m: loaded static transmission error (rigid approach along the LOA); te_unloaded_m: the
    unloaded geometric TE (the least separation); k_secant = W/(LTE − TE₀); k_tangent = dW/dLTE;
    load_N, load_share, gap_m, k_pair_secant (F_j/(δ − e_j), 0 where not loaded), s_m, region,
    half_width_m (Hertz half-width, nan where not loaded) and the curvature radii of the touching surfaces;
    body_deflection_m: the deflection of each pair from its neighbours' loads through the gear bodies (zero
    without ``body_coupling``): an idle pair stays open, lte − gap − body_deflection ≤ 0.
    """

    geom: MeshGeometry
    mesh_phase: np.ndarray
    normal_force_N: float
    s_m: np.ndarray
    gap_m: np.ndarray
    region: np.ndarray
    load_N: np.ndarray
    lte_m: np.ndarray
    te_unloaded_m: np.ndarray
    k_secant_N_per_m: np.ndarray
    k_tangent_N_per_m: np.ndarray
    k_pair_secant_N_per_m: np.ndarray
    half_width_m: np.ndarray
    curvature_pinion_m: np.ndarray
    curvature_gear_m: np.ndarray
    iterations: int
    body_deflection_m: np.ndarray | None = None  # Σ_k C_jk F_k: what the neighbours' loads move pair j (coupling)

    @property
    def load_share(self) -> np.ndarray:
        return self.load_N / self.normal_force_N

    def frame(self) -> pd.DataFrame:
        """The per-phase LTCA table (SI units; columns per pair named by offset m1, 0, 1)."""
        cols = {"mesh_phase": self.mesh_phase, "lte_m": self.lte_m, "te_unloaded_m": self.te_unloaded_m,
                "k_secant_N_per_m": self.k_secant_N_per_m, "k_tangent_N_per_m": self.k_tangent_N_per_m}
        for j, off in enumerate(PAIR_OFFSETS):
            tag = f"pair{'m1' if off < 0 else off}"
            cols[f"s_{tag}_m"] = self.s_m[:, j]
            cols[f"gap_{tag}_m"] = self.gap_m[:, j]
            cols[f"load_share_{tag}"] = self.load_share[:, j]
            cols[f"k_{tag}_secant_N_per_m"] = self.k_pair_secant_N_per_m[:, j]
        cols["n_loaded"] = (self.load_N > 0).sum(axis=1).astype(np.int8)
        return pd.DataFrame(cols)

    def summary(self) -> dict[str, float]:
        lte, ks = self.lte_m, self.k_secant_N_per_m
        return {"lte_mean_m": float(lte.mean()), "lte_peak_to_peak_m": float(np.ptp(lte)),
                "k_secant_mean_N_per_m": float(ks.mean()), "k_secant_peak_to_peak_N_per_m": float(np.ptp(ks)),
                "k_tangent_mean_N_per_m": float(self.k_tangent_N_per_m.mean()),
                "k_tangent_peak_to_peak_N_per_m": float(np.ptp(self.k_tangent_N_per_m)),
                "max_load_share": float(self.load_share.max()),
                "loaded_fraction_of_period": {str(o): float(np.mean(self.load_N[:, j] > 0)) for j, o in enumerate(PAIR_OFFSETS)}}


def coupled_fill(gap_m: np.ndarray, compliance_m_per_N: np.ndarray, coupling_m_per_N: np.ndarray,
                 normal_force_N) -> tuple[np.ndarray, np.ndarray]:
    """Exact load split of coupled linear springs with gaps: (approach δ per row, loads per pair).

    The pairs' deflections are δ_j = c_j F_j + Σ_k C_jk F_k (C: ``coupling_m_per_N``, (n, m, m),
    symmetric, zero diagonal: the body coupling of :func:`coatgear.stiffness.builtin.coupling_by_gear_m_per_N`).
    Solves F_j ≥ 0, δ − e_j − δ_j ≤ 0, F_j (δ − e_j − δ_j) = 0, Σ F_j = W row by row (a linear
    complementarity problem; its matrix is positive definite, so the solution is unique) by trying
    the active sets, smallest first: the first whose loads are non-negative and whose other pairs
    stay open is the solution.  Infinite gaps never touch.
    """
    gap = np.asarray(gap_m, dtype=float)
    c = np.asarray(compliance_m_per_N, dtype=float)
    C = np.asarray(coupling_m_per_N, dtype=float)
    n, m = gap.shape
    W = np.broadcast_to(np.asarray(normal_force_N, dtype=float), (n,))
    finite = np.isfinite(gap)
    delta, F = np.full(n, np.nan), np.zeros((n, m))
    found = np.zeros(n, dtype=bool)
    # first the active set of the uncoupled springs (the coupling is a few per cent: it is nearly always
    # the solution's), then every active set, smallest first, for the rows where it is not
    guess = water_fill(gap, c, W)[1] > 0
    trials = [(tuple(np.flatnonzero(p)), (guess == p).all(axis=1)) for p in np.unique(guess, axis=0)]
    subsets = [tuple(j for j in range(m) if mask >> j & 1) for mask in range(1, 2**m)]
    trials += [(idx, np.ones(n, dtype=bool)) for idx in sorted(subsets, key=len)]
    for idx, candidate in trials:
        rows = np.flatnonzero(candidate & ~found & finite[:, list(idx)].all(axis=1))
        if rows.size == 0:
            continue
        k = len(idx)
        A = C[rows][:, idx][:, :, idx] + np.einsum("rj,jl->rjl", c[rows][:, idx], np.eye(k))
        M = np.zeros((rows.size, k + 1, k + 1))
        M[:, :k, :k], M[:, :k, k], M[:, k, :k] = A, -1.0, 1.0
        rhs = np.zeros((rows.size, k + 1))
        rhs[:, :k], rhs[:, k] = -gap[rows][:, idx], W[rows]
        sol = np.linalg.solve(M, rhs[..., None])[..., 0]
        F_A, d = sol[:, :k], sol[:, k]
        ok = np.all(F_A >= -1e-12 * W[rows, None], axis=1)
        for j in set(range(m)) - set(idx):
            opening = d - gap[rows, j] - np.einsum("rk,rk->r", C[rows][:, j, idx], F_A)
            ok &= ~finite[rows, j] | (opening <= 1e-12 * np.abs(d))
        take = rows[ok]
        delta[take] = d[ok]
        F[np.ix_(take, idx)] = np.maximum(F_A[ok], 0.0)
        found[take] = True
    if not found.all():
        raise ValueError(f"LTCA: no load split found at row {int(np.flatnonzero(~found)[0])}")
    return delta, F


def solve_ltca(gap_m, compliance, normal_force_N: float, rtol: float = 1e-12, max_iter: int = 100, initial_load_N=None,
               coupling_m_per_N=None):
    """Load sharing of pairs with gaps and load-dependent compliances: (δ, F, iterations).

    compliance(F) → secant compliance c(F) (m/N), same shape as F (n, m), evaluated at loads
    floored at LOAD_FLOOR_FRACTION·W.  Iterates the exact water filling of :func:`water_fill`
    (or, with a body coupling matrix (n, m, m), of :func:`coupled_fill`) on the compliances at the
    last loads (a fixed point) until max |ΔF| ≤ rtol·W; ValueError if ``max_iter`` iterations do
    not get there.
    """
    gap = np.asarray(gap_m, dtype=float)
    W = float(normal_force_N)
    floor = LOAD_FLOOR_FRACTION * W
    if initial_load_N is None:
        # start from an even split among the pairs on their gap-free position, as the built-in model does
        touch = np.isfinite(gap) & (gap <= np.min(gap, axis=1, keepdims=True))
        initial_load_N = W * touch / touch.sum(axis=1, keepdims=True)
    F = np.asarray(initial_load_N, dtype=float)
    for it in range(1, max_iter + 1):
        c = compliance(np.maximum(F, floor))
        if coupling_m_per_N is None:
            delta, F_new = water_fill(gap, c, W)
        else:
            delta, F_new = coupled_fill(gap, c, coupling_m_per_N, W)
        change = np.max(np.abs(F_new - F)) / W
        F = F_new
        if change <= rtol:
            return delta, F, it
    # measured: at most 11 iterations for 1–600 N·m, reliefs 0–40 µm, roundings 0–0.3 mm, 105–420 GPa
    raise ValueError(f"LTCA: the load split did not converge in {max_iter} iterations "
                     f"(last change {change:.3g} W, tolerance {rtol:.3g} W)")


class _PairCompliance:
    """c_j(F) of the candidate pairs that can touch (``mask``): load-free part fixed, contact term at load F.

    The terms are the built-in model's (:mod:`.builtin`): the beams of both teeth at the
    position on the theoretical path (``s_eval_m``), the contact at the curvature radii of the
    touching surfaces (involutes, or a tip rounding's radius).  Entries outside the mask (no
    contact possible: infinite gap) get compliance 1 and are never loaded.
    """

    def __init__(self, model, sep_list, mask):
        self.model, self.mask = model, mask
        pick = lambda name: np.stack([getattr(sp, name) for sp in sep_list], 1)[mask]
        self.free = _load_free_compliances(model, pick("s_eval_m"))
        self.c_free = _sum_load_free(self.free)
        self.R_p, self.R_g = pick("curvature_pinion_m"), pick("curvature_gear_m")
        self.coupling = None
        if model.settings.coupled_body:  # (n, m, m) between the pairs that can touch, zero elsewhere
            s_eval = np.stack([sp.s_eval_m for sp in sep_list], 1)
            n, m = mask.shape
            self.coupling = np.zeros((n, m, m))
            for i in range(m):
                for j in range(i + 1, m):  # C is symmetric (Maxwell–Betti): one evaluation per pair of pairs
                    both = mask[:, i] & mask[:, j]
                    if both.any():
                        C_ij = coupling_compliance_m_per_N(model, s_eval[both, i], s_eval[both, j],
                                                           PAIR_OFFSETS[i] - PAIR_OFFSETS[j])
                        self.coupling[both, i, j] = self.coupling[both, j, i] = C_ij

    def contact(self, F_flat, with_half_width: bool = False):
        m = self.model
        L = m.geom.spec.face_width_m
        bp, bg = m.bodies
        if m.settings.contact_model == "layered":
            depth_p, depth_g = (self.free[g]["cg"].depth_to_centreline_m for g in GEARS)
            c_p, c_g, a = layered_contact_m_per_N(F_flat, L, self.R_p, self.R_g, bp, bg, depth_p, depth_g)
            return (c_p + c_g, a) if with_half_width else c_p + c_g
        a, Ep, Eg = coated_half_width_m(F_flat, L, self.R_p, self.R_g, bp, bg)
        out = 0.0
        for name, body, Eeff in zip(GEARS, m.bodies, (Ep, Eg)):
            if m.settings.contact_model == "hertz_field":
                out = out + layered_approach_compliance_m_per_N(a, self.free[name]["cg"].depth_to_centreline_m, L, *body)
            else:
                out = out + yang_lin_compliance_m_per_N(L, Eeff)
        return (out, a) if with_half_width else out

    def _full(self, values):
        out = np.ones(self.mask.shape)
        out[self.mask] = values
        return out

    def __call__(self, F):
        F_m = np.asarray(F, dtype=float)[self.mask]
        return self._full(self.c_free + self.contact(F_m))

    def half_width(self, F):
        """Contact half-width a (m) at loads F."""
        return self._full(self.contact(np.asarray(F, dtype=float)[self.mask], True)[1])

    def tangent(self, F):
        """dδ_j/dF at F (central difference of δ(F) = F c(F))."""
        F_m = np.asarray(F, dtype=float)[self.mask]
        hi, lo = F_m * (1 + TANGENT_STEP), F_m * (1 - TANGENT_STEP)
        d_hi = hi * (self.c_free + self.contact(hi))
        d_lo = lo * (self.c_free + self.contact(lo))
        return self._full((d_hi - d_lo) / (hi - lo))


def _coupled_tangent(c_tangent: np.ndarray, coupling: np.ndarray, loaded: np.ndarray) -> np.ndarray:
    """dW/dδ of coupled pairs: 1ᵀ (diag(c_t) + C)_AA⁻¹ 1 over each row's loaded pairs A."""
    n, m = loaded.shape
    out = np.empty(n)
    for pattern in np.unique(loaded, axis=0):
        rows = np.flatnonzero((loaded == pattern).all(axis=1))
        idx = np.flatnonzero(pattern)
        A = coupling[rows][:, idx][:, :, idx] + np.einsum("rj,jl->rjl", c_tangent[rows][:, idx], np.eye(idx.size))
        out[rows] = np.linalg.solve(A, np.ones((rows.size, idx.size, 1)))[..., 0].sum(axis=1)
    return out


def builtin_ltca(
    geom: MeshGeometry,
    substrate: Material,
    coating: Coating | None,
    torque_pinion_Nm: float,
    modifications: PairModifications = PairModifications(),
    settings: BuiltinStiffnessSettings = BuiltinStiffnessSettings(),
    n_phase: int | None = None,
) -> LTCAResult:
    """Loaded tooth contact analysis of the built-in model on the table's phase grid (docs/modifications.md §3)."""
    model = _build_model(geom, substrate, coating, torque_pinion_Nm, settings)
    flanks = resolve_pair(geom, modifications)
    phase = phase_grid(settings.n_phase if n_phase is None else n_phase)
    s0, _ = pair_positions_m(geom, phase)
    seps = [pair_separation(geom, flanks, s0 + off * geom.base_pitch_m) for off in PAIR_OFFSETS]
    gap = np.stack([sp.gap_m for sp in seps], 1)
    reachable = np.isfinite(gap)
    comp = _PairCompliance(model, seps, reachable)
    W = model.normal_force_N
    delta, F, iters = solve_ltca(gap, comp, W, settings.load_share_rtol, settings.max_load_share_iter,
                                 coupling_m_per_N=comp.coupling)
    loaded = F > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        k_pair = np.where(loaded, F / (delta[:, None] - gap), 0.0)
    c_t = comp.tangent(np.maximum(F, LOAD_FLOOR_FRACTION * W))
    if comp.coupling is None:
        k_tan = np.sum(np.where(loaded, 1.0 / c_t, 0.0), axis=1)
    else:  # dW/dδ = 1ᵀ (C_t,AA)⁻¹ 1 over the loaded pairs A
        k_tan = _coupled_tangent(c_t, comp.coupling, loaded)
    te0 = np.min(np.where(reachable, gap, np.inf), axis=1)
    a = np.where(loaded, comp.half_width(np.maximum(F, LOAD_FLOOR_FRACTION * W)), np.nan)
    stack = lambda name: np.stack([getattr(sp, name) for sp in seps], 1)
    body = np.zeros_like(F) if comp.coupling is None else np.einsum("njk,nk->nj", comp.coupling, F)
    return LTCAResult(geom, phase, W, stack("s_m"), gap, stack("region"), F, delta, te0, W / (delta - te0), k_tan, k_pair,
                      a, stack("curvature_pinion_m"), stack("curvature_gear_m"), iters, body)


__all__ = ["LTCAResult", "PAIR_OFFSETS", "builtin_ltca", "coupled_fill", "solve_ltca", "water_fill"]
