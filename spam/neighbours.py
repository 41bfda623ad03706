"""Neighbour search by cell lists, O(N), with nearest-image separations in periodic directions [book 4.10].

Points 0..n_query-1 are the particles whose neighbours we want; points beyond that (ghosts: mirror or
sheared-periodic images) are found as neighbours only. The result is a padded table `neighbours[i, :count[i]]`
of indices j != i with |r_ij| < h, in a deterministic order (cells in a fixed order, particles in index order
within a cell), so results do not depend on the thread count.
"""

from __future__ import annotations

import itertools

import numba
import numpy as np

from spam.core.result.result import SimulationError


@numba.njit(cache=True, inline="always")
def image(d, periodic, length):
    """Nearest image of a coordinate difference d along a periodic axis of length L, if |d| < L [book 1.9]."""
    if periodic:
        if d > 0.5 * length:
            d -= length
        elif d < -0.5 * length:
            d += length
    return d


@numba.njit(cache=True, inline="always")
def separation(x, i, j, a, periodic, length):
    """x_i - x_j along axis a, nearest image where the axis is periodic [book 1.9, 5.4].

    Positions in periodic directions are kept inside the box (see `wrap`), so |x_i - x_j| < L there and one
    conditional shift gives the nearest image.
    """
    return image(x[i, a] - x[j, a], periodic[a], length[a])


@numba.njit(cache=True, inline="always")
def pair_vector(x, i, j, dim, periodic, length, dx):
    """Fill dx with x_i - x_j (nearest images) and return |x_i - x_j|^2."""
    r2 = 0.0
    for a in range(dim):
        dx[a] = separation(x, i, j, a, periodic, length)
        r2 += dx[a] * dx[a]
    return r2


@numba.njit(cache=True, inline="always")
def squared_distance(x, i, j, dim, periodic, length):
    """|x_i - x_j|^2 with nearest images; 2D unrolled (twice as fast as the loop), same sum in the same order."""
    if dim == 2:
        d0 = separation(x, i, j, 0, periodic, length)
        d1 = separation(x, i, j, 1, periodic, length)
        return 0.0 + d0 * d0 + d1 * d1
    r2 = 0.0
    for a in range(dim):
        d = separation(x, i, j, a, periodic, length)
        r2 += d * d
    return r2


@numba.njit(cache=True, parallel=True)
def wrap(x, lower, periodic, length):
    """Copy of x with periodic coordinates mapped into [lower, lower + L) [book 1.9]."""
    out = x.copy()
    for p in numba.prange(x.shape[0]):
        for a in range(x.shape[1]):
            if periodic[a]:
                s = x[p, a] - lower[a]
                if s < 0.0 or s >= length[a]:
                    s -= length[a] * np.floor(s / length[a])
                    if s >= length[a]:  # round-off of a tiny negative s
                        s = 0.0
                out[p, a] = lower[a] + s
    return out


@numba.njit(cache=True, parallel=True)
def _bin(x, lower, cell_size, ncell):
    """Cell of every point, row-major over the cell grid (points beyond the grid go to its edge cells)."""
    m, dim = x.shape
    cell = np.empty(m, dtype=np.int64)
    for p in numba.prange(m):
        c = 0
        for a in range(dim):
            k = int((x[p, a] - lower[a]) / cell_size[a])
            if k >= ncell[a]:
                k = ncell[a] - 1
            elif k < 0:
                k = 0
            c = c * ncell[a] + k
        cell[p] = c
    return cell


@numba.njit(cache=True)
def _counting_sort(cell, ncells):
    """Stable order of points by cell and the start of each cell in that order."""
    start = np.zeros(ncells + 1, dtype=np.int64)
    for p in range(cell.size):
        start[cell[p] + 1] += 1
    for c in range(ncells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(cell.size, dtype=np.int64)
    for p in range(cell.size):
        order[fill[cell[p]]] = p
        fill[cell[p]] += 1
    return order, start


@numba.njit(cache=True)
def _adjacent_cells(ncell, offsets, periodic):
    """For every cell, the cells one step away in the order of `offsets` (itself included); -1 beyond an open
    side, and -1 for the offsets that alias an already listed cell when a periodic axis has fewer than 3 cells."""
    dim = ncell.size
    ncells = 1
    for a in range(dim):
        ncells *= ncell[a]
    adjacent = np.empty((ncells, offsets.shape[0]), dtype=np.int64)
    coords = np.empty(dim, dtype=np.int64)
    for c in range(ncells):
        rest = c
        for a in range(dim - 1, -1, -1):
            coords[a] = rest % ncell[a]
            rest //= ncell[a]
        for o in range(offsets.shape[0]):
            cc = 0
            for a in range(dim):
                k = coords[a] + offsets[o, a]
                if periodic[a]:
                    if (ncell[a] == 1 and offsets[o, a] != -1) or (ncell[a] == 2 and offsets[o, a] == 1):
                        cc = -1
                        break
                    k %= ncell[a]
                elif k < 0 or k >= ncell[a]:
                    cc = -1
                    break
                cc = cc * ncell[a] + k
            adjacent[c, o] = cc
    return adjacent


@numba.njit(cache=True, parallel=True)
def _fill(x, n_query, h, start, order, adjacent, periodic, length, neighbours, count):
    """Rows of the neighbour table, cell by cell: the candidates of a cell's points are the points of its
    adjacent cells, read from a cell-ordered copy of the positions (contiguous, cache-friendly)."""
    m, dim = x.shape
    h2 = h * h
    capacity = neighbours.shape[1]
    x_sorted = np.empty((m, dim))
    for s in numba.prange(m):
        for a in range(dim):
            x_sorted[s, a] = x[order[s], a]
    overflow = 0
    for c in numba.prange(start.size - 1):
        for t in range(start[c], start[c + 1]):
            i = order[t]
            if i >= n_query:
                continue
            n = 0
            for o in range(adjacent.shape[1]):
                cc = adjacent[c, o]
                if cc < 0:
                    continue
                for s in range(start[cc], start[cc + 1]):
                    if s == t:
                        continue
                    if dim == 2:  # the common case unrolled, same sums (the loop below is ~2x slower)
                        d0 = image(x[i, 0] - x_sorted[s, 0], periodic[0], length[0])
                        d1 = image(x[i, 1] - x_sorted[s, 1], periodic[1], length[1])
                        r2 = 0.0 + d0 * d0 + d1 * d1
                    else:
                        r2 = 0.0
                        for a in range(dim):
                            d = image(x[i, a] - x_sorted[s, a], periodic[a], length[a])
                            r2 += d * d
                    if r2 < h2:
                        if n < capacity:
                            neighbours[i, n] = order[s]
                        n += 1
            count[i] = n
            if n > capacity:
                overflow = max(overflow, n)
    return overflow


class CellList:
    """Neighbours within h of each query point, rebuilt on demand; keeps its table between calls."""

    def __init__(self, dim: int, h: float, lower, upper, periodic):
        self.dim, self.h = int(dim), float(h)
        self.lower = np.asarray(lower, dtype=np.float64)
        self.upper = np.asarray(upper, dtype=np.float64)
        self.periodic = np.asarray(periodic, dtype=np.bool_)
        self.length = self.upper - self.lower
        self.offsets = np.array(list(itertools.product((-1, 0, 1), repeat=self.dim)), dtype=np.int64)
        self.neighbours = np.zeros((0, 8), dtype=np.int32)
        self.count = np.zeros(0, dtype=np.int32)
        self.points_by_cell = np.zeros(0, dtype=np.int64)  # every point of the last build, stably by cell
        self.builds = 0

    def _grid(self, x):
        lower = self.lower.copy()
        extent = self.length.copy()
        for a in range(self.dim):
            if not self.periodic[a]:  # open or mirrored direction: cover every point, ghosts included
                lower[a] = x[:, a].min()
                extent[a] = max(x[:, a].max() - lower[a], self.h)
        ncell = np.maximum(np.floor(np.minimum(extent / self.h, 2.0**40)).astype(np.int64), 1)
        while ncell.prod() > 4 * x.shape[0] + 64:  # a sparse cloud: fewer, larger cells are as correct
            ncell[np.argmax(ncell)] = max(ncell.max() // 2, 1)
        return lower, extent / ncell, ncell

    def build(self, x: np.ndarray, n_query: int):
        """Neighbour table for points x[:n_query] among all of x (periodic coordinates already wrapped)."""
        if not np.isfinite(x).all():
            bad = int(np.flatnonzero(~np.isfinite(x).all(axis=1))[0])
            raise SimulationError(f"non-finite position of point {bad}: {x[bad].tolist()}")
        lower, cell_size, ncell = self._grid(x)
        cell = _bin(x, lower, cell_size, ncell)
        order, start = _counting_sort(cell, int(np.prod(ncell)))
        self.points_by_cell = order
        adjacent = _adjacent_cells(ncell, self.offsets, self.periodic)
        if self.neighbours.shape[0] != n_query:
            self.neighbours = np.zeros((n_query, self.neighbours.shape[1]), dtype=np.int32)
            self.count = np.zeros(n_query, dtype=np.int32)
        while True:
            overflow = _fill(x, n_query, self.h, start, order, adjacent, self.periodic, self.length,
                             self.neighbours, self.count)
            if overflow == 0:
                break
            self.neighbours = np.zeros((n_query, overflow + 8), dtype=np.int32)
        self.builds += 1
        return self.neighbours, self.count


def brute_force(x: np.ndarray, n_query: int, h: float, periodic, length) -> list[set]:
    """Reference neighbour sets by testing every pair (for tests)."""
    periodic = np.asarray(periodic, dtype=bool)
    length = np.asarray(length, dtype=np.float64)
    out = []
    for i in range(n_query):
        d = x[i] - x
        d[:, periodic] -= length[periodic] * np.floor(d[:, periodic] / length[periodic] + 0.5)
        r2 = (d * d).sum(axis=1)
        found = set(np.flatnonzero(r2 < h * h).tolist())
        found.discard(i)
        out.append(found)
    return out
