"""Smooth-particle averages at particles and on grids [book 3.5, 4.6; SPEC A.2].

`summation_density` gives rho_i = sum_j m_j w_ij for a bare set of points (lattice sums, profiles);
`to_grid` gives the f0 ("mesh") average f(r) = sum_j m_j f_j w(|r - r_j|) / sum_j m_j w(|r - r_j|) at any
points, for plots and for comparison with continuum solvers. Mirror images, when passed as extra sources,
contribute like particles, so a particle near a mirror counts twice [book 4.6].
"""

from __future__ import annotations

import numba
import numpy as np

from spam import passes
from spam.kernels import Kernel, kernel
from spam.neighbours import CellList, separation, wrap


def _box(x, lower, upper, periodic):
    dim = x.shape[1]
    periodic = np.asarray(periodic if periodic is not None else [False] * dim, dtype=np.bool_)
    lower = np.asarray(lower if lower is not None else x.min(axis=0), dtype=float)
    upper = np.asarray(upper if upper is not None else x.max(axis=0) + 1.0, dtype=float)
    length = np.where(periodic, upper - lower, 1.0)
    return lower, upper, periodic, length


def summation_density(x, k: Kernel, mass=None, lower=None, upper=None, periodic=None, n_query=None) -> np.ndarray:
    """rho_i = sum_j m_j w_ij (self term included) at the first n_query points, all points as sources."""
    x = np.ascontiguousarray(x, dtype=float)
    lower, upper, periodic, length = _box(x, lower, upper, periodic)
    if periodic.any():
        x = wrap(x, lower, periodic, length)
    n_query = x.shape[0] if n_query is None else n_query
    mass = np.ones(x.shape[0]) if mass is None else np.asarray(mass, dtype=float)
    cells = CellList(x.shape[1], k.h, lower, upper, periodic)
    nb, count = cells.build(x, n_query)
    rho = np.empty(n_query)
    passes.density(x, mass, np.zeros(0), nb, count, (k.kind, k.norm, k.h, periodic, length), rho)
    return rho


@numba.njit(cache=True, parallel=True)
def _mesh_average(X, n_points, table, sources, geometry, out_f, out_rho):
    """out_f[i] = sum_j m_j f_j w_ij / out_rho[i], out_rho[i] = sum_j m_j w_ij at the first n_points points of X,
    over the sources after them, sources = (m, f) [book 3.5, 4.6]; NaN where no source is in range."""
    nb, count = table
    mass, f = sources
    kind, norm, h, periodic, length = geometry
    for i in numba.prange(n_points):
        num = 0.0
        den = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            if j < n_points:
                continue
            r2 = 0.0
            for a in range(X.shape[1]):
                d = separation(X, i, j, a, periodic, length)
                r2 += d * d
            w = kernel(kind, norm, h, np.sqrt(r2))[0]
            num += mass[j - n_points] * f[j - n_points] * w
            den += mass[j - n_points] * w
        out_rho[i] = den
        out_f[i] = num / den if den > 0.0 else np.nan


def to_grid(points, x, values, k: Kernel, mass=None, lower=None, upper=None, periodic=None):
    """(f0 average of `values`, density) at `points` from particles at x (append mirror images to x/values)."""
    points = np.ascontiguousarray(points, dtype=float)
    x = np.ascontiguousarray(x, dtype=float)
    values = np.asarray(values, dtype=float)
    mass = np.ones(x.shape[0]) if mass is None else np.asarray(mass, dtype=float)
    X = np.concatenate([points, x])
    lower, upper, periodic, length = _box(X, lower, upper, periodic)
    if periodic.any():
        X = wrap(X, lower, periodic, length)
    cells = CellList(X.shape[1], k.h, lower, upper, periodic)
    nb, count = cells.build(X, points.shape[0])
    n = points.shape[0]
    f, rho = np.empty(n), np.empty(n)
    _mesh_average(X, n, (nb, count), (mass, values), (k.kind, k.norm, k.h, periodic, length), f, rho)
    return f, rho


def particles_and_images(rates, y, t):
    """Positions, velocities and temperatures of every point a smooth-particle average sees: the particles, the
    fixed wall particles and the mirror images with the values their wall rule gives them [book 4.6, 5.10]."""
    m = rates.m
    D = m.dim
    x = rates.positions(y, t)
    v = y[:, D:2 * D]
    T = (m.gamma - 1.0) * y[:, rates.col_e]
    if rates.ghosts is None:
        return x, v, T
    return np.concatenate([x, rates.ghosts.build(x, t)]), rates.ghosts.velocity(v), rates.ghosts.temperature(T)


class ParticleSampler:
    """The fields of a SPAM state (right-hand side `rates`, state `y` at time `t`) at any points: the f0 (mesh)
    average [book 4.6] with the run's own kernel and h over the particles, the fixed wall particles and the mirror
    images (`particles_and_images`). A SPAM result carries one for its final state (`Result.on_grid`)."""

    def __init__(self, rates, y, t: float):
        self.rates, self.y, self.t = rates, y, t
        self._sources = None

    def sources(self):
        """(positions, velocities, temperatures) of the particles and their images, built once."""
        if self._sources is None:
            self._sources = particles_and_images(self.rates, self.y, self.t)
        return self._sources

    def average(self, points, values) -> np.ndarray:
        """The f0 average at `points` of `values` carried by the sources (one value per source point)."""
        from spam.kernels import KERNELS

        m = self.rates.m
        b = m.boundaries
        k = Kernel(next(name for name, code in KERNELS.items() if code == m.kernel), m.dim, m.h)
        lower = np.where(b.periodic, b.lower, b.lower - 3.0 * m.h)
        upper = np.where(b.periodic, b.upper, b.upper + 3.0 * m.h)
        return to_grid(points, self.sources()[0], values, k, lower=lower, upper=upper, periodic=b.periodic)[0]

    def __call__(self, points) -> dict:
        """{velocity_x, velocity_y, temperature} at `points`."""
        _, v, T = self.sources()
        return {"velocity_x": self.average(points, v[:, 0]), "velocity_y": self.average(points, v[:, 1]),
                "temperature": self.average(points, T)}
