"""Explicit integrators: the book's Runge-Kutta [book 1.3, 4.4; SPEC A.13], a kick-drift-kick leapfrog and a
symplectic predictor-corrector.

Every integrator is step(f, y, t, dt) -> y_new. The leapfrog and predictor-corrector split the state: the first
f.D columns are positions (drifted), the rest (velocities, e, rho, stresses) are kicked with their rates.
"""

from __future__ import annotations

import weakref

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


#: per right-hand side: (the non-position columns of the state leapfrog returned, its time, the rates of its
#: last evaluation, the velocities they were evaluated at)
_LAST_KICK = weakref.WeakKeyDictionary()


def leapfrog(f, y: np.ndarray, t: float, dt: float) -> np.ndarray:
    """Kick-drift-kick leapfrog (velocity Verlet), one evaluation of f per step; first-order state (e, rho, ...)
    takes the same half kicks, evaluated at the predicted values u* = u_1/2 + dt/2 u'_0 (the standard SPH KDK,
    Price et al. 2018, PASA 35, e031, the Phantom code):

        v_1/2 = v_0 + dt/2 a_0,  x_1 = x_0 + dt v_1/2,  a_1 = a(x_1, v_1/2 + dt/2 a_0),  v_1 = v_1/2 + dt/2 a_1.

    The rates of a step's evaluation serve the next step's first kick unless the state was changed in between
    (a mirror bounce, a radial return: any non-position column differs; a periodic wrap moves positions only,
    which f does not see); then f is evaluated afresh. Second order, time-reversible for position forces."""
    with threads_for(y.shape[0]):
        return _leapfrog(f, y, t, dt)


def _leapfrog(f, y, t, dt):
    D = f.D
    last = _LAST_KICK.get(f)
    if last is not None and abs(last[1] - t) <= 1e-12 * max(abs(t), dt) and np.array_equal(last[0], y[:, D:]):
        k, v_eval = last[2], last[3]
    else:
        k, v_eval = f(y, t), y[:, D:2 * D].copy()
    new = np.empty_like(y)
    new[:, D:] = y[:, D:] + 0.5 * dt * k[:, D:]  # half kick
    # drift with the half-step velocity, plus what dx/dt adds to v (XSPH, shifting, the sheared stream)
    new[:, :D] = y[:, :D] + dt * (new[:, D:2 * D] + (k[:, :D] - v_eval))
    predicted = new.copy()
    predicted[:, D:] += 0.5 * dt * k[:, D:]
    k = f(predicted, t + dt)
    new[:, D:] += 0.5 * dt * k[:, D:]  # second half kick
    _LAST_KICK[f] = (new[:, D:].copy(), t + dt, k, predicted[:, D:2 * D])
    return new


def predictor_corrector(f, y: np.ndarray, t: float, dt: float) -> np.ndarray:
    """Symplectic predictor-corrector (position Verlet, the "symplectic" scheme of DualSPHysics), two
    evaluations of f per step, second order:

        y_1/2 = y_0 + dt/2 f(y_0),  u_1 = u_0 + dt u'(y_1/2) for every non-position column u,
        x_1 = x_1/2 + dt/2 v_1 (plus what dx/dt adds to v at the half step)."""
    with threads_for(y.shape[0]):
        return _predictor_corrector(f, y, t, dt)


def _predictor_corrector(f, y, t, dt):
    D = f.D
    half = np.empty_like(y)
    _axpy(half, y, 0.5 * dt, f(y, t))
    k = f(half, t + 0.5 * dt)
    new = np.empty_like(y)
    new[:, D:] = y[:, D:] + dt * k[:, D:]
    new[:, :D] = half[:, :D] + 0.5 * dt * (new[:, D:2 * D] + (k[:, :D] - half[:, D:2 * D]))
    return new


#: evaluations of the right-hand side per step
EVALUATIONS = {"rk4": 4, "rk2": 2, "leapfrog": 1, "predictor-corrector": 2}
INTEGRATORS = {"rk4": rk4, "rk2": rk2, "leapfrog": leapfrog, "predictor-corrector": predictor_corrector}
