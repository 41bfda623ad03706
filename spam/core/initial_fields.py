"""Initial velocity and temperature fields given as functions of position, shared by every solver of a scene
family (particles take them at their positions, grids at their nodes) [book 2.12, 5.10; SPEC B.6.7]."""

from __future__ import annotations

import numpy as np

ROLLS = ("two_roll", "four_roll", "rest")


def roll_velocity(x, y, lower, upper, pattern: str, amplitude: float, periodic: bool):
    """v_x = A sin(n k x) sin(k' y), v_y = A cos(m k x) cos(k' y/2), origin at the box centre, k = 2 pi/W,
    k' = 2 pi/H. Two rolls: n = 1 and m = 3/2 with rigid sides (the book's form), m = 1 with periodic sides;
    four rolls: n = 2 and m = 5/2 (rigid) or 2 (periodic). Every component vanishes on the top and bottom
    walls, and on rigid side walls."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if pattern == "rest" or amplitude == 0.0:
        return np.zeros_like(x), np.zeros_like(x)
    width, height = upper[0] - lower[0], upper[1] - lower[1]
    xc = x - 0.5 * (lower[0] + upper[0])
    yc = y - 0.5 * (lower[1] + upper[1])
    k, ky = 2.0 * np.pi / width, 2.0 * np.pi / height
    n, m = {"two_roll": (1.0, 1.0 if periodic else 1.5), "four_roll": (2.0, 2.0 if periodic else 2.5)}[pattern]
    return (amplitude * np.sin(n * k * xc) * np.sin(ky * yc),
            amplitude * np.cos(m * k * xc) * np.cos(0.5 * ky * yc))


def linear_temperature(y, lower_y: float, upper_y: float, T_bottom: float, T_top: float):
    """T linear between the bottom and top wall temperatures."""
    s = (np.asarray(y, dtype=float) - lower_y) / (upper_y - lower_y)
    return T_bottom + (T_top - T_bottom) * s
