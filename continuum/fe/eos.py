"""Mean-stress equations of state P(rho) and their stored energies per unit reference area (book 2.7, 9.10).

The mean stress is -P: in 2D yield conventions it is the in-plane mean (sigma_xx + sigma_yy)/2 with bulk modulus
B = lambda + eta (book 2.7); with plane-strain von Mises it is the 3D mean with B = lambda + 2 eta / 3.

* LINEAR: P = B ln(rho/rho0), the hypoelastic rate form P_dot = -B div(v) integrated exactly (book 8.6,
  logarithmic strains).
* COLD_MN: the (m, n) cold triangular-lattice curve of book 9.10 scaled to bulk modulus B at rho0,
  P = B/(n - m) [(2 - v/v0)^(n-1) - (2 - v/v0)^(m-1)], v/v0 = rho0/rho; zero beyond v/v0 = 2 (separated).
"""

from __future__ import annotations

import math

import numba

LINEAR = 0
COLD_MN = 1

#: scene name -> constant
EOS = {"linear": LINEAR, "cold_mn": COLD_MN}


@numba.njit(cache=True)
def pressure(rho, rho0, B, kind, m, n):
    """P(rho): minus the mean stress."""
    if kind == LINEAR:
        return B * math.log(rho / rho0)
    base = max(2.0 - rho0 / rho, 0.0)
    return B / (n - m) * (base ** (n - 1.0) - base ** (m - 1.0))


@numba.njit(cache=True)
def stored_energy(area, area0, B, kind, m, n):
    """Energy stored by compression from area0 to area: -integral of P dA (per unit thickness)."""
    x = area / area0
    if kind == LINEAR:
        return B * area0 * (x * math.log(x) - x + 1.0)
    base = max(2.0 - x, 0.0)
    return B * area0 / (n - m) * (base ** n / n - base ** m / m - 1.0 / n + 1.0 / m)


@numba.njit(cache=True)
def bulk_modulus(rho, rho0, B, kind, m, n):
    """Current bulk modulus rho dP/drho (sets the sound speed and the Courant step)."""
    if kind == LINEAR:
        return B
    x = rho0 / rho
    base = max(2.0 - x, 0.0)
    return B / (n - m) * x * ((n - 1.0) * base ** (n - 2.0) - (m - 1.0) * base ** (m - 2.0))
