"""Loads and shapes shared by every solver of the chapter 9 problems, so that FE, SPAM and MD see identical
bodies and loads: the tapered bar of book 9.5 and the interior body-force windows of book 9.4 (Fig. 9.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spam.core.scene.schema import Key, positive

#: the scene keys of the body-force windows (FE effect and particle effect alike)
WINDOWS_SCHEMA = {
    "peak": Key(float, doc="extreme acceleration dF at t = t_max (book 9.4)", check=positive),
    "t_max": Key(float, doc="time at which the amplitude reaches `peak` (grows linearly)", check=positive),
    "reading": Key(str, "literal", "window placement (SPEC B.25)", choices=("literal", "outer")),
}


def taper_half_width(x, length, width):
    """Book 9.5: y_max(x) = (L_y/2) [0.93 + 0.10 sin^2(pi x / L_x)], narrowest at the centre x = 0."""
    return 0.5 * width * (0.93 + 0.10 * np.sin(np.pi * x / length) ** 2)


def taper_factor(x, lower, upper):
    """The width of the taper at x relative to the box's: the area a squeezed lattice cell keeps."""
    length, width = upper[0] - lower[0], upper[1] - lower[1]
    return taper_half_width(np.asarray(x) - 0.5 * (lower[0] + upper[0]), length, width) / (0.5 * width)


def taper(points, lower, upper):
    """Squeeze each column of points in the box [lower, upper] to |y - y_c| < y_max(x) (book 9.5)."""
    length, width = upper[0] - lower[0], upper[1] - lower[1]
    xc, yc = 0.5 * (lower[0] + upper[0]), 0.5 * (lower[1] + upper[1])
    out = np.array(points, dtype=float)
    out[:, 1] = yc + (out[:, 1] - yc) / (0.5 * width) * taper_half_width(out[:, 0] - xc, length, width)
    return out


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
