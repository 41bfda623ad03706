"""Particles in cell order for the passes, at every rebuild of the neighbour table (issue 12; beyond the book).

A flow that mixes its particles takes neighbours in space apart in memory, and every pass then gathers its
neighbours' values from all over the arrays. With `resolution.cell_order` the right-hand side renumbers the moving
particles in the order of the table's cells at each rebuild and evaluates in that order until the next one; the
states it is given and the fields and rates it returns stay in the caller's order, so nothing outside
`spam.rates:Rates` sees the renumbering. What it buys and costs is measured by `spamcv bench --only spam` (the rows
"particles in random order" and "random order renumbered by cell"; README, "Speed").

The renumbering keeps the results to the bit. The cell sort is stable, so within a cell the particles keep their
relative order; the images are built from the caller's order; so a particle's neighbours come in the same
sequence in both numberings, and every per-particle sum adds the same terms in the same order
(tests/spam/test_cell_order.py). Fixed wall particles keep the last rows, as the state has them.
"""

from __future__ import annotations

import numba
import numpy as np

#: the fields of `Rates.evaluate` with one row per particle, brought back into the caller's order
PER_PARTICLE = frozenset({"dy", "rho", "P", "e", "sound", "x", "v", "count", "T", "virial", "core_energy",
                          "mirror_energy", "gradient_energy", "stress", "deviator", "plastic_strain", "heat_flux"})


@numba.njit(cache=True, parallel=True)
def renumber_table(nb, count, perm, lookup, nb_out, count_out):
    """Row s of the new table is row perm[s] of the old one with every entry j renamed lookup[j]."""
    for s in numba.prange(perm.size):
        i = perm[s]
        c = count[i]
        for k in range(c):
            nb_out[s, k] = lookup[nb[i, k]]
        count_out[s] = c


@numba.njit(cache=True, parallel=True)
def gather_rows(values, index, out):
    """out[s, :] = values[index[s], :] for 2D arrays (numpy's fancy indexing is several times slower here)."""
    for s in numba.prange(index.size):
        i = index[s]
        for c in range(values.shape[1]):
            out[s, c] = values[i, c]


class CellOrder:
    """The renumbering of the last build: `perm[s]` is the caller's index of particle s, `inverse` the reverse.

    `gather` takes a per-particle array into cell order, `scatter` brings one back."""

    def __init__(self, frozen: int):
        self.frozen = frozen  # fixed wall particles, the last rows: not renumbered
        self.perm = self.inverse = None
        self.table = None

    def renumber(self, points_by_cell: np.ndarray, N: int, M: int, nb, count):
        """New numbering of the N particles from the table's stable cell order of all M points (images after
        the particles), and the table (nb, count) renamed into it; returns the renamed table."""
        mobile = N - self.frozen
        self.perm = np.concatenate([points_by_cell[points_by_cell < mobile], np.arange(mobile, N)])
        self.inverse = np.empty(N, dtype=np.int64)
        self.inverse[self.perm] = np.arange(N)
        lookup = np.concatenate([self.inverse, np.arange(N, M)]).astype(nb.dtype)  # images keep their numbers
        if self.table is None or self.table[0].shape != nb.shape:
            self.table = (np.empty_like(nb), np.empty_like(count))
        renumber_table(nb, count, self.perm, lookup, *self.table)
        return self.table

    def fits(self, N: int) -> bool:
        """Whether a numbering of N particles is in place."""
        return self.perm is not None and self.perm.size == N

    def gather(self, values: np.ndarray) -> np.ndarray:
        """A per-particle array of the caller's in cell order."""
        return self._rows(values, self.perm)

    def scatter(self, values: np.ndarray) -> np.ndarray:
        """A per-particle array in cell order back in the caller's order."""
        return self._rows(values, self.inverse)

    @staticmethod
    def _rows(values, index):
        out = np.empty((index.size, *values.shape[1:]), dtype=values.dtype)
        gather_rows(values.reshape(values.shape[0], -1), index, out.reshape(index.size, -1))
        return out
