"""Initial states of book 2.12 (SPEC B.6.7) and Figure 6.1: roll velocities, linear temperature, base density."""

from __future__ import annotations

import numpy as np

from continuum.fd.grid import Grid

ROLLS = ("two_roll", "four_roll", "rest")


def roll_velocity(grid: Grid, pattern: str, amplitude: float) -> tuple[np.ndarray, np.ndarray]:
    """v_x = A sin(n k x) sin(k' y), v_y = A cos(m k x) cos(k' y/2), origin at the box centre, k = 2 pi/W, k' = 2 pi/H.

    Two rolls: n = 1 and m = 3/2 with rigid sides (the book's form), m = 1 with periodic sides; four rolls: n = m = 2
    (periodic). Every component vanishes on the top and bottom walls, and on rigid side walls.
    """
    x, y = grid.node_coordinates()
    xc = x - 0.5 * (grid.lower[0] + grid.upper[0])
    yc = y - 0.5 * (grid.lower[1] + grid.upper[1])
    k = 2.0 * np.pi / grid.width
    ky = 2.0 * np.pi / grid.height
    if pattern == "rest" or amplitude == 0.0:
        return np.zeros_like(x), np.zeros_like(x)
    n, m = {"two_roll": (1.0, 1.0 if grid.periodic else 1.5), "four_roll": (2.0, 2.0 if grid.periodic else 2.5)}[
        pattern]
    vx = amplitude * np.sin(n * k * xc) * np.sin(ky * yc)
    vy = amplitude * np.cos(m * k * xc) * np.cos(0.5 * ky * yc)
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
