"""Initial particle arrangements: square and triangular lattices, random points, perturbations [book 5.5, 2.3]."""

from __future__ import annotations

import itertools

import numpy as np

#: nearest-neighbour spacing of a triangular lattice at unit number density, (4/3)^(1/4) [book 5.5]
TRIANGULAR_SPACING = (4.0 / 3.0) ** 0.25


def square(counts, spacing: float = 1.0, origin=None) -> np.ndarray:
    """Simple square/cubic lattice of counts[0] x counts[1] (x counts[2]) sites, first site at origin."""
    counts = [int(c) for c in counts]
    origin = np.zeros(len(counts)) if origin is None else np.asarray(origin, dtype=float)
    axes = [np.arange(c) * spacing for c in counts]
    grid = np.array(list(itertools.product(*axes)))
    return grid + origin


def triangular(counts, spacing: float = TRIANGULAR_SPACING, origin=None) -> np.ndarray:
    """Triangular lattice: rows of counts[0] sites, counts[1] rows spaced spacing*sqrt(3)/2, odd rows shifted
    by half a spacing [book 5.5, Fig. 6.6]."""
    nx, ny = int(counts[0]), int(counts[1])
    origin = np.zeros(2) if origin is None else np.asarray(origin, dtype=float)
    ix, iy = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")
    x = (ix + 0.5 * (iy % 2)) * spacing
    y = iy * spacing * np.sqrt(3.0) / 2.0
    return np.column_stack([x.ravel(), y.ravel()]) + origin


def lattice_box(kind: str, counts, density: float = 1.0):
    """(positions, box lengths) of a lattice filling a periodic box at the given number density."""
    dim = len(counts)
    if kind == "square":
        d = density ** (-1.0 / dim)
        return square(counts, d, origin=np.full(dim, 0.5 * d)), np.asarray(counts, dtype=float) * d
    if kind == "triangular":
        d = TRIANGULAR_SPACING / np.sqrt(density)
        x = triangular(counts, d, origin=[0.25 * d, 0.25 * d * np.sqrt(3.0)])
        return x, np.array([counts[0] * d, counts[1] * d * np.sqrt(3.0) / 2.0])
    raise ValueError(f"unknown lattice {kind!r}")


def random_points(n: int, lower, upper, rng: np.random.Generator) -> np.ndarray:
    """n points uniformly distributed in the box [lower, upper)."""
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    return lower + (upper - lower) * rng.random((n, lower.size))
