"""Classic fourth-order Runge-Kutta step (book 1.3, 4.4; SPEC A.13.1), shared by every finite-difference model."""

from __future__ import annotations

from typing import Callable

import numpy as np


def rk4_step(rates: Callable[[np.ndarray, float], np.ndarray], y: np.ndarray, t: float, dt: float) -> np.ndarray:
    """y(t + dt) from y(t): weights 1/6, 1/3, 1/3, 1/6. `rates(y, t)` may reuse its output buffer between calls."""
    k = rates(y, t)
    acc = k.copy()
    k = rates(y + (0.5 * dt) * k, t + 0.5 * dt)
    acc += 2.0 * k
    k = rates(y + (0.5 * dt) * k, t + 0.5 * dt)
    acc += 2.0 * k
    k = rates(y + dt * k, t + dt)
    acc += k
    return y + (dt / 6.0) * acc
