"""Horizontally averaged profiles of a particle state, for comparisons with 1D theory [book 3.14, 3.15]."""

from __future__ import annotations

import numpy as np

from spam.kernels import Kernel


def density_profile(y_particles, heights, width: float, h: float = 3.0, mass: float = 1.0, mirror_at=None):
    """rho(y) = (m/W) sum_j w_1D(|y - y_j|) with Lucy's 1D weight [book 3.14]; images in a mirror at `mirror_at`
    are included, so the profile is not depleted next to the mirror."""
    k = Kernel("lucy", 1, h)
    y_j = np.asarray(y_particles, dtype=float)
    if mirror_at is not None:
        y_j = np.concatenate([y_j, 2.0 * mirror_at - y_j])
    d = np.abs(np.asarray(heights, dtype=float)[:, None] - y_j[None, :])
    return mass * k.w(d.ravel()).reshape(d.shape).sum(axis=1) / width
