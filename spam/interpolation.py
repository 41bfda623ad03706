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
    passes.density(x, mass, nb, count, k.kind, k.norm, k.h, periodic, length, rho)
    return rho


@numba.njit(cache=True, parallel=True)
def _mesh_average(X, n_points, nb, count, mass, f, kind, norm, h, periodic, length, out_f, out_rho):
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
    _mesh_average(X, n, nb, count, mass, values, k.kind, k.norm, k.h, periodic, length, f, rho)
    return f, rho
