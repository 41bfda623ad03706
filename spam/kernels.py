"""Weight functions w(r) with support h (book convention: h is the full range, w(r >= h) = 0).

Each kernel is C_D f(q), q = r/h, normalised to unit integral in D = 1, 2, 3 dimensions [book 3.4, 3.6]:

* ``lucy``        f = (1 + 3q)(1 - q)^3, the book's standard choice [book 1.8, 3.6]
* ``monaghan``    cubic spline, f = 1/2 - 3q^2 + 3q^3 (q < 1/2), (1 - q)^3 (q >= 1/2) [book 3.6]
* ``wendland_c2`` the book's "smooth" w4 = (1 + 4q)(1 - q)^4, three continuous derivatives [book 5.7]
* ``wendland_c4`` (1 - q)^6 (1 + 6q + 35q^2/3), Wendland's C4: a step beyond the book (five continuous derivatives
  at the origin, smoother pair forces, no pairing instability for large neighbour counts; Dehnen & Aly 2012)

The numba function `kernel(kind, norm, h, r)` takes the kernel id and `norm` = C_D (which carries the h^-D) and
returns w, w'/r (finite at r = 0, so grad_i w_ij = (w'/r) r_ij) and w''; `kernel_third(kind, norm, h, r)`
returns w', w'' and w''' (the density-derivative forces need the third derivative).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numba
import numpy as np

LUCY, MONAGHAN, WENDLAND_C2, WENDLAND_C4 = 0, 1, 2, 3
KERNELS = {"lucy": LUCY, "monaghan": MONAGHAN, "wendland_c2": WENDLAND_C2, "wendland_c4": WENDLAND_C4}

# f(q) as exact polynomial pieces (coefficients in ascending powers) on [a, b), for the normalisation only.
def _mul(p, q):
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def _power(p, n):
    out = [Fraction(1)]
    for _ in range(n):
        out = _mul(out, p)
    return out


_U = [Fraction(1), Fraction(-1)]  # 1 - q
_HALF, _ONE = Fraction(1, 2), Fraction(1)
_PIECES = {
    LUCY: [(0, _ONE, _mul([1, 3], _power(_U, 3)))],
    MONAGHAN: [(0, _HALF, [_HALF, 0, -3, 3]), (_HALF, _ONE, _power(_U, 3))],
    WENDLAND_C2: [(0, _ONE, _mul([1, 4], _power(_U, 4)))],
    WENDLAND_C4: [(0, _ONE, _mul([1, 6, Fraction(35, 3)], _power(_U, 6)))],
}
_SURFACE = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}  # measure of the unit sphere in D dimensions


def kernel_id(name: str) -> int:
    return KERNELS[name]


def radial_moment(kind: int, dim: int) -> Fraction:
    """Exact integral over the unit support of f(q) q^(D-1)."""
    total = Fraction(0)
    for a, b, coeffs in _PIECES[kind]:
        for k, c in enumerate(coeffs):
            p = k + dim
            total += Fraction(c) * (Fraction(b) ** p - Fraction(a) ** p) / p
    return total


def normalisation(kind: int, dim: int, h: float) -> float:
    """C_D such that the D-dimensional integral of C_D f(r/h) is 1 [book 3.6, SPEC A.3]."""
    return 1.0 / (_SURFACE[dim] * float(radial_moment(kind, dim)) * h**dim)


@numba.njit(cache=True, inline="always")
def weight_power(ratio, n):
    """ratio**n for the clumping weights (w_ij / w(dp))^n of the shifting and the artificial stress: by repeated
    multiplication where n is a whole number up to 8 (the laws' n = 4), since a pow call costs three times the
    rest of such a pair's work; the two agree to a few units of round-off."""
    k = int(n)
    if k == n and 0 < k <= 8:
        r = ratio
        for _ in range(k - 1):
            r *= ratio
        return r
    return ratio ** n


@numba.njit(cache=True, inline="always")
def kernel(kind, norm, h, r):
    """(w, w'/r, w'') at distance r for kernel `kind` with normalisation `norm` and support h."""
    q = r / h
    if q >= 1.0:
        return 0.0, 0.0, 0.0
    u = 1.0 - q
    h2 = h * h
    if kind == LUCY:
        w = (1.0 + 3.0 * q) * u * u * u
        dw_r = -12.0 * u * u / h2
        d2w = -12.0 * u * (1.0 - 3.0 * q) / h2
    elif kind == MONAGHAN:
        if q < 0.5:
            w = 0.5 - 3.0 * q * q + 3.0 * q * q * q
            dw_r = (-6.0 + 9.0 * q) / h2
            d2w = (-6.0 + 18.0 * q) / h2
        else:
            w = u * u * u
            dw_r = -3.0 * u * u / (q * h2)
            d2w = 6.0 * u / h2
    elif kind == WENDLAND_C2:
        u3 = u * u * u
        w = (1.0 + 4.0 * q) * u3 * u
        dw_r = -20.0 * u3 / h2
        d2w = 20.0 * u * u * (4.0 * q - 1.0) / h2
    else:  # WENDLAND_C4
        u4 = u * u * u * u
        w = (1.0 + 6.0 * q + 35.0 / 3.0 * q * q) * u4 * u * u
        dw_r = -56.0 / 3.0 * u4 * u * (1.0 + 5.0 * q) / h2
        d2w = -56.0 / 3.0 * u4 * (1.0 + 4.0 * q - 35.0 * q * q) / h2
    return norm * w, norm * dw_r, norm * d2w


@numba.njit(cache=True, inline="always")
def kernel_third(kind, norm, h, r):
    """(w', w'', w''') at distance r: the true radial derivatives, for the density-derivative forces."""
    q = r / h
    if q >= 1.0:
        return 0.0, 0.0, 0.0
    u = 1.0 - q
    h2 = h * h
    h3 = h2 * h
    if kind == LUCY:
        dw = -12.0 * q * u * u / h
        d2w = -12.0 * u * (1.0 - 3.0 * q) / h2
        d3w = 24.0 * (2.0 - 3.0 * q) / h3
    elif kind == MONAGHAN:
        if q < 0.5:
            dw = (-6.0 + 9.0 * q) * q / h
            d2w = (-6.0 + 18.0 * q) / h2
            d3w = 18.0 / h3
        else:
            dw = -3.0 * u * u / h
            d2w = 6.0 * u / h2
            d3w = -6.0 / h3
    elif kind == WENDLAND_C2:
        dw = -20.0 * q * u * u * u / h
        d2w = 20.0 * u * u * (4.0 * q - 1.0) / h2
        d3w = 120.0 * u * (1.0 - 2.0 * q) / h3
    else:  # WENDLAND_C4
        u3 = u * u * u
        dw = -56.0 / 3.0 * q * u3 * u * u * (1.0 + 5.0 * q) / h
        d2w = -56.0 / 3.0 * u3 * u * (1.0 + 4.0 * q - 35.0 * q * q) / h2
        d3w = 560.0 * q * u3 * (3.0 - 7.0 * q) / h3
    return norm * dw, norm * d2w, norm * d3w


@numba.njit(cache=True)
def evaluate(kind, norm, h, r):
    """Vectorised (w, w', w'') over an array of distances (for tests, plots and 1D profiles)."""
    n = r.size
    w = np.empty(n)
    dw = np.empty(n)
    d2w = np.empty(n)
    for i in range(n):
        a, b, c = kernel(kind, norm, h, abs(r[i]))
        w[i] = a
        dw[i] = b * abs(r[i])
        d2w[i] = c
    return w, dw, d2w


class Kernel:
    """A weight function fixed to a dimension and support h: `w(r)`, `dw(r)`, `d2w(r)` on arrays."""

    def __init__(self, name: str, dim: int, h: float):
        if name not in KERNELS:
            raise ValueError(f"unknown kernel {name!r}; allowed: {', '.join(KERNELS)}")
        self.name, self.dim, self.h = name, int(dim), float(h)
        self.kind = KERNELS[name]
        self.norm = normalisation(self.kind, self.dim, self.h)

    def _eval(self, r):
        return evaluate(self.kind, self.norm, self.h, np.atleast_1d(np.asarray(r, dtype=np.float64)))

    def w(self, r):
        return self._eval(r)[0]

    def dw(self, r):
        return self._eval(r)[1]

    def d2w(self, r):
        return self._eval(r)[2]

    @property
    def w0(self) -> float:
        return float(self.w(0.0)[0])
