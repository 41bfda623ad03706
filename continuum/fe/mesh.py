"""Meshes and quadrature from scikit-fem: generated rectangles, the tapered bar of book 9.5, or a meshio file."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import skfem

from spam.core.loads import taper


@dataclass(frozen=True)
class Discretisation:
    """A mesh with its element, quadrature (reference points, weights) and reference shape gradients."""

    mesh: skfem.Mesh
    element: skfem.Element
    points: np.ndarray  # reference quadrature points (2, nq)
    weights: np.ndarray  # (nq,)
    dndxi: np.ndarray  # (nq, nen, 2) reference gradients of the shape functions

    @property
    def basis(self) -> skfem.Basis:
        return skfem.Basis(self.mesh, self.element, quadrature=(self.points, self.weights))


def rectangle(lower, upper, nx: int, ny: int, element: str = "quad") -> skfem.Mesh:
    """Structured nx x ny mesh of [lower, upper] (quadrilaterals, or two triangles per cell)."""
    xs = np.linspace(lower[0], upper[0], nx + 1)
    ys = np.linspace(lower[1], upper[1], ny + 1)
    kind = skfem.MeshQuad if element == "quad" else skfem.MeshTri
    return kind.init_tensor(xs, ys)


def tapered_bar(lower, upper, nx: int, ny: int, element: str = "quad") -> skfem.Mesh:
    """Rectangle mesh of the bar's box with each column squeezed to |y - y_c| < y_max(x) (book 9.5)."""
    mesh = rectangle(lower, upper, nx, ny, element)
    return type(mesh)(np.ascontiguousarray(taper(mesh.p.T, lower, upper).T), mesh.t)


def from_file(path) -> skfem.Mesh:
    """First quadrilateral or triangle block of any file meshio reads (z ignored), oriented counter-clockwise."""
    import meshio

    data = meshio.read(path)
    for cells in data.cells:
        if cells.type in ("quad", "triangle"):
            kind = skfem.MeshQuad if cells.type == "quad" else skfem.MeshTri
            p = np.ascontiguousarray(data.points[:, :2].T, dtype=float)
            return kind(p, np.ascontiguousarray(cells.data.T, dtype=np.int64))
    raise ValueError(f"mesh file {path}: no 'quad' or 'triangle' cells (found {[c.type for c in data.cells]})")


def counter_clockwise(mesh: skfem.Mesh) -> skfem.Mesh:
    """The same mesh with every element's nodes in counter-clockwise order (positive Jacobians).

    sort_t=False: scikit-fem's triangle meshes otherwise sort each element's node indices, undoing the flip."""
    p, t = mesh.p, mesh.t.copy()
    x, y = p[0, t], p[1, t]
    area = 0.5 * np.sum(x * np.roll(y, -1, axis=0) - np.roll(x, -1, axis=0) * y, axis=0)
    flip = area < 0
    t[1:, flip] = t[1:, flip][::-1]
    return type(mesh)(p, t, sort_t=False)


def discretise(mesh: skfem.Mesh, quadrature: str = "full") -> Discretisation:
    """Bilinear quads (full 2x2 Gauss or reduced single point) or linear triangles (one point, exact)."""
    mesh = counter_clockwise(mesh)
    if isinstance(mesh, skfem.MeshQuad):
        element = skfem.ElementQuad1()
        if quadrature == "reduced":
            points, weights = np.array([[0.5], [0.5]]), np.array([1.0])
        else:
            points, weights = skfem.quadrature.get_quadrature(skfem.refdom.RefQuad, 3)
    else:
        element = skfem.ElementTriP1()
        points, weights = np.array([[1.0 / 3.0], [1.0 / 3.0]]), np.array([0.5])
    nen = mesh.t.shape[0]
    dndxi = np.stack([element.lbasis(points, i)[1].T for i in range(nen)], axis=1)  # (nq, nen, 2)
    return Discretisation(mesh, element, points, weights, np.ascontiguousarray(dndxi))


def lumped_mass(disc: Discretisation, density: float) -> np.ndarray:
    """Row-summed consistent mass matrix rho0 * (phi_i, phi_j) assembled by scikit-fem (nodal masses)."""
    @skfem.BilinearForm
    def mass(u, v, w):
        return density * u * v

    return np.asarray(mass.assemble(disc.basis).sum(axis=1)).ravel()


def node_element_index(t: np.ndarray, n_nodes: int):
    """CSR map node -> flat (element * nen + local) entries, for the race-free force gather."""
    flat = t.T.ravel()  # element-major: entry k = e * nen + local
    order = np.argsort(flat, kind="stable")
    counts = np.bincount(flat, minlength=n_nodes)
    start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    return start, order.astype(np.int64)
