"""Assembly of the plane linear-elastic stiffness with scikit-fem and its reusable factorisation.

Weak form ∫ σ(u) : ε(v) dA with σ = λ tr ε I + 2 μ ε (scikit-fem
``skfem.models.elasticity.linear_elasticity``; Gustafsson & McBain, JOSS 5:2369, 2020),
per unit face width.  Plane strain uses the 3-D Lamé constants; plane stress replaces λ by
λ* = 2λμ/(λ + 2μ) (Timoshenko & Goodier, *Theory of Elasticity*, 1970, §§ 16–17).
Each material region gets its own basis restricted to its elements; the sum is the global
matrix.  Clamped DOFs are eliminated and the reduced matrix is factorised once with SuperLU
The reduced matrix is symmetric positive definite and is factorised once with CHOLMOD's
supernodal Cholesky (via the ``cholespy`` package; Chen, Davis, Hager & Rajamanickam, ACM TOMS
35:22, 2008); every load case of the body then costs one pair of triangular solves, done in
blocks of right-hand sides (BLAS-3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .mesh import TriMesh
from .settings import FEModelError


def lame_parameters(youngs_modulus_Pa: float, poisson_ratio: float, plane: str) -> tuple[float, float]:
    """(λ, μ) for plane strain, or (λ*, μ) for plane stress."""
    E, nu = youngs_modulus_Pa, poisson_ratio
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    if plane == "stress":
        lam = 2 * lam * mu / (lam + 2 * mu)
    return lam, mu


@dataclass(eq=False)
class ElasticBody:
    """A meshed, clamped, factorised elastic body; DOFs follow scikit-fem's global numbering."""

    mesh: object  # skfem.MeshTri
    basis: object  # skfem.CellBasis (vector field)
    free_dofs: np.ndarray
    lu: object  # cholespy.CholeskySolverD
    n_dofs: int
    n_elements: int

    def solve(self, loads: np.ndarray) -> np.ndarray:
        """Displacements (n_dofs, m) for load vectors (n_dofs, m) (clamped DOFs get zero)."""
        loads = np.asarray(loads, dtype=float)
        if loads.ndim == 1:
            return self.solve(loads[:, None])[:, 0]
        out = np.zeros_like(loads)
        out[self.free_dofs] = self.solve_free(loads[self.free_dofs])
        return out

    def solve_free(self, loads_free: np.ndarray) -> np.ndarray:
        """Displacements of the free DOFs (n_free, m) for loads on them (n_free, m)."""
        rhs = np.ascontiguousarray(loads_free, dtype=float)
        x = np.zeros_like(rhs)
        self.lu.solve(rhs, x)
        return x

    def node_dofs(self, vertices: np.ndarray) -> np.ndarray:
        """(2, n) DOF indices (x, y) of mesh vertices."""
        return self.basis.nodal_dofs[:, vertices]

    def edge_dofs(self, facets: np.ndarray) -> np.ndarray | None:
        """(2, n) DOF indices of the midside node of facets (P2), or None (P1)."""
        return self.basis.facet_dofs[:, facets] if self.basis.facet_dofs.shape[0] else None


#: The last meshes' (TriMesh, by identity, and element order) scikit-fem mesh, bases and the region
#: matrices of the last body built on each: two, the pinion's and the gear's. The mesh of one thickness
#: is shared by every coating modulus (model._cached_mesh) and only the layer's matrix changes with
#: the modulus: the substrate's is assembled once per mesh, the same matrix, so K is the same sum, bit
#: for bit. A body of another mesh (the refined one) pushes the oldest out, its memory with it.
_MESH_BASES: list = []
_MESH_BASES_KEPT = 2


def _mesh_bases(trimesh: TriMesh, element_order: int):
    """(mesh, basis, {material id: basis of its elements}, region-matrix cache) of ``trimesh``."""
    from skfem import Basis, ElementTriP1, ElementTriP2, ElementVector, MeshTri

    for i, (tm, order, entry) in enumerate(_MESH_BASES):
        if tm is trimesh and order == element_order:
            _MESH_BASES.append(_MESH_BASES.pop(i))
            return entry
    mesh = MeshTri(np.ascontiguousarray(trimesh.nodes_m.T), np.ascontiguousarray(trimesh.triangles.T))
    elem = ElementVector(ElementTriP2() if element_order == 2 else ElementTriP1())
    intorder = 2 if element_order == 2 else 1  # exact for the P2 (P1) stiffness on straight triangles
    basis = Basis(mesh, elem, intorder=intorder)
    subs = {int(m): Basis(mesh, elem, intorder=intorder, elements=np.flatnonzero(trimesh.material == m))
            for m in np.unique(trimesh.material)}
    entry = (mesh, basis, subs, {})
    _MESH_BASES.append((trimesh, element_order, entry))
    del _MESH_BASES[:-_MESH_BASES_KEPT]
    return entry


def elastic_body(trimesh: TriMesh, materials: dict[int, tuple[float, float]], plane: str, element_order: int,
                 clamped) -> ElasticBody:
    """Assemble and factorise. ``materials`` maps material id → (E, ν); ``clamped(x) -> bool mask`` selects
    the boundary facets whose DOFs are fixed (evaluated at facet points, scikit-fem ``get_dofs``)."""
    from skfem import asm
    from skfem.models.elasticity import linear_elasticity

    mesh, basis, subs, region_K = _mesh_bases(trimesh, element_order)
    K, assembled = None, {}
    for mat_id in np.unique(trimesh.material):
        if int(mat_id) not in materials:
            raise FEModelError(f"material id {mat_id} has no (E, ν)")
        E, nu = materials[int(mat_id)]
        lam, mu = lame_parameters(E, nu, plane)
        key = (int(mat_id), float(lam), float(mu))
        Ki = region_K.get(key)
        if Ki is None:
            Ki = asm(linear_elasticity(lam, mu), subs[int(mat_id)])
        assembled[key] = Ki
        K = Ki if K is None else K + Ki
    region_K.clear()  # keep the last call's region matrices only (the substrate's is the same for every coating)
    region_K.update(assembled)
    fixed = basis.get_dofs(clamped).all()
    if fixed.size == 0:
        raise FEModelError("no clamped DOFs found: the body would be free")
    free = np.setdiff1d(np.arange(K.shape[0]), fixed)
    Kf = sp.coo_matrix(K[free][:, free])
    from cholespy import CholeskySolverD, MatrixType

    try:
        lu = CholeskySolverD(Kf.shape[0], Kf.row.astype(np.int32), Kf.col.astype(np.int32),
                             np.ascontiguousarray(Kf.data, dtype=np.float64), MatrixType.COO)
    except (RuntimeError, ValueError) as exc:
        raise FEModelError(f"sparse Cholesky factorisation failed ({exc}); the FE stiffness matrix is not "
                           "positive definite (free body or degenerate mesh)") from None
    return ElasticBody(mesh, basis, free, lu, int(K.shape[0]), int(trimesh.n_elements))


def boundary_facets_near(body: ElasticBody, centre_xy, radius_m: float) -> np.ndarray:
    """Boundary facets with a vertex within ``radius_m`` of ``centre_xy``."""
    bf = body.mesh.boundary_facets()
    v = body.mesh.facets[:, bf]
    p = body.mesh.p
    d0 = np.hypot(p[0, v[0]] - centre_xy[0], p[1, v[0]] - centre_xy[1])
    d1 = np.hypot(p[0, v[1]] - centre_xy[0], p[1, v[1]] - centre_xy[1])
    return bf[np.minimum(d0, d1) <= radius_m]


_GAUSS_S, _GAUSS_W = np.polynomial.legendre.leggauss(4)
_GAUSS_S = 0.5 * (_GAUSS_S + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def _split_facets(q0: np.ndarray, q1: np.ndarray, breaks: np.ndarray | None):
    """Sub-segments (facet index, s_a, s_b) of facets cut where the coordinate q crosses a break value.

    q is taken linear along a (short, straight) facet between its end values q0, q1.
    """
    nf = len(q0)
    if breaks is None or len(breaks) == 0:
        return np.arange(nf), np.zeros(nf), np.ones(nf)
    lo, hi = np.minimum(q0, q1), np.maximum(q0, q1)
    idx, sa, sb = [], [], []
    br = np.sort(np.asarray(breaks, float))
    i0 = np.searchsorted(br, lo, side="right")
    i1 = np.searchsorted(br, hi, side="left")
    for f in range(nf):
        cuts = br[i0[f]:i1[f]]
        dq = q1[f] - q0[f]
        ss = np.sort((cuts - q0[f]) / dq) if cuts.size and dq != 0 else np.empty(0)
        pts = np.concatenate([[0.0], ss, [1.0]])
        idx.append(np.full(len(pts) - 1, f))
        sa.append(pts[:-1])
        sb.append(pts[1:])
    return np.concatenate(idx), np.concatenate(sa), np.concatenate(sb)


def facet_traction_operator(body: ElasticBody, facets: np.ndarray, weight_fn, coord_fn=None,
                            breaks: np.ndarray | None = None) -> sp.csr_matrix:
    """Sparse (n_basis, n_dofs) operator G with G[k] = ∫_Γ w_k(x) · N(x) ds (per unit face width).

    ``weight_fn(points (n, 2)) -> (n_basis, n, 2)`` gives the vector weight (e.g. hat function ×
    inward normal) at points on the facets.  G[k] is the nodal load of the traction field w_k,
    and G u is the w_k-weighted integral of the displacement (the same operator both ways, so
    compliance matrices G K⁻¹ Gᵀ are symmetric).  Facets are cut where ``coord_fn`` (the
    surface coordinate of the hats) crosses a value in ``breaks`` (the hat kinks), so the
    4-point Gauss rule on each piece integrates the piecewise-polynomial integrand exactly: an
    inexact rule would scatter the (large) rigid part of the body compliance into node-to-node
    noise of the contact pressure.  P2 facet shape functions N0 = (1−s)(1−2s), N1 = s(2s−1),
    Nm = 4s(1−s).
    """
    p = body.mesh.p
    v = body.mesh.facets[:, facets]
    x0, x1 = p[:, v[0]].T, p[:, v[1]].T
    if coord_fn is not None:
        fi, sa, sb = _split_facets(coord_fn(x0), coord_fn(x1), breaks)
    else:
        fi, sa, sb = _split_facets(np.zeros(len(facets)), np.ones(len(facets)), None)
    length = np.linalg.norm(x1 - x0, axis=1)[fi] * (sb - sa)
    s = sa[:, None] + (sb - sa)[:, None] * _GAUSS_S[None, :]  # (nseg, ng) facet parameter
    X0, X1 = x0[fi], x1[fi]
    pts = X0[:, None, :] + s[:, :, None] * (X1 - X0)[:, None, :]
    w = weight_fn(pts.reshape(-1, 2)).reshape(-1, len(fi), s.shape[1], 2)  # (nb, nseg, ng, 2)
    jw = length[:, None] * _GAUSS_W[None, :]
    nd0, nd1 = body.node_dofs(v[0][fi]), body.node_dofs(v[1][fi])
    mid = body.edge_dofs(facets[fi])
    if mid is not None:
        shape = [(1 - s) * (1 - 2 * s), s * (2 * s - 1), 4 * s * (1 - s)]
        dofs = [nd0, nd1, mid]
    else:
        shape = [1 - s, s]
        dofs = [nd0, nd1]
    rows, cols, vals = [], [], []
    nb = w.shape[0]
    for N, d in zip(shape, dofs):
        for comp in (0, 1):
            val = np.einsum("bfg,fg,fg->bf", w[..., comp], jw, N)
            rows.append(np.repeat(np.arange(nb), len(fi)))
            cols.append(np.tile(d[comp], nb))
            vals.append(val.ravel())
    G = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(nb, body.n_dofs))
    return G.tocsr()
