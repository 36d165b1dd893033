"""FE check of the layered contact stresses: a layer bonded to a half-plane under a prescribed Hertz load.

An independent solution of the problem that :mod:`coatgear.stiffness.contact_stress` solves by Fourier
transform (Burmister; King & O'Sullivan 1987): plane strain, a layer (E_c, ν_c) of thickness t bonded
to a substrate (E_s, ν_s), loaded on z = 0 by the Hertz pressure p = p0 √(1 − x²/a²) and the sliding
traction q = μ p in +x (Johnson, *Contact Mechanics*, 1985, §4.3 and §7.2; sign conventions of
docs/stresses.md: x along the surface, z the depth, tension positive).

Method (why each choice, briefly):

* **Mesh** (gmsh, through :mod:`.mesh`'s quiet session): a rectangle |x| ≤ W, 0 ≤ z ≤ D (W = D = 480a by
  default) with the interface z = t as a mesh line, so every triangle lies in one material and the
  stress is evaluated on each side in its own material.  gmsh rather than skfem's uniform refinement:
  its background size fields grade the mesh from a fraction of min(a, t) in a box around the contact
  (:func:`mesh_layered_halfplane`), and from 10⁻⁴ of that at the contact edges x = ±a (where p has its
  square-root edge), linearly (growth 0.25) to W/6 at the far boundary; uniform refinement could not
  reach these sizes at all.  Nodes sit at x = ±a, so no element straddles the load's edge.
  The mesh is made in units of a and scaled afterwards (gmsh's absolute tolerances).
* **Elements**: P2 triangles (scikit-fem), plane strain, per-material Lamé constants (:mod:`.assemble`).
* **Load**: the surface tractions (q, p) integrated on the boundary facets (:func:`.assemble.facet_traction_operator`,
  4-point Gauss on each facet, facets cut at x = ±a).
* **Far boundary**: the bottom and the sides are given the displacement of Flamant's point force
  (P, Q) = (π a p0/2, μ π a p0/2) on a homogeneous substrate half-plane (Johnson 1985 §2.2, derived in
  :func:`flamant_displacement`).  A clamped bottom would leave an error of the order of the Flamant
  displacement itself: a stress error falling only like 1/W (E_c/E_s = 3, t/a = 2: the surface tension
  0.073 p0 at W = 60a and 0.055 p0 at 240a against the analytic 0.048 p0).  With the Flamant field the
  truncation error is that of the neglected far-field terms, the load's quadrupole (a/W)² and the layer's
  correction (∝ t/r² in stress; Burmister's layer acts as a stiffened surface): there 0.0458 p0 at 60a,
  0.04766 p0 at 480a (:data:`DOMAIN_A`, :func:`truncation_check`, docs/stresses.md).
* **Stress recovery**: the P2 displacement has a piecewise-linear gradient, so the stress of each
  triangle is the linear interpolant of its values at its three vertices (evaluated exactly there).  A
  peak is taken over mesh vertices, each vertex's stress averaged over the triangles of *one* material
  that share it (simple nodal averaging): on the interface z = t the layer side and the substrate side
  are averaged separately.  von Mises, |τ_xz| and τ_max are convex in the stress and σ_x is linear, so
  on each triangle their maximum lies at a vertex: the vertex search finds the peak of the recovered
  field, not of a sample of it.

Numbers, not files: this module reads and writes nothing (physics floor).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..contact_stress import derived_stresses, interface_stresses
from ..contact_stress import peak_von_mises, surface_tensile_max
from .assemble import ElasticBody, facet_traction_operator, lame_parameters
from .mesh import LAYER, SUBSTRATE, TriMesh, _extract, _set_mesh_options, quiet_gmsh
from .settings import FEModelError

__all__ = ["flamant_displacement", "mesh_layered_halfplane", "solve_layered_halfplane", "LayeredFESolution",
           "fe_peaks", "analytic_peaks", "compare_layered", "truncation_check", "PEAK_QUANTITIES"]

#: the three compared quantities (issue #20): peak |τ_xz| at z = t, peak von Mises in the layer, peak
#: surface σ_x (tension)
PEAK_QUANTITIES = ("interface_shear", "layer_von_mises", "surface_tension")


# --------------------------------------------------------------------------- far field


def flamant_displacement(x_m, z_m, P_N_per_m, Q_N_per_m, E_Pa, nu):
    """Plane-strain displacement (u_x, u_z) of a half-plane z ≥ 0 under a surface point force at the origin.

    P pushes into the body (+z), Q acts in +x.  Stress (Flamant; Johnson 1985 Eqs. 2.15–2.16):
    σ_r = −(2/(π r))(P cos θ + Q sin θ), σ_θ = τ_rθ = 0, θ measured from the z axis towards +x.
    Integrating the strains (ε_r = σ_r/E′, ε_θ = −ν′σ_r/E′, γ_rθ = 0 with E′ = E/(1−ν²), ν′ = ν/(1−ν)),
    with A = 2P/(πE′), B = 2Q/(πE′):

        u_r = −A cos θ ln r + (1−ν′)(A/2)(cos θ − θ sin θ) − B sin θ ln r + (1−ν′)(B/2)(sin θ + θ cos θ)
        u_θ =  A sin θ ln r + ν′A sin θ − (1−ν′)(A/2) θ cos θ − B cos θ ln r − ν′B cos θ − (1−ν′)(B/2) θ sin θ

    up to a rigid motion (r in metres: ln r's constant is a translation).  On the surface this gives
    u_z = −(2(1−ν²)P/(πE)) ln|x| + C (Johnson Eq. 2.19b).  Tested against the Cartesian Flamant stresses
    by differentiating.
    """
    x = np.asarray(x_m, dtype=float)
    z = np.asarray(z_m, dtype=float)
    r = np.hypot(x, z)
    th = np.arctan2(x, z)
    Ep, nup = E_Pa / (1 - nu**2), nu / (1 - nu)
    A, B = 2 * P_N_per_m / (np.pi * Ep), 2 * Q_N_per_m / (np.pi * Ep)
    c, s, lr = np.cos(th), np.sin(th), np.log(r)
    ur = (-A * c * lr + (1 - nup) * 0.5 * A * (c - th * s)
          - B * s * lr + (1 - nup) * 0.5 * B * (s + th * c))
    ut = (A * s * lr + nup * A * s - (1 - nup) * 0.5 * A * th * c
          - B * c * lr - nup * B * c - (1 - nup) * 0.5 * B * th * s)
    # e_r = (sin θ, cos θ), e_θ = (cos θ, −sin θ) in (x, z)
    return ur * s + ut * c, ur * c - ut * s


# --------------------------------------------------------------------------- mesh

#: half-width and depth of the domain (units of a).  With the Flamant far field the truncation error falls
#: like ≈ W^-1.8: the most sensitive peak (the surface tension of E_c/E_s = 3, t/a = 2, at x ≈ −5a) moves
#: by 1.4e-3, 3.9e-4, 1.1e-4 p0 from W = 60a to 120a, 240a, 480a (:func:`truncation_check`,
#: docs/stresses.md); the graded mesh makes the size nearly free (the same cost within 10 %)
DOMAIN_A = 480.0
#: contact-box size over contact-edge size
EDGE_RATIO = 1.0e4
#: half-width of the contact box (units of a): the surface and interface peaks are searched on |x| ≤ 3a
X_BOX = 3.25
#: half-width (units of a) of the surface window of the surface-tension peak, and of the zone meshed at 2h
#: along the surface for it: a stiff, thick layer's largest tension lies outside the pipeline's ±3a
#: (E_c/E_s = 3, t/a = 2: at x ≈ −5.1a; docs/stresses.md)
SURFACE_WINDOW_A = 6.0
X_SURFACE = SURFACE_WINDOW_A + 0.5


def _sizes(t_over_a, size_scale, edge_ratio):
    """Element sizes in units of a: the contact box and the contact edges."""
    base = 1.0 / 20.0 if t_over_a is None else min(1.0 / 20.0, t_over_a / 4.0)
    h_c = base * size_scale
    return h_c, h_c / edge_ratio


def mesh_layered_halfplane(t_over_a: float | None, size_scale: float = 1.0, width_a: float = DOMAIN_A,
                           depth_a: float = DOMAIN_A, growth: float = 0.25, edge_ratio: float = EDGE_RATIO) -> TriMesh:
    """gmsh mesh of |x| ≤ W, 0 ≤ z ≤ D in units of a (x = ξ, z = ζ), layer 0 ≤ z ≤ t (None: homogeneous).

    Sizes (units of a) at ``size_scale`` = 1: h = min(1/20, (t/a)/4) in the box |x| ≤ 3.25, z ≤ t/a + 1.2;
    2h in |x| ≤ 6.5, z ≤ t/a + 1 (the surface window); h/``edge_ratio`` (h/10⁴) within 2h/``edge_ratio``
    of the contact edges (±1, 0), where p has its square-root edge and σ_x its cusp (the surface tension
    of a homogeneous body converges like √h there: 9 % low at h/10, 1 % at h/10³, 0.3 % at h/10⁴);
    in the layer strip outside these boxes (t/a)/2, growing along it up to 10 t/a (the stress there is
    small and smooth); every size growing linearly with the distance (``growth``) up to W/6.
    ``size_scale`` = ½ is the 2× refinement.
    """
    lam = None if t_over_a is None else float(t_over_a)
    if lam is not None and not (lam > 0 and np.isfinite(lam)):
        raise FEModelError(f"layer thickness over half-width must be positive, got {t_over_a!r}")
    W, D = float(width_a), float(depth_a)
    h_c, h_e = _sizes(lam, size_scale, edge_ratio)
    h_far = W / 6.0
    z_box = (0.0 if lam is None else lam) + 1.2
    try:
        with quiet_gmsh("layered_halfplane") as gmsh:
            geo = gmsh.model.geo
            top_x = [-W, -1.0, 1.0, W]
            top = [geo.addPoint(x, 0.0, 0.0) for x in top_x]
            edge_pts = top[1:3]
            top_lines = [geo.addLine(p, q) for p, q in zip(top[:-1], top[1:])]
            bl, br = geo.addPoint(-W, D, 0.0), geo.addPoint(W, D, 0.0)
            bottom = geo.addLine(br, bl)
            surfaces = {}
            if lam is None:
                right, left = geo.addLine(top[-1], br), geo.addLine(bl, top[0])
                loop = geo.addCurveLoop(top_lines + [right, bottom, left])
                surfaces[geo.addPlaneSurface([loop])] = SUBSTRATE
                interface = []
            else:
                il, ir = geo.addPoint(-W, lam, 0.0), geo.addPoint(W, lam, 0.0)
                interface = [geo.addLine(ir, il)]
                r_lay, l_lay = geo.addLine(top[-1], ir), geo.addLine(il, top[0])
                r_sub, l_sub = geo.addLine(ir, br), geo.addLine(bl, il)
                surfaces[geo.addPlaneSurface([geo.addCurveLoop(top_lines + [r_lay, interface[0], l_lay])])] = LAYER
                surfaces[geo.addPlaneSurface([geo.addCurveLoop([-interface[0], r_sub, bottom, l_sub])])] = SUBSTRATE
            geo.synchronize()
            f = gmsh.model.mesh.field
            box = f.add("Box")
            for k, v in (("VIn", h_c), ("VOut", h_far), ("XMin", -X_BOX), ("XMax", X_BOX), ("YMin", -1.0),
                         ("YMax", z_box), ("ZMin", -1.0), ("ZMax", 1.0), ("Thickness", (h_far - h_c) / growth)):
                f.setNumber(box, k, v)
            # the surface out to the wider surface window (a stiff, thick layer's tension lies beyond 3a)
            box2 = f.add("Box")
            for k, v in (("VIn", 2 * h_c), ("VOut", h_far), ("XMin", -X_SURFACE), ("XMax", X_SURFACE),
                         ("YMin", -1.0), ("YMax", z_box - 0.2), ("ZMin", -1.0), ("ZMax", 1.0),
                         ("Thickness", (h_far - 2 * h_c) / growth)):
                f.setNumber(box2, k, v)
            fields = [box, box2]
            d = f.add("Distance")
            f.setNumbers(d, "PointsList", edge_pts)
            th = f.add("Threshold")
            for k, v in (("InField", d), ("SizeMin", h_e), ("SizeMax", h_far), ("DistMin", 2 * h_e),
                         ("DistMax", 2 * h_e + (h_far - h_e) / growth)):
                f.setNumber(th, k, v)
            fields.append(th)
            if interface:
                # the strip outside the boxes: ~t/2 next to them, then longer along x (up to 10 t: the stress
                # there is small and smooth, but a strip of needle triangles would misrepresent its membrane
                # stiffness), and growing with the depth below it like the other fields
                h_l = 0.5 * lam * size_scale
                cap = max(10.0 * lam * size_scale, h_l)
                me = f.add("MathEval")
                f.setString(me, "F", f"Min(Max({h_l!r} + {growth!r}*(Fabs(x) - {X_SURFACE!r}), {h_l!r}), {cap!r})"
                                     f" + {growth!r}*Max(y - {lam!r}, 0)")
                fields.append(me)
            fmin = f.add("Min")
            f.setNumbers(fmin, "FieldsList", fields)
            f.setAsBackgroundMesh(fmin)
            _set_mesh_options(gmsh, h_far)
            gmsh.model.mesh.generate(2)
            return _extract(gmsh, surfaces)
    except FEModelError:
        raise
    except Exception as exc:  # gmsh raises plain Exception
        raise FEModelError(f"gmsh could not mesh the layered half-plane (t/a = {t_over_a!r}): {exc}") from None


# --------------------------------------------------------------------------- solve


@dataclass(eq=False)
class LayeredFESolution:
    """FE stresses of one load case: per-triangle vertex stresses and what the peak search needs.

    ``vertex_stress`` (3, n_tri, 3): σ_x, σ_z, τ_xz (Pa) at each triangle's three vertices (``mesh_t``
    order); ``material`` (n_tri,); ``nodes_m`` (2, n_nodes) in (x, z).
    """

    nodes_m: np.ndarray
    mesh_t: np.ndarray
    material: np.ndarray
    vertex_stress: np.ndarray
    nu: dict
    a_m: float
    t_m: float | None
    n_dofs: int
    wall_s: float
    cpu_s: float

    def nodal(self, materials):
        """Vertex stresses (σ_x, σ_z, τ_xz) averaged over the triangles of ``materials`` at each vertex;
        returns (values (3, n_nodes), count (n_nodes,)) — count 0 where no such triangle touches the vertex."""
        sel = np.isin(self.material, list(materials))
        tri = self.mesh_t[:, sel]
        n = self.nodes_m.shape[1]
        acc = np.zeros((3, n))
        cnt = np.zeros(n)
        for j in range(3):
            np.add.at(cnt, tri[j], 1.0)
            for c in range(3):
                np.add.at(acc[c], tri[j], self.vertex_stress[c, sel, j])
        with np.errstate(invalid="ignore", divide="ignore"):
            return acc / cnt, cnt


def solve_layered_halfplane(a_m: float, p0_Pa: float, mu: float, E_s_Pa: float, nu_s: float,
                            E_c_Pa: float | None = None, nu_c: float | None = None, t_m: float | None = None,
                            size_scale: float = 1.0, width_a: float = DOMAIN_A, depth_a: float = DOMAIN_A,
                            far_field: str = "flamant", edge_ratio: float = EDGE_RATIO) -> LayeredFESolution:
    """P2 plane-strain FE solution of the coated (``t_m`` None: homogeneous) half-plane under the Hertz load.

    ``far_field``: "flamant" (the bottom and sides take Flamant's displacement, module docstring) or
    "clamped" (u = 0 there; only to show what the far field does).
    """
    import scipy.sparse as sp
    from skfem import Basis, ElementTriP2, ElementVector, MeshTri, asm
    from skfem.models.elasticity import linear_elasticity

    if not (np.isfinite(a_m) and a_m > 0):
        raise FEModelError(f"contact half-width must be positive, got {a_m!r}")
    if far_field not in ("flamant", "clamped"):
        raise ValueError(f"far_field must be 'flamant' or 'clamped', got {far_field!r}")
    w0, c0 = time.perf_counter(), time.process_time()
    lam = None if t_m is None else float(t_m / a_m)
    tm = mesh_layered_halfplane(lam, size_scale, width_a, depth_a, edge_ratio=edge_ratio)
    nodes = np.ascontiguousarray(tm.nodes_m.T) * a_m
    mesh = MeshTri(nodes, np.ascontiguousarray(tm.triangles.T))
    elem = ElementVector(ElementTriP2())
    basis = Basis(mesh, elem, intorder=2)  # exact for the P2 stiffness on straight triangles
    mats = {SUBSTRATE: (E_s_Pa, nu_s)}
    if lam is not None:
        mats[LAYER] = (E_c_Pa, nu_c)
    K = None
    for mat_id, (E, nu) in mats.items():
        lame, shear = lame_parameters(E, nu, "strain")
        sub = Basis(mesh, elem, intorder=2, elements=np.flatnonzero(tm.material == mat_id))
        Ki = asm(linear_elasticity(lame, shear), sub)
        K = Ki if K is None else K + Ki
    # surface load: traction (q, p) on the facets of z = 0 under the contact (the operator needs only the
    # mesh and basis of an ElasticBody)
    body = ElasticBody(mesh, basis, np.arange(K.shape[0]), None, int(K.shape[0]), int(tm.n_elements))
    bf = mesh.boundary_facets()
    fp = mesh.p[:, mesh.facets[:, bf]]
    on_load = (np.abs(fp[1]).max(axis=0) < 1e-9 * a_m) & (np.abs(fp[0]).max(axis=0) <= a_m * (1 + 1e-9))

    def traction(pts):
        p = p0_Pa * np.sqrt(np.clip(1.0 - (pts[:, 0] / a_m) ** 2, 0.0, None))
        return np.stack([mu * p, p], axis=1)[None]

    F = np.asarray(facet_traction_operator(body, bf[on_load], traction).toarray()[0])
    # far boundary: bottom and sides
    W, D = width_a * a_m, depth_a * a_m
    far = basis.get_dofs(lambda x: (np.abs(x[0]) > W * (1 - 1e-9)) | (x[1] > D * (1 - 1e-9))).all()
    comp = np.zeros(K.shape[0], dtype=int)
    comp[basis.nodal_dofs[1]] = 1
    comp[basis.facet_dofs[1]] = 1
    u = np.zeros(K.shape[0])
    if far_field == "flamant":
        P = 0.5 * np.pi * a_m * p0_Pa
        xy = basis.doflocs[:, far]
        ux, uz = flamant_displacement(xy[0], xy[1], P, mu * P, E_s_Pa, nu_s)
        u[far] = np.where(comp[far] == 0, ux, uz)
    free = np.setdiff1d(np.arange(K.shape[0]), far)
    K = K.tocsr()
    rhs = F[free] - K[free][:, far] @ u[far]
    Kf = sp.coo_matrix(K[free][:, free])
    from cholespy import CholeskySolverD, MatrixType

    chol = CholeskySolverD(Kf.shape[0], Kf.row.astype(np.int32), Kf.col.astype(np.int32),
                           np.ascontiguousarray(Kf.data, dtype=np.float64), MatrixType.COO)
    xf = np.zeros_like(rhs)
    chol.solve(np.ascontiguousarray(rhs), xf)
    u[free] = xf
    # stresses at the triangles' vertices: a quadrature "rule" on the reference vertices (weights unused)
    Xv = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    vb = Basis(mesh, elem, quadrature=(Xv, np.ones(3) / 6.0))
    grad = vb.interpolate(u).grad  # (2 comp, 2 deriv, n_tri, 3)
    exx, ezz, exz2 = grad[0, 0], grad[1, 1], grad[0, 1] + grad[1, 0]
    lam_e = np.zeros(mesh.t.shape[1])
    mu_e = np.zeros(mesh.t.shape[1])
    for mat_id, (E, nu) in mats.items():
        lame, shear = lame_parameters(E, nu, "strain")
        lam_e[tm.material == mat_id], mu_e[tm.material == mat_id] = lame, shear
    tr = exx + ezz
    sx = lam_e[:, None] * tr + 2 * mu_e[:, None] * exx
    sz = lam_e[:, None] * tr + 2 * mu_e[:, None] * ezz
    txz = mu_e[:, None] * exz2
    nu_map = {SUBSTRATE: nu_s} | ({LAYER: nu_c} if lam is not None else {})
    return LayeredFESolution(mesh.p, mesh.t, tm.material.astype(int), np.stack([sx, sz, txz]), nu_map, float(a_m),
                             None if t_m is None else float(t_m), int(K.shape[0]),
                             time.perf_counter() - w0, time.process_time() - c0)


# --------------------------------------------------------------------------- peaks


def _vertex_field(sol: LayeredFESolution, materials, quantity):
    """Nodal-averaged ``quantity`` (a :class:`~coatgear.stiffness.contact_stress.Stresses` field name, or
    "abs_tau_xz") over the triangles of ``materials``; returns (values, x_m, z_m) at the vertices they touch."""
    V, cnt = sol.nodal(materials)
    ok = cnt > 0
    nu = sol.nu[next(iter(materials))]
    d = derived_stresses(*V[:, ok], nu)
    v = np.abs(d.tau_xz_Pa) if quantity == "abs_tau_xz" else getattr(d, quantity)
    return v, sol.nodes_m[0, ok], sol.nodes_m[1, ok]


def fe_peak(sol: LayeredFESolution, quantity: str, materials, x_range_a=(-2.0, 2.0), z_range_m=(0.0, np.inf)):
    """Maximum of a nodal-averaged field over the vertices in a window; returns (value_Pa, x_m, z_m)."""
    v, x, z = _vertex_field(sol, materials, quantity)
    tol = 1e-9 * sol.a_m
    win = ((x >= x_range_a[0] * sol.a_m - tol) & (x <= x_range_a[1] * sol.a_m + tol)
           & (z >= z_range_m[0] - tol) & (z <= z_range_m[1] + tol))
    if not np.any(win):
        raise FEModelError(f"no mesh vertex in the window x/a ∈ {x_range_a}, z ∈ {z_range_m} m")
    i = int(np.argmax(v[win]))
    return float(v[win][i]), float(x[win][i]), float(z[win][i])


def fe_peaks(sol: LayeredFESolution) -> dict:
    """The compared peaks of an FE solution, each (value_Pa, x_m, z_m):

    * ``interface_shear``: max |τ_xz| on z = t, |x| ≤ 3a, the mean of the layer-side and substrate-side
      nodal values (τ_xz is continuous in the exact solution; each side's discretisation error differs in
      sign); ``interface_shear_layer``/``_substrate`` are the one-sided values;
    * ``layer_von_mises``: max von Mises over the layer's vertices (0 ≤ z ≤ t), |x| ≤ 2a (the window of
      :func:`~coatgear.stiffness.contact_stress.peak_von_mises`), layer-side values at the interface;
    * ``surface_tension``: max σ_x on z = 0, |x| ≤ 6a (:data:`SURFACE_WINDOW_A`; ``surface_tensile_max``
      and the pipeline search ±3a, which misses the tension of a stiff, thick layer).

    A homogeneous solution (t None) gives ``surface_tension`` and, as ``von_mises``/``max_shear``, the
    peaks over the whole body within |x| ≤ 2a, z ≤ 3a.
    """
    a, t = sol.a_m, sol.t_m
    out = {}
    top = LAYER if t is not None else SUBSTRATE
    out["surface_tension"] = fe_peak(sol, "sigma_x_Pa", [top], (-SURFACE_WINDOW_A, SURFACE_WINDOW_A), (0.0, 0.0))
    if t is None:
        out["von_mises"] = fe_peak(sol, "von_mises_Pa", [SUBSTRATE], (-2.0, 2.0), (0.0, 3 * a))
        out["max_shear"] = fe_peak(sol, "max_shear_Pa", [SUBSTRATE], (-2.0, 2.0), (0.0, 3 * a))
        return out
    out["layer_von_mises"] = fe_peak(sol, "von_mises_Pa", [LAYER], (-2.0, 2.0), (0.0, t))
    sides = {}
    for name, mat in (("layer", LAYER), ("substrate", SUBSTRATE)):
        V, cnt = sol.nodal([mat])
        on = (cnt > 0) & (np.abs(sol.nodes_m[1] - t) < 1e-9 * a) & (np.abs(sol.nodes_m[0]) <= 3 * a * (1 + 1e-9))
        sides[name] = (V[2, on], sol.nodes_m[0, on])
    xl, xs = sides["layer"][1], sides["substrate"][1]
    if not np.array_equal(xl, xs):
        raise FEModelError("the interface vertices of layer and substrate differ")
    mean = 0.5 * (sides["layer"][0] + sides["substrate"][0])
    for key, v in (("interface_shear", mean), ("interface_shear_layer", sides["layer"][0]),
                   ("interface_shear_substrate", sides["substrate"][0])):
        i = int(np.argmax(np.abs(v)))
        out[key] = (float(abs(v[i])), float(xl[i]), float(t))
    return out


def analytic_peaks(a_m, p0_Pa, mu, E_s_Pa, nu_s, E_c_Pa, nu_c, t_m, refine=1) -> dict:
    """The same peaks from the Fourier solution (:mod:`coatgear.stiffness.contact_stress`), searched finely:
    interface |τ_xz| on 2401 points of [−3a, 3a] refined once around its maximum; layer von Mises by
    ``peak_von_mises`` (81 × 41 then 41 × 41 points); surface σ_x by ``surface_tensile_max`` on |x| ≤ 6a
    (spacing a/200, refined once).
    ``refine`` doubles (…) the quadrature nodes of the interface line (a check of the transform)."""
    args = (a_m, p0_Pa, mu, E_s_Pa, nu_s, E_c_Pa, nu_c, t_m)
    x = np.linspace(-3 * a_m, 3 * a_m, 2401)
    _, txz = interface_stresses(x, *args, refine=refine)
    i = int(np.argmax(np.abs(txz)))
    xf = np.linspace(x[max(i - 1, 0)], x[min(i + 1, len(x) - 1)], 201)
    _, txzf = interface_stresses(xf, *args, refine=refine)
    j = int(np.argmax(np.abs(txzf)))
    shear = (float(abs(txzf[j])), float(xf[j]), float(t_m))
    vm = peak_von_mises(*args)["layer"]
    st = surface_tensile_max(*args, n=int(400 * SURFACE_WINDOW_A) + 1, x_range_a=SURFACE_WINDOW_A)
    return {"interface_shear": shear, "layer_von_mises": vm, "surface_tension": (st[0], st[1], 0.0)}


def compare_layered(E_ratio: float, t_over_a: float, mu: float, E_s_Pa: float = 210e9, nu_s: float = 0.3,
                    nu_c: float = 0.3, size_scale: float = 1.0, refine: bool = True, width_a: float = DOMAIN_A) -> dict:
    """Analytic (Fourier transform) against FE for E_c/E_s = ``E_ratio``, t/a, μ; values in units of p0.

    Returns {quantity: {"analytic", "fe", "fe_uncertainty", "difference_pct", "x_over_a_analytic",
    "x_over_a_fe", "z_over_a_fe"}} for the quantities of :data:`PEAK_QUANTITIES`, plus "fe_dofs", "wall_s",
    "cpu_s".  Without ``refine``, "fe" is the solution at ``size_scale`` (h).  With ``refine``, a second
    solution at half the element sizes (h/2, about three times the unknowns) is "fe", the first is
    "fe_coarse", and "fe_uncertainty" = |f_h − f_h/2| is the FE's own discretisation uncertainty (an upper
    estimate of f_h/2's error where the error falls at least linearly with h).  The difference is
    100 (FE − analytic)/analytic.  Units: a = 100 µm, p0 = 1 GPa (the field scales
    with both: only the ratios enter).
    """
    a, p0 = 1e-4, 1e9
    t = t_over_a * a
    E_c = E_ratio * E_s_Pa
    w0, c0 = time.perf_counter(), time.process_time()
    an = analytic_peaks(a, p0, mu, E_s_Pa, nu_s, E_c, nu_c, t)
    sols = [solve_layered_halfplane(a, p0, mu, E_s_Pa, nu_s, E_c, nu_c, t, size_scale=size_scale, width_a=width_a,
                                    depth_a=width_a)]
    if refine:
        sols.append(solve_layered_halfplane(a, p0, mu, E_s_Pa, nu_s, E_c, nu_c, t, size_scale=0.5 * size_scale,
                                            width_a=width_a, depth_a=width_a))
    pk = [fe_peaks(s) for s in sols]
    out = {}
    for q in PEAK_QUANTITIES:
        fe = pk[-1][q][0] / p0
        row = {"analytic": an[q][0] / p0, "fe": fe, "x_over_a_analytic": an[q][1] / a,
               "x_over_a_fe": pk[-1][q][1] / a, "z_over_a_fe": pk[-1][q][2] / a}
        if refine:
            row["fe_coarse"] = pk[0][q][0] / p0
            row["fe_uncertainty"] = abs(row["fe_coarse"] - fe)
        row["difference_pct"] = 100.0 * (fe - row["analytic"]) / row["analytic"]
        out[q] = row
    for side in ("layer", "substrate"):
        out[f"interface_shear_{side}"] = pk[-1][f"interface_shear_{side}"][0] / p0
    out["fe_dofs"] = [s.n_dofs for s in sols]
    out["wall_s"] = time.perf_counter() - w0
    out["cpu_s"] = time.process_time() - c0
    return out


def truncation_check(E_ratio: float, t_over_a: float, mu: float, widths_a=(40.0, 80.0), far_field: str = "flamant",
                     E_s_Pa: float = 210e9, nu_s: float = 0.3, nu_c: float = 0.3, size_scale: float = 1.0) -> dict:
    """The FE peaks (units of p0) on square domains of the given half-widths (= depths), same element sizes
    near the contact: the change between them measures the truncation of the far boundary.
    Returns {width_a: {quantity: value}}."""
    a, p0 = 1e-4, 1e9
    out = {}
    for w in widths_a:
        s = solve_layered_halfplane(a, p0, mu, E_s_Pa, nu_s, E_ratio * E_s_Pa, nu_c, t_over_a * a,
                                    size_scale=size_scale, width_a=w, depth_a=w, far_field=far_field)
        out[float(w)] = {q: v[0] / p0 for q, v in fe_peaks(s).items() if q in PEAK_QUANTITIES}
    return out
