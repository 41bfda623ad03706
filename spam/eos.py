"""Equations of state [book 2.4, 3.11, 3.15, 5.2, 7.4; SPEC A.12].

* ``ideal_gas``         P = (gamma - 1) rho e, T = (gamma - 1) e (k = m = 1); gamma = 1 + 2/D, so P = rho e = rho T in 2D
* ``polytropic``        P = (B0/2)(rho/rho0)^2, the 2D ideal-gas isentrope; e = P/rho [book 3.11, 3.14]
* ``isothermal``        P = P0 rho/rho0 through the artificial adiabat e = (P0/rho0) ln(rho/rho0) [book 3.15]
* ``embedded_atom``     P = B0 [(rho/rho0)^3 - (rho/rho0)^2], e = (B0/(2 rho0))(rho/rho0 - 1)^2 [book 5.2, 7.4]
* ``power_difference``  P = B0/(n - m) [(rho/rho0)^n - (rho/rho0)^m] [book 7.4]
* ``logarithmic``       P = B0 ln(rho/rho0), e = (B0/rho0) [1 - (ln x + 1)/x], x = rho/rho0: the hypoelastic
                        P_dot = -B0 div v integrated exactly, the finite elements' "linear" law (continuum.fe.eos)

All but the ideal gas are barotropic: e is a function of rho and is not integrated.
"""

from __future__ import annotations

import math

import numba
import numpy as np

IDEAL_GAS, POLYTROPIC, ISOTHERMAL, POWER_DIFFERENCE, LOGARITHMIC = 0, 1, 2, 3, 4
NAMES = ("ideal_gas", "polytropic", "isothermal", "embedded_atom", "power_difference", "logarithmic")


def eos_parameters(name: str, dim: int, B0=1.0, rho0=1.0, n=3.0, m=2.0, gamma=0.0, P0=1.0):
    """(kind, params) for the numba functions: params = [B0, rho0, n, m, gamma, P0]."""
    gamma = gamma or 1.0 + 2.0 / dim
    kind = {"ideal_gas": IDEAL_GAS, "polytropic": POLYTROPIC, "isothermal": ISOTHERMAL,
            "embedded_atom": POWER_DIFFERENCE, "power_difference": POWER_DIFFERENCE,
            "logarithmic": LOGARITHMIC}[name]
    if name == "embedded_atom":
        n, m = 3.0, 2.0
    return kind, np.array([B0, rho0, n, m, gamma, P0], dtype=np.float64)


def is_barotropic(kind: int) -> bool:
    return kind != IDEAL_GAS


@numba.njit(cache=True, inline="always")
def pressure(kind, params, rho, e):
    """P(rho, e)."""
    if kind == IDEAL_GAS:
        return (params[4] - 1.0) * rho * e
    x = rho / params[1]
    if kind == POLYTROPIC:
        return 0.5 * params[0] * x * x
    if kind == ISOTHERMAL:
        return params[5] * x
    if kind == LOGARITHMIC:
        return params[0] * math.log(x)
    n, m = params[2], params[3]
    return params[0] / (n - m) * (x**n - x**m)


@numba.njit(cache=True, inline="always")
def internal_energy(kind, params, rho, e):
    """Specific internal energy: the state variable e for the ideal gas, e(rho) = integral of P/rho^2 otherwise."""
    if kind == IDEAL_GAS:
        return e
    x = rho / params[1]
    if kind == POLYTROPIC:
        return 0.5 * params[0] * x / params[1]
    if kind == ISOTHERMAL:
        return params[5] / params[1] * math.log(x)
    if kind == LOGARITHMIC:
        return params[0] / params[1] * (1.0 - (math.log(x) + 1.0) / x)
    n, m = params[2], params[3]
    en = (x ** (n - 1.0) - 1.0) / (n - 1.0) if n != 1.0 else math.log(x)
    em = (x ** (m - 1.0) - 1.0) / (m - 1.0) if m != 1.0 else math.log(x)
    return params[0] / ((n - m) * params[1]) * (en - em)


@numba.njit(cache=True, inline="always")
def sound_speed(kind, params, rho, e):
    """Adiabatic sound speed c = sqrt(dP/drho at fixed entropy)."""
    if kind == IDEAL_GAS:
        g = params[4]
        return math.sqrt(max(g * (g - 1.0) * e, 0.0))
    x = rho / params[1]
    if kind == POLYTROPIC:
        c2 = params[0] * x / params[1]
    elif kind == ISOTHERMAL:
        c2 = params[5] / params[1]
    elif kind == LOGARITHMIC:
        c2 = params[0] / (params[1] * x)
    else:
        n, m = params[2], params[3]
        c2 = params[0] / ((n - m) * params[1]) * (n * x ** (n - 1.0) - m * x ** (m - 1.0))
    return math.sqrt(max(c2, 0.0))


@numba.njit(cache=True, parallel=True)
def evaluate(kind, params, rho, e, P, e_out, c):
    """P, specific internal energy and sound speed for every particle."""
    for i in numba.prange(rho.size):
        P[i] = pressure(kind, params, rho[i], e[i])
        e_out[i] = internal_energy(kind, params, rho[i], e[i])
        c[i] = sound_speed(kind, params, rho[i], e[i])
