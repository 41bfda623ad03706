"""Particle-to-grid f0 averages [book 3.5, 4.6]: exact for constants, and for linear fields at symmetric points."""

import numpy as np

from spam.interpolation import to_grid
from spam.kernels import Kernel
from spam.lattices import square


def test_constant_and_linear_fields_on_a_lattice():
    x = square([30, 30], 1.0, origin=[0.5, 0.5])
    k = Kernel("lucy", 2, 3.0)
    gx, gy = np.meshgrid(np.arange(8.0, 22.0, 1.0), np.arange(8.0, 22.0, 1.0))  # cell corners: symmetric points
    points = np.column_stack([gx.ravel(), gy.ravel()])
    f, rho = to_grid(points, x, np.full(len(x), 2.5), k)
    assert np.allclose(f, 2.5, rtol=0, atol=1e-14)
    f, _ = to_grid(points, x, 1.0 + 0.3 * x[:, 0] - 0.2 * x[:, 1], k)
    assert np.allclose(f, 1.0 + 0.3 * points[:, 0] - 0.2 * points[:, 1], atol=1e-12)
    assert np.allclose(rho, rho[0]) and abs(rho[0] - 1.0) < 5e-3  # unit-density lattice


def test_periodic_wrap_of_the_grid_average():
    x = square([12, 12], 1.0, origin=[0.5, 0.5])
    k = Kernel("lucy", 2, 3.0)
    f, rho = to_grid(np.array([[0.0, 0.0], [12.0, 6.0]]), x, np.ones(len(x)), k, lower=[0, 0], upper=[12, 12],
                     periodic=[True, True])
    assert np.allclose(f, 1.0) and rho[0] == rho[1]
