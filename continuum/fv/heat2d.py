"""A decaying 2D heat mode with FiPy and with the FD solver's conduction operator, against the analytic decay.

T = T0 + A cos(2 pi x/W) sin(pi y/H) between walls held at T0, periodic in x: T - T0 decays at
lambda = D [(2 pi/W)^2 + (pi/H)^2]. FiPy: cell-centred finite volumes, Crank-Nicolson in time. FD: the book 2.12 scheme
(zone-centred heat flux from face-averaged gradients, node divergences, RK4) with the fluid held at rest, so that the
energy equation reduces to rho de/dt = div(kappa grad T); its exact discrete rate is
D [(4/dx^2) sin^2(kx dx/2) cos^2(ky dy/2) + (4/dy^2) sin^2(ky dy/2) cos^2(kx dx/2)].
"""

from __future__ import annotations

import numpy as np

from continuum.fd.grid import Grid
from continuum.fd.model import Model
from continuum.fd.rk4 import rk4_step

WIDTH, HEIGHT, T0, AMPLITUDE = 40.0, 20.0, 1.0, 0.1


def wavenumbers() -> tuple[float, float]:
    return 2.0 * np.pi / WIDTH, np.pi / HEIGHT


def analytic_rate(D: float) -> float:
    kx, ky = wavenumbers()
    return D * (kx ** 2 + ky ** 2)


def fd_discrete_rate(D: float, nx: int, ny: int) -> float:
    kx, ky = wavenumbers()
    dx, dy = WIDTH / nx, HEIGHT / ny
    return D * (4.0 / dx ** 2 * np.sin(kx * dx / 2) ** 2 * np.cos(ky * dy / 2) ** 2
                + 4.0 / dy ** 2 * np.sin(ky * dy / 2) ** 2 * np.cos(kx * dx / 2) ** 2)


def _mode(x, y):
    kx, ky = wavenumbers()
    return AMPLITUDE * np.cos(kx * x) * np.sin(ky * y)


def _rate_from(t, x, y, T):
    """Decay rate from the projection of T - T0 on the mode at time t."""
    shape = _mode(x, y)
    return -np.log(np.sum((T - T0) * shape) / np.sum(shape * shape)) / t


def fd_rate(D: float, nx: int, ny: int) -> float:
    """Measured decay rate with the FD conduction operator (fluid at rest), RK4 to t = 1/lambda."""
    grid = Grid(nx, ny, (0.0, 0.0), (WIDTH, HEIGHT), periodic=True)
    model = Model(grid, diffusivity=D)
    x, y = grid.node_coordinates()
    zero = np.zeros_like(x)
    state = model.pack(np.ones(grid.zone_shape), zero, zero, T0 + _mode(x, y))

    def at_rest(s, t):
        out = model.rates(s, t)
        drho, dvx, dvy, _, _ = model.split(out)
        drho[:] = dvx[:] = dvy[:] = 0.0
        return out

    t_end = 1.0 / analytic_rate(D)
    n = int(np.ceil(t_end / (0.2 * min(grid.dx, grid.dy) ** 2 / D)))
    dt = t_end / n
    for k in range(n):
        state = rk4_step(at_rest, state, k * dt, dt)
    return _rate_from(t_end, x, y, model.split(state)[3])


def fipy_rate(D: float, nx: int, ny: int, steps: int = 100) -> float:
    """Measured decay rate with FiPy (Crank-Nicolson) to t = 1/lambda."""
    from fipy import CellVariable, DiffusionTerm, ExplicitDiffusionTerm, PeriodicGrid2DLeftRight, TransientTerm

    mesh = PeriodicGrid2DLeftRight(dx=WIDTH / nx, dy=HEIGHT / ny, nx=nx, ny=ny)
    x, y = (np.asarray(c) for c in mesh.cellCenters)
    T = CellVariable(mesh=mesh, value=T0 + _mode(x, y))
    T.constrain(T0, mesh.facesTop | mesh.facesBottom)
    eq = TransientTerm() == 0.5 * DiffusionTerm(coeff=D) + 0.5 * ExplicitDiffusionTerm(coeff=D)
    t_end = 1.0 / analytic_rate(D)
    for _ in range(steps):
        eq.solve(var=T, dt=t_end / steps)
    return _rate_from(t_end, x, y, np.asarray(T.value))
