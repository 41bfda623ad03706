"""A decaying viscous shear mode v_x = A sin(pi y/H) between the no-slip walls, against its analytic rate.

For the staggered scheme (book 2.12) the mode is an exact eigenvector with rate nu (2/dy^2)(1 - cos(pi dy/H)); the
continuum rate is nu (pi/H)^2, reached at second order in dy.
"""

import numpy as np
import pytest

from continuum.fd.grid import Grid
from continuum.fd.model import Model
from continuum.fd.rk4 import rk4_step

NU = 0.4
HEIGHT = 20.0
AMPLITUDE = 1e-4


def measured_rate(ny: int) -> float:
    grid = Grid(2 * ny, ny, (0.0, 0.0), (2 * HEIGHT, HEIGHT), periodic=True)
    model = Model(grid, nu=NU, diffusivity=NU)
    x, y = grid.node_coordinates()
    vx = AMPLITUDE * np.sin(np.pi * y / HEIGHT)
    state = model.pack(np.ones(grid.zone_shape), vx, np.zeros_like(vx), np.ones_like(vx))
    continuum = NU * (np.pi / HEIGHT) ** 2
    t_end = 1.0 / continuum
    dt = 0.5 * min(model.stable_dt(state).values())
    n = int(np.ceil(t_end / dt))
    dt = t_end / n
    for k in range(n):
        state = rk4_step(model.rates, state, k * dt, dt)
    vx_end = model.split(state)[1]
    mid = ny // 2
    return -np.log(vx_end[mid, 0] / vx[mid, 0]) / t_end


def discrete_rate(ny: int) -> float:
    dy = HEIGHT / ny
    return NU * 2.0 / dy ** 2 * (1.0 - np.cos(np.pi * dy / HEIGHT))


@pytest.mark.parametrize("ny", [10, 20, 40])
def test_shear_mode_decays_at_the_discrete_rate(ny):
    assert measured_rate(ny) == pytest.approx(discrete_rate(ny), rel=1e-5)


def test_shear_mode_rate_converges_at_second_order():
    continuum = NU * (np.pi / HEIGHT) ** 2
    errors = [abs(measured_rate(ny) - continuum) for ny in (10, 20, 40)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 2.0) < 0.05), orders
