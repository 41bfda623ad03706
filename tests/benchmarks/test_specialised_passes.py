"""The speed-ups of spam.passes and spam.neighbours change no result: the specialised 2D isotropic force loop gives
the general loop's accelerations and energy rates to the bit, with and without heat flux and shear."""

import numpy as np
import pytest

from spam import passes
from spam.kernels import KERNELS, normalisation
from spam.neighbours import CellList, wrap

H = 2.7
L = np.array([21.0, 17.0])


def _state(seed):
    rng = np.random.default_rng(seed)
    n = 300
    x = wrap(rng.uniform(0.0, 1.0, (n, 2)) * L, np.zeros(2), np.array([True, True]), L)
    return x, rng.normal(0.0, 0.5, (n, 2)), rng.uniform(0.5, 1.5, n), rng.normal(0.0, 0.1, (n, 2))


@pytest.mark.parametrize("kernel", ["lucy", "wendland_c4"])
@pytest.mark.parametrize("heat", [False, True])
@pytest.mark.parametrize("shear_rate", [0.0, 0.05])
def test_isotropic_2d_loop_equals_general_loop(kernel, heat, shear_rate):
    x, v, mass, q = _state(3)
    n = len(x)
    periodic = np.array([True, True])
    nb, count = CellList(2, H, [0.0, 0.0], L, periodic).build(x, n)
    kind, norm = KERNELS[kernel], normalisation(KERNELS[kernel], 2, H)
    rho = np.empty(n)
    passes.density(x, mass, np.zeros(0), nb, count, (kind, norm, H, periodic, L), rho)
    s_iso = -(rho * rho / 2) / (rho * rho)
    q = q if heat else np.zeros((0, 0))
    z1, z3 = np.zeros(0), np.zeros((0, 0, 0))

    def forces(virial):  # asking for the virial takes the general loop; its absence the specialised one
        acc, e_dot = np.empty((n, 2)), np.empty(n)
        passes.forces((x, v, mass, rho, s_iso, z3, q, np.ones(n)), (nb, count), (kind, norm, H, periodic, L),
                      shear_rate, (0.0, 0.0, 0.0, 1.0, np.zeros(0, dtype=np.bool_), z1, 4.0, 1.0), acc, e_dot, z1, z1,
                      virial)
        return acc, e_dot

    acc_fast, e_dot_fast = forces(z3)
    acc_general, e_dot_general = forces(np.empty((n, 2, 2)))
    assert np.abs(acc_fast).max() > 1e-3 and np.abs(e_dot_fast).max() > 1e-4
    assert np.array_equal(acc_fast, acc_general)
    assert np.array_equal(e_dot_fast, e_dot_general)
