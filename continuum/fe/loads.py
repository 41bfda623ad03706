"""Loads: prescribed end velocities (book 9.2) and the interior body-force windows of book 9.4.

Both are plain data plus a vectorised evaluation, so the SPAM solver can apply identical loads to particles.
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


@dataclass(frozen=True)
class BodyForceWindows:
    """Book 9.4, Fig. 9.2: acceleration a_x = sign(x) dF(t) tri(|x - x_c|), amplitude dF(t) = peak * t / t_max.

    Two windows of width 3L/8 each. reading "literal": windows 0 < +-(x - x_c) < 3L/8, extreme at +-3L/16
    (the caption); reading "outer": windows L/8 < |x - x_c| < L/2, extreme at +-5L/16 (SPEC B.25 alternative).
    The profile falls off linearly from the extreme line to zero at the window edges.
    """

    length: float  # original specimen length L
    centre: float
    peak: float
    t_max: float
    reading: str = "literal"

    def profile(self, x: np.ndarray) -> np.ndarray:
        """Signed dimensionless shape (+1 on the right extreme line, -1 on the left)."""
        L = self.length
        xi = np.abs(x - self.centre)
        lo = 0.0 if self.reading == "literal" else L / 8.0
        mid = lo + 3.0 * L / 16.0
        shape = np.clip(1.0 - np.abs(xi - mid) / (3.0 * L / 16.0), 0.0, None)
        return np.sign(x - self.centre) * shape

    def amplitude(self, t: float) -> float:
        return self.peak * t / self.t_max

    def acceleration(self, x0: np.ndarray, t: float) -> np.ndarray:
        """a_x at reference positions x0 (the windows are fixed in space; nodes move little before failure)."""
        return self.amplitude(t) * self.profile(x0)
