"""The gear body as an elastic ring: fillet-foundation compliance of a tooth and the coupling of its neighbours.

Model (the problem Sainsot, Velex & Duverger 2004, J. Mech. Des. 126:748, solve for one tooth, here
solved exactly and for any pair of teeth).  The body is the annulus r_int ≤ r ≤ r_f (bore to root
circle) in plane strain or plane stress, clamped on the bore (a rigid shaft, as in the FE model and
in the paper's ABAQUS model, whose bore surface is fixed).  A loaded tooth stands on its root chord,
the arc |θ − θ_j| ≤ θ_f of the root circle (S_f = 2 r_f θ_f), and passes to the body the stresses of
linear beam theory: a uniform normal stress from its radial force, a uniform shear stress from its
tangential force and a linear normal stress from its root moment.  The root of tooth i then moves
and turns; its work-conjugate displacements are the mean radial and tangential displacement of its
chord and the chord's rotation ψ = −(12/S_f³) ∫ ξ u_r dξ (the least-squares slope).

Solution: Michell's stress functions for the annulus (Michell 1899; Barber, *Elasticity*, 3rd ed.
2010, ch. 9, Tables 9.1 and 9.3 for the displacements), one Fourier harmonic n of the boundary
tractions at a time:

* n ≥ 2: φ = (A r^{n+2} + B r^{2−n} + C r^n + D r^{−n}) cos nθ, four constants from σ_rr and σ_rθ on
  r_f and u_r = u_θ = 0 on r_int;
* n = 1: r³, r⁻¹, the single-valued combination r ln r cos θ − ((κ+1)/(κ−1)) r θ sin θ (the net force
  the bore reacts) and a rigid translation;
* n = 0: Lamé's thick cylinder (ln r, r²) and the torsion term σ_rθ = D/r² with a rigid rotation.

The sine family follows from the cosine family by the rotation θ → θ − π/(2n).  The tractions of a
uniform and of a linear load on an arc have closed-form Fourier coefficients, and so have the
chord means of cos nθ and sin nθ, so each flexibility is a sum over n (terms fall like n⁻³; 4096
harmonics, converged to 1e-5).  Each term is normalised at the boundary where it is largest, so no
power of r_int/r_f overflows.

With the tooth's load F along the line of action at load angle β, crossing the tooth centreline
at u_f above the root circle, the root receives (radial, tangential, moment) = −F (sin β, cos β,
u_f cos β), and the deflection along the load line is the same projection of the root's motion.
For one tooth this is exactly Sainsot's form δ_f/F = cos²β/(E L) [L*(u_f/S_f)² + M*(u_f/S_f)
+ P*(1 + Q* tan²β)] with L*, M*, P*, Q* from the ring's self-flexibility
(:func:`ring_foundation_coefficients`); for two teeth at Δθ = 2π/z apart it is their coupling
(:func:`ring_flexibility` at Δθ; docs/stiffness.md §2.1).

Numbers only; reads and writes nothing.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: Fourier harmonics of the ring solution (the flexibilities change by < 1e-5 from 4096 to 8192; tested)
N_HARMONICS = 4096


def kolosov(poisson_ratio: float, plane: str) -> float:
    """Kolosov's constant κ: 3 − 4ν in plane strain, (3 − ν)/(1 + ν) in plane stress."""
    nu = float(poisson_ratio)
    return 3.0 - 4.0 * nu if plane == "strain" else (3.0 - nu) / (1.0 + nu)


def _harmonic_transfer(n: np.ndarray, rho_a: float, kap: float) -> np.ndarray:
    """2μ × root displacement per unit root traction, harmonics n ≥ 2, outer radius 1, bore rho_a clamped.

    For σ_rr = P cos nθ and σ_rθ = Q sin nθ on r = 1: 2μ u_r(1) = (α P + β Q) cos nθ and
    2μ u_θ(1) = (γ P + δ Q) sin nθ.  Returns (len(n), 4) = α, β, γ, δ.
    """
    n = n.astype(float)
    ra = rho_a
    zero = np.zeros_like(n)
    # columns: A r^{n+2}, B ρa^n r^{2−n}, C r^n, D ρa^{n+2} r^{−n} (each normalised where it is largest)
    ran, ran2, ran1, ranm1 = ra**n, ra ** (n + 2), ra ** (n + 1), ra ** (n - 1)
    rows = np.stack(
        [
            np.stack([-(n + 1) * (n - 2), -(n + 2) * (n - 1) * ran, -n * (n - 1), -n * (n + 1) * ran2], -1),
            np.stack([n * (n + 1), -n * (n - 1) * ran, n * (n - 1), -n * (n + 1) * ran2], -1),
            np.stack([(kap - n - 1) * ran1, (kap + n - 1) * ra + zero, -n * ranm1, n * ra], -1),
            np.stack([(kap + n + 1) * ran1, -(kap - n + 1) * ra + zero, n * ranm1, n * ra], -1),
        ],
        1,
    )
    out_r = np.stack([kap - n - 1, (kap + n - 1) * ran, -n, n * ran2], -1)
    out_t = np.stack([kap + n + 1, -(kap - n + 1) * ran, n, n * ran2], -1)
    rhs = np.zeros((len(n), 4, 2))
    rhs[:, 0, 0] = 1.0
    rhs[:, 1, 1] = 1.0
    sol = np.linalg.solve(rows, rhs)  # (n, 4, 2)
    return np.stack([np.einsum("nk,nk->n", out_r, sol[:, :, 0]), np.einsum("nk,nk->n", out_r, sol[:, :, 1]),
                     np.einsum("nk,nk->n", out_t, sol[:, :, 0]), np.einsum("nk,nk->n", out_t, sol[:, :, 1])], -1)


def _first_harmonic_transfer(rho_a: float, kap: float) -> np.ndarray:
    """As :func:`_harmonic_transfer` for n = 1 (net force reacted by the bore; rigid translation free)."""
    ra = rho_a
    c_e = -(kap + 1) / (kap - 1)  # r ln r cos θ + c_e r θ sin θ: the θ-terms of the displacement cancel

    def u_r(r):
        return 0.5 * ((kap - 1) * np.log(r) - 1) + c_e * 0.5 * (-1 + (kap + 1) * np.log(r))

    def u_t(r):
        return 0.5 * (-(kap - 1) * np.log(r) - 1) + c_e * 0.5 * (-1 - (kap + 1) * np.log(r))

    # columns: A r³ cos θ, D r⁻¹ cos θ, the log combination, translation (u_r = U cos θ, u_θ = −U sin θ)
    rows = np.array([[2.0, -2.0, 1.0 + 2.0 * c_e, 0.0],
                     [2.0, -2.0, 1.0, 0.0],
                     [(kap - 2) * ra**2, ra**-2, u_r(ra), 1.0],
                     [(kap + 2) * ra**2, ra**-2, u_t(ra), -1.0]])
    sol = np.linalg.solve(rows, np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0]]))
    out_r = np.array([kap - 2, 1.0, u_r(1.0), 1.0])
    out_t = np.array([kap + 2, 1.0, u_t(1.0), -1.0])
    return np.array([out_r @ sol[:, 0], out_r @ sol[:, 1], out_t @ sol[:, 0], out_t @ sol[:, 1]])


def _axisymmetric_transfer(rho_a: float, kap: float) -> tuple[float, float]:
    """n = 0: 2μ u_r(1) per unit uniform σ_rr (Lamé, bore clamped) and 2μ u_θ(1) per unit uniform σ_rθ."""
    ra = rho_a
    A, C = np.linalg.solve(np.array([[1.0, 2.0], [-1.0 / ra, (kap - 1) * ra]]), np.array([1.0, 0.0]))
    radial = -A + (kap - 1) * C  # σ_rr = A/r² + 2C, 2μ u_r = −A/r + (κ − 1) C r
    torsion = -1.0 + 1.0 / ra**2  # σ_rθ = D/r², 2μ u_θ = −D/r + 2μω r, u_θ(ρa) = 0, D = 1
    return float(radial), float(torsion)


@lru_cache(maxsize=64)
def _transfers(rho_a: float, kap: float, n_harmonics: int):
    n = np.arange(1, n_harmonics + 1)
    T = np.empty((n_harmonics, 4))
    T[0] = _first_harmonic_transfer(rho_a, kap)
    T[1:] = _harmonic_transfer(n[1:], rho_a, kap)
    T.setflags(write=False)
    return T, _axisymmetric_transfer(rho_a, kap)


def ring_flexibility(bore_to_root_ratio: float, root_half_angle_rad: float, delta_theta_rad: float,
                     poisson_ratio: float, plane: str = "strain", n_harmonics: int = N_HARMONICS) -> np.ndarray:
    """Dimensionless flexibility g (3 × 3) of the clamped ring between two tooth roots (:func:`_flexibility`).

    Rows: the response of the root at angle Δθ (mean radial displacement, mean tangential
    displacement, chord rotation); columns: unit loads on the root at 0 (radial force, tangential
    force, moment), per unit face width, with the root radius r_f = 1 and 2μ = 1.  In SI units the
    force–force entries are g/(2μL), the force–moment entries g/(2μL r_f) and the moment–moment entry
    g/(2μL r_f²).  Reciprocal: g(Δθ)ᵀ = g(−Δθ).
    """
    return _flexibility(float(bore_to_root_ratio), float(root_half_angle_rad), float(delta_theta_rad),
                        float(poisson_ratio), str(plane), int(n_harmonics)).copy()


@lru_cache(maxsize=256)
def _flexibility(bore_to_root_ratio: float, root_half_angle_rad: float, delta_theta_rad: float,
                 poisson_ratio: float, plane: str, n_harmonics: int) -> np.ndarray:
    """The sums of :func:`ring_flexibility`, cached per geometry (a table needs two, an LTCA twelve)."""
    rho_a, tf = float(bore_to_root_ratio), float(root_half_angle_rad)
    if not (0.0 < rho_a < 1.0):
        raise ValueError(f"bore/root radius ratio {rho_a!r}: must lie in (0, 1)")
    if not (0.0 < tf < np.pi / 2):
        raise ValueError(f"root half-angle {tf!r} rad: must lie in (0, π/2)")
    T, (a0, d0) = _transfers(rho_a, float(kolosov(poisson_ratio, plane)), int(n_harmonics))
    al, be, ga, de = T.T
    n = np.arange(1, len(al) + 1, dtype=float)
    S = 2.0 * tf
    box = 2.0 * np.sin(n * tf) / n  # ∫ cos n(θ − θ_j) over the chord
    lin = 2.0 * (np.sin(n * tf) / n**2 - tf * np.cos(n * tf) / n)  # ∫ (θ − θ_j) sin n(θ − θ_j)
    c, s = np.cos(n * delta_theta_rad), np.sin(n * delta_theta_rad)
    zero = np.zeros_like(n)
    # Fourier coefficients (p_c, p_s, q_c, q_s, p_0, q_0) of the unit loads on the root at θ = 0
    loads = (
        (box / (np.pi * S), zero, zero, zero, tf / (np.pi * S), 0.0),  # radial force
        (zero, zero, box / (np.pi * S), zero, 0.0, tf / (np.pi * S)),  # tangential force
        (zero, -12.0 / S**3 / np.pi * lin, zero, zero, 0.0, 0.0),  # moment: σ_rr = −12 M ξ/S³
    )
    g = np.empty((3, 3))
    for j, (pc, ps, qc, qs, p0, q0) in enumerate(loads):
        urc, urs = al * pc + be * qs, al * ps - be * qc
        utc, uts = -(ga * ps - de * qc), ga * pc + de * qs
        mean_r = (S * a0 * p0 + np.sum(box * (urc * c + urs * s))) / S
        mean_t = (S * d0 * q0 + np.sum(box * (utc * c + uts * s))) / S
        rotation = -(12.0 / S**3) * np.sum(lin * (-urc * s + urs * c))
        g[:, j] = mean_r, mean_t, rotation
    g.setflags(write=False)
    return g


def ring_foundation_coefficients(bore_to_root_ratio: float, root_half_angle_rad: float, poisson_ratio: float,
                                 plane: str = "strain") -> tuple[float, float, float, float]:
    """(L*, M*, P*, Q*) of Sainsot's form from the ring's self-flexibility, for use with the plane modulus E′.

    E′ = E/(1 − ν²) in plane strain and E in plane stress (the modulus the built-in model's
    foundation term divides by), so E′/(2μ) = 1/(1 − ν) or 1 + ν.
    """
    nu = float(poisson_ratio)
    scale = 1.0 / (1.0 - nu) if plane == "strain" else 1.0 + nu
    g = ring_flexibility(bore_to_root_ratio, root_half_angle_rad, 0.0, nu, plane)
    S = 2.0 * float(root_half_angle_rad)
    P = scale * g[1, 1]
    return (float(scale * g[2, 2] * S**2), float(scale * (g[1, 2] + g[2, 1]) * S), float(P),
            float(g[0, 0] / g[1, 1]))


__all__ = ["N_HARMONICS", "kolosov", "ring_flexibility", "ring_foundation_coefficients"]
