"""One-dimensional periodic heat conduction (book 2.10; SPEC B.4) with the flux between or at the nodes, RK4.

    between:  T_dot_i = D (T_{i+1} - 2 T_i + T_{i-1}) / dx^2                     (flux between the nodes)
    at nodes: Q_i = (kappa / 2dx)(T_{i-1} - T_{i+1}),  T_dot_i = (Q_{i-1} - Q_{i+1}) / 2dx
              = D (T_{i+2} - 2 T_i + T_{i-2}) / (4 dx^2)                          (even and odd nodes decoupled)
"""

from __future__ import annotations

import numpy as np

from continuum.fd.rk4 import rk4_step

FORMS = ("between", "at_nodes")
LENGTH = 10.0  # periodic box -5 < x < 5 (book 2.10)


def nodes(n: int) -> np.ndarray:
    """Node positions x_i = -5 + (i - 1/2) dx, i = 1..n (book: x_i = i - 5.5 for n = 10)."""
    dx = LENGTH / n
    return -0.5 * LENGTH + dx * (np.arange(n) + 0.5)


def rates(form: str, diffusivity: float, dx: float):
    """T_dot(T) for one of FORMS."""
    if form == "between":
        return lambda T, t: diffusivity * (np.roll(T, -1) - 2.0 * T + np.roll(T, 1)) / dx ** 2
    if form == "at_nodes":
        def at_nodes(T, t):
            flux = diffusivity / (2.0 * dx) * (np.roll(T, 1) - np.roll(T, -1))
            return (np.roll(flux, 1) - np.roll(flux, -1)) / (2.0 * dx)
        return at_nodes
    raise ValueError(f"form {form!r}: expected one of {FORMS}")


def integrate(T0: np.ndarray, form: str, dt: float, steps: int, diffusivity: float = 1.0) -> np.ndarray:
    """Temperatures after each step, shape (steps + 1, n); stops early (rows of NaN) once |T| exceeds 1e6."""
    dx = LENGTH / T0.size
    f = rates(form, diffusivity, dx)
    out = np.full((steps + 1, T0.size), np.nan)
    T = np.array(T0, dtype=float)
    out[0] = T
    for k in range(steps):
        T = rk4_step(f, T, k * dt, dt)
        out[k + 1] = T
        if not np.all(np.abs(T) < 1e6):
            break
    return out


def fundamental(n: int) -> np.ndarray:
    """The book's initial condition T = sin(2 pi x / 10)."""
    return np.sin(2.0 * np.pi * nodes(n) / LENGTH)


def is_stable(n: int, form: str, dt: float, steps: int = 1500, seed: float = 1e-2) -> bool:
    """Does the sine (plus a `seed` of every other mode) decay for `steps` steps? False once it grows."""
    rng = np.random.default_rng(12345)
    T0 = fundamental(n) + seed * rng.standard_normal(n)
    T = integrate(T0, form, dt, steps)
    last = T[-1] - np.nanmean(T[-1]) if np.all(np.isfinite(T[-1])) else np.inf
    return bool(np.all(np.isfinite(last)) and np.max(np.abs(last)) < np.max(np.abs(T0)))


def critical_dt(n: int, form: str = "between", lo: float = 0.0, hi: float | None = None, tol: float = 1e-4) -> float:
    """Largest stable dt found by bisection (book 2.10: between 0.6 and 0.7 for 10 nodes, D = dx = 1)."""
    dx = LENGTH / n
    hi = hi if hi is not None else 2.0 * dx * dx
    while hi - lo > tol * dx * dx:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if is_stable(n, form, mid) else (lo, mid)
    return 0.5 * (lo + hi)


def decay_time(n: int, form: str = "between", dt_fraction: float = 0.01) -> float:
    """Measured e-folding time of the fundamental sine, from the amplitude at t = 1 (small RK4 steps)."""
    dx = LENGTH / n
    dt = dt_fraction * dx * dx
    steps = int(round(1.0 / dt))
    T = integrate(fundamental(n), form, 1.0 / steps, steps)
    a0 = np.max(np.abs(T[0]))
    a1 = np.max(np.abs(T[-1]))
    return 1.0 / np.log(a0 / a1)


def continuum_decay_time(diffusivity: float = 1.0) -> float:
    """tau = 1/(D k^2), k = 2 pi / 10 (2.533 for D = 1)."""
    return 1.0 / (diffusivity * (2.0 * np.pi / LENGTH) ** 2)
