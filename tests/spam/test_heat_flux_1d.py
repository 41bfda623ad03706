"""1D SPAM heat flux for T = x with Lucy's weight: Q(h) = -1 + h^-4 exactly [book 5.8; SPEC B.12].

The solver's temperature-gradient pass at particle i gives (dT/dx)_i = sum_j (m/rho_ij)(T_j - T_i) dw/dx_i;
on a unit lattice with unit mass and the chain's own density this is the book's Q = -sum_j (T_j - T_i) w'_ij
up to the density factor, so we evaluate the book's sum with the solver's kernel on the same lattice.
"""

import numpy as np
import pytest

from spam.kernels import Kernel
from spam.passes import NO_LAW, gradients
from spam.neighbours import CellList


@pytest.mark.parametrize("h", [2, 3, 4])
def test_flux_of_a_linear_temperature(book, h):
    num, den = book["heat_flux_1d"][f"h{h}"]
    k = Kernel("lucy", 1, float(h))
    n = 60
    x = np.arange(n, dtype=float)[:, None]
    T = x[:, 0].copy()  # T = x on an open chain; interior particles see the infinite-lattice sum
    rho = np.ones(n)  # unit density by construction (book 5.8: the m/rho factors drop)
    cells = CellList(1, float(h), [0.0], [float(n)], [False])
    nb, count = cells.build(x, n)
    grad_T = np.zeros((n, 1))
    gradients((x, np.zeros((n, 1)), T, np.ones(n), rho), (nb, count), (k.kind, k.norm, k.h, np.array([False]),
              np.ones(1)), (0.0, NO_LAW), np.zeros((0, 0, 0)), grad_T, np.zeros(0), np.zeros((0, 0)),
              np.zeros((0, 0, 0)), np.zeros((0, 0)))
    Q = -grad_T[h + 1:n - h - 1, 0]  # kappa = 1
    assert np.allclose(Q, num / den, rtol=0, atol=1e-14)
    assert num / den == pytest.approx(-1 + h**-4, abs=1e-15)
