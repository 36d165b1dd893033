"""The linearised system: natural frequencies, damped modes and the FRF at a given mesh stiffness.

With constant mesh stiffness k_m, no backlash and no friction, the LOA and
torsional coordinates (y_p, y_g, u) decouple from the OLOA ones (x_p, x_g, which
only see the supports). M = diag(m_p, m_g, m_e), K = k_b diag(1, 1, 0) + k_m v vᵀ
with v = (1, −1, 1) from δ = y_p − y_g + u (Eq. 8). With damping
C = c_b diag(1, 1, 0) + c_m v vᵀ (supports, and the mesh damping of Eqs. 5–6) the
damped modes are the eigenvalues of the first-order system, and the response to
the static transmission error e(t) (Eq. 9) is the linear FRF.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import MeshGeometry
from .params import DynamicsParams, equivalent_torsional_mass_kg, mesh_damping_N_s_per_m


def linear_matrices(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Mass and stiffness matrices of (y_p, y_g, u)."""
    mass = np.diag([params.mass_pinion_kg, params.mass_gear_kg, equivalent_torsional_mass_kg(geom, params)])
    v = np.array([1.0, -1.0, 1.0])
    stiff = params.support_stiffness_N_per_m * np.diag([1.0, 1.0, 0.0]) + k_mesh_N_per_m * np.outer(v, v)
    return mass, stiff


def natural_frequencies_Hz(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float) -> np.ndarray:
    """Undamped natural frequencies of the LOA/torsional modes, ascending (Hz).

    Solved as the symmetric problem M^(-1/2) K M^(-1/2), so they are real and sorted.
    """
    mass, stiff = linear_matrices(geom, params, k_mesh_N_per_m)
    m_inv_sqrt = np.diag(1.0 / np.sqrt(np.diag(mass)))
    omega2 = np.linalg.eigvalsh(m_inv_sqrt @ stiff @ m_inv_sqrt)
    return np.sqrt(np.clip(omega2, 0.0, None)) / (2.0 * np.pi)


def damping_matrix(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float,
                   c_mesh_N_s_per_m: float | None = None) -> np.ndarray:
    """Damping matrix of (y_p, y_g, u): C = c_b diag(1, 1, 0) + c_m v vᵀ (Eq. 6 for c_m by default).

    The mesh damping acts on δ̇ = vᵀq̇ like the mesh stiffness on δ (Eq. 5, in contact);
    c_m defaults to Eq. (6) at ``k_mesh_N_per_m`` (the table mean in a run).
    """
    if c_mesh_N_s_per_m is None:
        c_mesh_N_s_per_m = mesh_damping_N_s_per_m(k_mesh_N_per_m, geom, params)
    v = np.array([1.0, -1.0, 1.0])
    return params.support_damping_N_s_per_m * np.diag([1.0, 1.0, 0.0]) + c_mesh_N_s_per_m * np.outer(v, v)


@dataclass(frozen=True)
class DampedMode:
    """One eigenvalue λ of the linearised first-order system (a complex pair counted once).

    ``frequency_Hz`` = Im λ / 2π (the damped frequency; 0 for a real, non-oscillatory
    λ), ``natural_frequency_Hz`` = |λ| / 2π, ``damping_ratio`` ζ = −Re λ / |λ|.
    """

    eigenvalue_per_s: complex
    frequency_Hz: float
    natural_frequency_Hz: float
    damping_ratio: float

    @property
    def oscillatory(self) -> bool:
        return self.frequency_Hz > 0.0

    def as_dict(self) -> dict:
        return {"eigenvalue_re_per_s": float(self.eigenvalue_per_s.real),
                "eigenvalue_im_per_s": float(self.eigenvalue_per_s.imag), "frequency_Hz": self.frequency_Hz,
                "natural_frequency_Hz": self.natural_frequency_Hz, "damping_ratio": self.damping_ratio}


def state_matrix(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float,
                 c_mesh_N_s_per_m: float | None = None) -> np.ndarray:
    """First-order system matrix A of z = (q, q̇), ż = A z: [[0, I], [−M⁻¹K, −M⁻¹C]]."""
    mass, stiff = linear_matrices(geom, params, k_mesh_N_per_m)
    damp = damping_matrix(geom, params, k_mesh_N_per_m, c_mesh_N_s_per_m)
    m_inv = np.diag(1.0 / np.diag(mass))
    n = mass.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv @ stiff, -m_inv @ damp]])


def damped_modes(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float,
                 c_mesh_N_s_per_m: float | None = None) -> list[DampedMode]:
    """Modes of the damped LOA/torsional system at constant mesh stiffness, in contact.

    Eigenvalues of :func:`state_matrix` (M q̈ + C q̇ + K q = 0, no backlash, no
    friction, mean stiffness); a complex-conjugate pair is reported once (Im λ > 0).
    Sorted: oscillatory modes by damped frequency, then the real (over-damped)
    eigenvalues from the slowest decay. With the paper's support damping
    (ζ_b ≈ 13.5 and 10.6 for the bare supports) only the mesh mode oscillates.
    The OLOA coordinates x_p, x_g see the supports only (k_b, c_b): over-damped too.
    """
    lam = np.linalg.eigvals(state_matrix(geom, params, k_mesh_N_per_m, c_mesh_N_s_per_m))
    scale = np.max(np.abs(lam))
    modes = []
    for value in lam:
        if value.imag < -1e-12 * scale:
            continue  # the conjugate of a pair already counted
        value = complex(value.real, value.imag if value.imag > 1e-12 * scale else 0.0)
        mag = abs(value)
        modes.append(DampedMode(value, value.imag / (2.0 * np.pi), mag / (2.0 * np.pi),
                                -value.real / mag if mag > 0 else 1.0))
    osc = sorted((m for m in modes if m.oscillatory), key=lambda m: m.frequency_Hz)
    real = sorted((m for m in modes if not m.oscillatory), key=lambda m: -m.eigenvalue_per_s.real)
    return osc + real


def dte_frf(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float, freqs_Hz,
            c_mesh_N_s_per_m: float | None = None, quantity: str = "dte") -> np.ndarray:
    """Linear frequency response to the static transmission error e = ê e^{iωt} (Eq. 9).

    With δ = vᵀq − e (Eq. 8) the mesh force W = k_m δ + c_m δ̇ (Eq. 5, in contact)
    forces the system through −vW, so (K − ω²M + iωC) q̂ = v (k_m + iω c_m) ê.
    ``quantity="dte"``: δ̂/ê (dimensionless); ``"force"``: Ŵ/ê = (k_m + iωc_m) δ̂/ê (N/m).
    A direct complex solve per frequency.
    """
    mass, stiff = linear_matrices(geom, params, k_mesh_N_per_m)
    if c_mesh_N_s_per_m is None:
        c_mesh_N_s_per_m = mesh_damping_N_s_per_m(k_mesh_N_per_m, geom, params)
    damp = damping_matrix(geom, params, k_mesh_N_per_m, c_mesh_N_s_per_m)
    v = np.array([1.0, -1.0, 1.0])
    out = []
    for f in np.atleast_1d(np.asarray(freqs_Hz, dtype=float)):
        w = 2.0 * np.pi * f
        mesh = k_mesh_N_per_m + 1j * w * c_mesh_N_s_per_m
        q = np.linalg.solve(stiff - w * w * mass + 1j * w * damp, v * mesh)
        delta = v @ q - 1.0
        out.append(delta if quantity == "dte" else mesh * delta)
    if quantity not in ("dte", "force"):
        raise ValueError(f"quantity={quantity!r}: use 'dte' or 'force'")
    return np.array(out)


def frf_peak(geom: MeshGeometry, params: DynamicsParams, k_mesh_N_per_m: float,
             c_mesh_N_s_per_m: float | None = None, quantity: str = "dte",
             f_min_Hz: float = 50.0, f_max_Hz: float = 50_000.0) -> tuple[float, float]:
    """Frequency (Hz) and magnitude of the largest peak of |:func:`dte_frf`| in [f_min, f_max].

    A log-spaced scan (4,000 points) brackets the peak; bounded Brent on |H| refines it
    to 1e-9 relative.
    """
    from scipy.optimize import minimize_scalar

    f = np.geomspace(f_min_Hz, f_max_Hz, 4000)
    mag = np.abs(dte_frf(geom, params, k_mesh_N_per_m, f, c_mesh_N_s_per_m, quantity))
    i = int(np.argmax(mag))
    lo, hi = f[max(i - 1, 0)], f[min(i + 1, f.size - 1)]
    res = minimize_scalar(lambda x: -abs(dte_frf(geom, params, k_mesh_N_per_m, [x], c_mesh_N_s_per_m,
                                                 quantity)[0]),
                          bounds=(lo, hi), method="bounded", options={"xatol": 1e-9 * f[i]})
    return float(res.x), float(-res.fun)
