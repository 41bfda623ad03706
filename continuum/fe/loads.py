"""Loads: prescribed end velocities (book 9.2); the body-force windows of book 9.4 live in `spam.core.loads`, shared
with the particle solvers so that every method sees identical loads.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

@dataclass(frozen=True)
class EndVelocity:
    """Nodes with x within `tol` of an end move with v_x = -+speed * min(1, t / ramp) (left -, right +)."""

    left: np.ndarray  # node indices
    right: np.ndarray
    speed: float
    ramp: float

    def vx(self, t: float) -> float:
        return self.speed * (min(1.0, t / self.ramp) if self.ramp > 0 else 1.0)

def end_nodes(x: np.ndarray, tol: float):
    """Indices of the nodes at the left and right ends of the body."""
    return np.flatnonzero(x[:, 0] < x[:, 0].min() + tol), np.flatnonzero(x[:, 0] > x[:, 0].max() - tol)
