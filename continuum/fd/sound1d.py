"""One-dimensional Lagrangian sound wave (book 2.11; SPEC B.5): 10 unit-mass elements, periodic on -5 < x < 5, RK4.

    x_dot_i = v_i,   v_dot_i = (P_{i-1} - P_{i+1}) / (2 rho_i)  with P = rho^2/2, rho_i = 2/(x_{i+1} - x_{i-1})
    (printed form (rho_{i-1}^2 - rho_{i+1}^2)/(4 rho_i); `printed=False` drops the 1/rho_i, SPEC B.5 erratum note).

Artificial viscosity (SPEC A.10.2 with h -> the local spacing), Delta P = rho (c |div v| + (div v)^2) in compression:
    one_sided: added to P_i whenever particle i is compressed (v_{i-1} > v_{i+1})  -> even-odd instability (book)
    pairwise:  for each approaching pair (v_i > v_{i+1}), added to both P_i and P_{i+1}  -> stable (book)
"""

from __future__ import annotations

import numpy as np

from continuum.fd.rk4 import rk4_step

LENGTH = 10.0
VISCOSITIES = ("none", "one_sided", "pairwise")


def initial(n: int = 10, amplitude: float = 0.01) -> np.ndarray:
    """State [x, v]: x_i = i - 5.5, v_i = amplitude sin(2 pi x_i / 10) (book 2.11)."""
    x = -0.5 * LENGTH + (LENGTH / n) * (np.arange(n) + 0.5)
    return np.concatenate([x, amplitude * np.sin(2.0 * np.pi * x / LENGTH)])


def _gaps(x):
    """x_{i+1} - x_i around the periodic ring."""
    return np.roll(x, -1) - x + np.where(np.arange(x.size) == x.size - 1, LENGTH, 0.0)


def _viscous_pressure(rho, c, div_v):
    compress = np.minimum(div_v, 0.0)
    return rho * (c * np.abs(compress) + compress ** 2)


def rates(viscosity: str = "none", printed: bool = True):
    """d[x, v]/dt for the chosen artificial viscosity."""
    if viscosity not in VISCOSITIES:
        raise ValueError(f"viscosity {viscosity!r}: expected one of {VISCOSITIES}")

    def f(y, t):
        n = y.size // 2
        x, v = y[:n], y[n:]
        gap = _gaps(x)                       # x_{i+1} - x_i
        span = gap + np.roll(gap, 1)         # x_{i+1} - x_{i-1}
        rho = 2.0 / span
        P = 0.5 * rho ** 2
        if viscosity == "one_sided":
            P = P + _viscous_pressure(rho, np.sqrt(rho), (np.roll(v, -1) - np.roll(v, 1)) / span)
        elif viscosity == "pairwise":
            rho_pair = 1.0 / gap
            q = _viscous_pressure(rho_pair, np.sqrt(rho_pair), (np.roll(v, -1) - v) / gap)  # pair (i, i+1)
            P = P + q + np.roll(q, 1)
        accel = (np.roll(P, 1) - np.roll(P, -1)) / 2.0
        return np.concatenate([v, accel / rho if printed else accel])

    return f


def integrate(amplitude: float, dt: float, t_end: float, viscosity: str = "none", n: int = 10,
              printed: bool = True) -> dict:
    """Run to t_end or until the mesh tangles; returns times, states and the time of breakdown (nan if none)."""
    f = rates(viscosity, printed)
    y = initial(n, amplitude)
    steps = int(round(t_end / dt))
    ys = [y]
    broke = np.nan
    for k in range(steps):
        y = rk4_step(f, y, k * dt, dt)
        ys.append(y)
        if not np.all(np.isfinite(y)) or np.min(_gaps(y[:n])) <= 0.0:
            broke = (k + 1) * dt
            break
    ys = np.array(ys)
    return {"t": dt * np.arange(len(ys)), "y": ys, "breakdown_time": broke}


def even_odd_amplitude(y: np.ndarray) -> np.ndarray:
    """Amplitude of the alternating (-1)^i velocity mode, per row of states."""
    n = y.shape[-1] // 2
    sign = (-1.0) ** np.arange(n)
    return np.abs(y[..., n:] @ sign) / n


def energy(y: np.ndarray) -> np.ndarray:
    """Kinetic plus internal energy sum (v^2/2 + e), e = rho/2 per unit mass for P = rho^2/2 (book 2.11)."""
    n = y.shape[-1] // 2
    x, v = y[..., :n], y[..., n:]
    gap = np.roll(x, -1, axis=-1) - x
    gap[..., -1] += LENGTH
    rho_pair = 1.0 / gap
    return np.sum(0.5 * v ** 2, axis=-1) + np.sum(0.5 * rho_pair, axis=-1)
