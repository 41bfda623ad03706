"""Explicit Runge-Kutta integrators [book 1.3, 4.4; SPEC A.13]."""

from __future__ import annotations

import numba
import numpy as np

from spam.threads import threads_for


@numba.njit(cache=True, parallel=True)
def _axpy(out, y, a, k):
    """out = y + a k, elementwise."""
    fo, fy, fk = out.reshape(-1), y.reshape(-1), k.reshape(-1)
    for p in numba.prange(fo.size):
        fo[p] = fy[p] + a * fk[p]


@numba.njit(cache=True, parallel=True)
def _accumulate(acc, a, k):
    fa, fk = acc.reshape(-1), k.reshape(-1)
    for p in numba.prange(fa.size):
        fa[p] += a * fk[p]


def rk4(f, y: np.ndarray, t: float, dt: float) -> np.ndarray:
    """Classic fourth-order Runge-Kutta: weights 1/6, 1/3, 1/3, 1/6 [book 1.3, 4.4]."""
    with threads_for(y.shape[0]):
        return _rk4(f, y, t, dt)


def _rk4(f, y, t, dt):
    stage = np.empty_like(y)
    k = f(y, t)
    new = y.copy()
    _accumulate(new, dt / 6.0, k)
    _axpy(stage, y, 0.5 * dt, k)
    k = f(stage, t + 0.5 * dt)
    _accumulate(new, dt / 3.0, k)
    _axpy(stage, y, 0.5 * dt, k)
    k = f(stage, t + 0.5 * dt)
    _accumulate(new, dt / 3.0, k)
    _axpy(stage, y, dt, k)
    k = f(stage, t + dt)
    _accumulate(new, dt / 6.0, k)
    return new


def rk2(f, y: np.ndarray, t: float, dt: float) -> np.ndarray:
    """Second-order "endpoints" Runge-Kutta (Heun): average of the rates at both ends [book 1.3, 6.5]."""
    with threads_for(y.shape[0]):
        return _rk2(f, y, t, dt)


def _rk2(f, y, t, dt):
    k1 = f(y, t)
    stage = np.empty_like(y)
    _axpy(stage, y, dt, k1)
    k2 = f(stage, t + dt)
    new = y.copy()
    _accumulate(new, 0.5 * dt, k1)
    _accumulate(new, 0.5 * dt, k2)
    return new


INTEGRATORS = {"rk4": rk4, "rk2": rk2}
