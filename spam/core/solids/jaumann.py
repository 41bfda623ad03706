"""Jaumann stress rotation (book 8.6, 8.8; SPEC A.17.3), omega = (dv_y/dx - dv_x/dy) / 2 counter-clockwise."""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True)
def jaumann_rate(sxx, syy, sxy, omega):
    """Rotational stress rate (book 8.6): (-2 omega s_xy, +2 omega s_xy, omega (s_xx - s_yy)) for (xx, yy, xy)."""
    return -2.0 * omega * sxy, 2.0 * omega * sxy, omega * (sxx - syy)


@numba.njit(cache=True)
def rotate_stress(sxx, syy, sxy, angle):
    """The Jaumann rate integrated exactly over a step with constant omega: s -> R s R^T, R a rotation by `angle`.

    Keeps both invariants (trace and (s_xx - s_yy)^2 + 4 s_xy^2) exactly, where a forward-Euler step of
    `jaumann_rate` would grow the shear invariant by a factor 1 + (2 angle)^2 per step.
    """
    c2 = math.cos(2.0 * angle)
    s2 = math.sin(2.0 * angle)
    mean = 0.5 * (sxx + syy)
    half = 0.5 * (sxx - syy)
    new_half = half * c2 - sxy * s2
    new_sxy = half * s2 + sxy * c2
    return mean + new_half, mean - new_half, new_sxy
