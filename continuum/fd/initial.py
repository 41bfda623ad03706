"""Initial states of book 2.12 (SPEC B.6.7) and Figure 6.1: roll velocities, linear temperature, base density."""

from __future__ import annotations

import numpy as np

from continuum.fd.grid import Grid
from spam.core.initial_fields import ROLLS, roll_velocity as shared_rolls  # noqa: F401  (ROLLS: the scene choices)


def roll_velocity(grid: Grid, pattern: str, amplitude: float) -> tuple[np.ndarray, np.ndarray]:
    """The roll pattern of book 2.12 (`spam.core.initial_fields.roll_velocity`, shared with the particles) at the nodes,
    with the wall nodes (and rigid side-wall nodes) exactly at rest."""
    x, y = grid.node_coordinates()
    vx, vy = shared_rolls(x, y, grid.lower, grid.upper, pattern, amplitude, grid.periodic)
    vx[[0, -1], :] = 0.0
    vy[[0, -1], :] = 0.0
    if not grid.periodic:
        vx[:, [0, -1]] = 0.0
        vy[:, [0, -1]] = 0.0
    return vx, vy


def linear_temperature(grid: Grid, t_bottom: float, t_top: float) -> np.ndarray:
    """T (= e) at the nodes, linear between the wall temperatures."""
    _, y = grid.node_coordinates()
    s = (y - grid.lower[1]) / grid.height
    return t_bottom + (t_top - t_bottom) * s


def uniform_density(grid: Grid, mean: float) -> np.ndarray:
    return np.full(grid.zone_shape, float(mean))


def hydrostatic_density(grid: Grid, e_nodes: np.ndarray, g_y: float, mean: float) -> np.ndarray:
    """Zone densities in exact discrete hydrostatic balance with the nodal energies (ideal gas, P = rho e).

    At node row j the scheme balances (P_{j+1/2} - P_{j-1/2})/dy = g_y (rho_{j+1/2} + rho_{j-1/2})/2, so
    rho_{j+1/2} = rho_{j-1/2} (e_{j-1/2} + g_y dy/2)/(e_{j+1/2} - g_y dy/2), rows scaled to the given mean.
    Exact for laterally uniform e; with g = Delta T / H and linear T it is uniform (SPEC B.6.4).
    """
    e_zone = grid.zone_average(e_nodes).mean(axis=1)
    half = 0.5 * g_y * grid.dy
    ratio = (e_zone[:-1] + half) / (e_zone[1:] - half)
    rows = np.concatenate([[1.0], np.cumprod(ratio)])
    rows *= mean / rows.mean()
    return np.repeat(rows[:, None], grid.nx, axis=1)
