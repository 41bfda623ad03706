"""What a SPAM run is measured by against the grid: its fields interpolated onto the grid's nodes (the f0 average
of book 4.6, images and wall particles included), the field errors, the kinetic-energy and Nusselt measures and
the energy budget; and the start from the grid's steady state."""

from __future__ import annotations

import numpy as np

from comparisons.rayleigh_benard.reference import GridReference
from comparisons.rayleigh_benard.scaling import H0, M0


def from_grid(grid: GridReference):
    """A SPAM state factory: the grid's steady state on the particles. The lattice is stretched onto the grid's
    density (a uniform lattice would start far from hydrostatic balance: the convecting core is nearly isothermal,
    so its density falls with height), then each particle takes the grid's velocity and temperature there."""
    from spam.solver import initial_state

    def factory(scene):
        y, model, rates = initial_state(scene)
        lower, upper = np.asarray(scene.domain.lower), np.asarray(scene.domain.upper)
        s = H0 / (upper[1] - lower[1])
        n, D = model.n_mobile, model.dim
        x = y[:n, :D] * s
        y[:n, 0], y[:n, 1] = (c / s for c in stretch_to_density(grid, x[:, 0], x[:, 1]))
        return grid_values_on(y, rates, grid, s), model, rates

    return factory


def grid_values_on(y, rates, grid: GridReference, scale: float) -> np.ndarray:
    """A copy of state `y` whose particles carry the grid's velocity and temperature at their positions (`scale`
    the book length of one of the run's); the positions and every other column unchanged."""
    m = rates.m
    n, D = m.n_mobile, m.dim
    y = y.copy()
    f = grid.on_grid(y[:n, :D] * scale)
    y[:n, D], y[:n, D + 1] = f["velocity_x"], f["velocity_y"]
    rates.internal_energy(y)[:n] = f["temperature"] * m.cv
    return y


def sampling_floor(rates, y, t: float, grid: GridReference, scale: float) -> dict:
    """The field errors of the measure itself on this arrangement: the grid's own fields put on the particles
    (`grid_values_on`), then averaged back onto the nodes by the same f0 average, images included. What is left
    is the smoothing error of the kernel at this h (of order (kh)^2) and the arrangement's sampling noise: the
    smallest velocity, temperature and smoothed-KE errors that any SPAM dynamics can show on these particles."""
    from spam.interpolation import ParticleSampler

    ideal = ParticleSampler(rates, grid_values_on(y, rates, grid, scale), t)
    errors = compare_fields(spam_on_grid(ideal, grid, scale), grid)
    return {f"{name}_floor": errors[name] for name in ("velocity_l2", "temperature_l2", "ke_field_error")}


def stretch_to_density(grid: GridReference, x, y):
    """A uniform lattice (book units) moved onto the grid's density (a Knothe-Rosenblatt map): columns move so
    that the mass left of each equals the grid's, then heights within each column so that the mass below each
    point equals the grid column's. Returns the new (x, y)."""
    g = grid.model.grid
    rho = grid.model.split(grid.state)[0]  # zone densities, (ny, nx)
    x_edges = g.lower[0] + g.dx * np.arange(g.nx + 1)
    y_edges = g.lower[1] + g.dy * np.arange(g.ny + 1)
    columns = np.concatenate([[0.0], np.cumsum(rho.sum(axis=0))])
    x_new = np.interp((x - g.lower[0]) / g.width, columns / columns[-1], x_edges)
    below = np.concatenate([np.zeros((1, g.nx)), np.cumsum(rho, axis=0)])
    below /= below[-1]
    fraction = (y - g.lower[1]) / g.height
    y_new = np.empty_like(y)
    for column in np.unique(x_new):  # a loop over lattice columns, each a vectorised inversion
        on = x_new == column
        i = min(int((column - g.lower[0]) / g.dx), g.nx - 1)
        y_new[on] = np.interp(fraction[on], below[:, i], y_edges)
    return x_new, y_new


def spam_on_grid(sampler, grid: GridReference, scale: float):
    """SPAM (vx, vy, T) f0-averaged onto the grid's nodes, images and wall particles included: `sampler` is the
    run's `Result.on_grid` (or a `spam.interpolation.ParticleSampler` of a stored state), `scale` the book length
    of one of the run's."""
    gx, gy = grid.nodes()
    f = sampler(np.column_stack([gx.ravel(), gy.ravel()]) / scale)
    return [f[name].reshape(gx.shape) for name in ("velocity_x", "velocity_y", "temperature")]


def compare_fields(spam_fields, grid: GridReference) -> dict:
    """Relative L2 velocity error |v_s - v_g| / |v_g| and RMS temperature error / Delta T over the nodes, and the
    kinetic energy of the smoothed SPAM flow by the grid's own formula (grid density, SPAM velocities): unlike the
    particles' KE it leaves out the particle-scale velocity noise."""
    vx, vy, T = grid.fields()
    sx, sy, sT = spam_fields
    dT = grid.final.get("delta_T", 1.0)
    rho, _, _, e, _ = grid.model.split(grid.state)
    smooth = grid.model.diagnostics(grid.model.pack(rho, sx, sy, e), 1.0)["kinetic_energy"] / grid.final["mass"]
    return {"velocity_l2": float(np.sqrt(np.sum((sx - vx) ** 2 + (sy - vy) ** 2) / np.sum(vx ** 2 + vy ** 2))),
            "temperature_l2": float(np.sqrt(np.mean((sT - T) ** 2)) / dT),
            "ke_field_book": float(smooth * M0), "ke_field_error": float(smooth / grid.ke_per_mass - 1.0),
            "roll_shift": roll_shift(sy, grid), "velocity_l2_aligned": aligned_velocity_l2(sx, sy, grid)}


def roll_centres(vy, x) -> np.ndarray:
    """The rolls' centres at mid-height: the sign changes of the vertical velocity `vy` along the node row `x`
    (linear between nodes), leaving out the side walls' own zeros. Between two rolls v_y is largest (the rising or
    falling plume); it vanishes at a roll's eye, where v_x is small too."""
    i = np.flatnonzero(np.sign(vy[:-1]) * np.sign(vy[1:]) < 0)
    at = x[i] - vy[i] * (x[i + 1] - x[i]) / (vy[i + 1] - vy[i])
    return at[(at > x[0] + 2.0) & (at < x[-1] - 2.0)]


def mid_height_row(y) -> int:
    """The node row nearest mid-height, of a grid's node heights `y` (rows x columns)."""
    return int(np.argmin(np.abs(y[:, 0] - 0.5 * (y[0, 0] + y[-1, 0]))))


def _centres(vy_spam, grid: GridReference):
    """(SPAM's, the grid's) roll centres at mid-height."""
    gx, gy = grid.nodes()
    mid = mid_height_row(gy)
    return roll_centres(vy_spam[mid], gx[mid]), roll_centres(grid.fields()[1][mid], gx[mid])


def warped_flow(grid: GridReference, centres) -> list[np.ndarray]:
    """The grid's (vx, vy, T) at its nodes with its roll centres moved onto `centres` (the mid-height row's): x is
    mapped piecewise linearly (walls fixed, each grid roll centre onto its new place) and the grid's stream function
    and temperature carried along, psi(x, y) = psi_g(x_g(x), y), so v_x is unchanged and v_y scales by dx_g/dx."""
    gx, gy = grid.nodes()
    knots, knots_grid = ([gx[0, 0], *b, gx[0, -1]] for b in (centres, _centres(grid.fields()[1], grid)[1]))
    x_grid = np.interp(gx, knots, knots_grid)
    piece = np.clip(np.searchsorted(knots, gx, side="right") - 1, 0, len(knots) - 2)
    stretch = (np.diff(knots_grid) / np.diff(knots))[piece]  # dx_g/dx on each piece
    f = grid.on_grid(np.column_stack([x_grid.ravel(), gy.ravel()]))
    return [f["velocity_x"].reshape(gx.shape), f["velocity_y"].reshape(gx.shape) * stretch,
            f["temperature"].reshape(gx.shape)]


def aligned_velocity_l2(vx_spam, vy_spam, grid: GridReference) -> float:
    """The velocity L2 error against the grid's flow with its rolls moved onto SPAM's centres (`warped_flow`): what
    is left is the error that the rolls' position does not explain; NaN when the numbers of rolls differ."""
    ours, theirs = _centres(vy_spam, grid)
    if ours.size != theirs.size:
        return float("nan")
    wx, wy, _ = warped_flow(grid, ours)
    vx, vy, _ = grid.fields()
    return float(np.sqrt(np.sum((vx_spam - wx) ** 2 + (vy_spam - wy) ** 2) / np.sum(vx ** 2 + vy ** 2)))


def roll_shift(vy_spam, grid: GridReference) -> float:
    """The mean distance (book lengths) between the SPAM flow's and the grid's roll centres at mid-height; NaN
    when the two flows have different numbers of rolls. A shift of 1 alone is a velocity L2 error of 3.4 % on the
    book's box (tested)."""
    ours, theirs = _centres(vy_spam, grid)
    return float(np.mean(np.abs(ours - theirs))) if ours.size == theirs.size else float("nan")


def last_fifth(times, t_end: float):
    """Which of `times` lie in the last fifth of a run ending at `t_end` (to round-off: a snapshot on 0.8 t_end
    belongs to it)."""
    return np.asarray(times) >= 0.8 * t_end * (1.0 - 1e-9)


def window_measures(rates, states, grid: GridReference, scale: float) -> dict:
    """The field errors of the time mean over the states (time, y) of the run's last fifth, each f0-averaged onto
    the grid's nodes, and how far the snapshots stray from that mean (RMS over the snapshots, relative to the
    grid's |v|): a flow that is steady on its own particles has a small `velocity_fluctuation`, and then the mean's
    error is its systematic difference from the grid, free of the particles' noise and of unsteadiness."""
    from spam.interpolation import ParticleSampler

    field_sets = [spam_on_grid(ParticleSampler(rates, y, t), grid, scale) for t, y in states]
    mean = [np.mean([f[i] for f in field_sets], axis=0) for i in range(3)]
    vx, vy, _ = grid.fields()
    spread = np.mean([np.sum((f[0] - mean[0]) ** 2 + (f[1] - mean[1]) ** 2) for f in field_sets])
    errors = compare_fields(mean, grid)
    return {**{f"{name}_mean": errors[name] for name in ("velocity_l2", "temperature_l2", "ke_field_error",
                                                          "roll_shift", "velocity_l2_aligned")},
            "velocity_fluctuation": float(np.sqrt(spread / np.sum(vx ** 2 + vy ** 2))),
            "window_snapshots": len(field_sets)}


def kinetic_energy_measures(t_book, ke, grid: GridReference, start: str) -> dict:
    """The particles' kinetic energy (book units, its history `ke` at book times `t_book`) against the grid's:
    at the same book time (the steady value when started from the grid), against the grid's Richardson limit once
    the grid is steady, its drift over the last fifth of the run and the RMS distance of the histories."""
    history = np.full_like(ke, grid.ke_book) if start == "grid" else \
        np.interp(t_book, grid.time, grid.ke_history_book)
    grid_steady = start == "grid" or t_book[-1] >= grid.final.get("steady_at", float("inf"))
    tail = last_fifth(t_book, t_book[-1])
    return {"ke_book": float(ke[-1]), "ke_error": float(ke[-1] / history[-1] - 1.0),
            "ke_error_converged": float(ke[-1] / grid.ke_limit - 1.0) if grid_steady else float("nan"),
            "ke_drift": float((ke[-1] - ke[tail][0]) / grid.ke_book),
            "ke_history_difference": float(np.sqrt(np.mean((ke - history) ** 2)) / grid.ke_book)}


def wall_measures(series: dict, tail) -> dict:
    """Nusselt numbers of floor and ceiling (the means over the `tail` of the run of the series the solver
    records) and the energy budget: heat in and out, the work of gravity and of the walls, its residual."""
    from spam.diagnostics import energy_budget

    budget = energy_budget(series)
    return {"nusselt_bottom": float(np.mean(np.asarray(series["nusselt_bottom"])[tail])),
            "nusselt_top": float(np.mean(np.asarray(series["nusselt_top"])[tail])),
            "energy_change": budget["energy_change"], "heat_in": budget["heat_y_lower"],
            "heat_out": -budget["heat_y_upper"], "gravity_work": budget["gravity_work"],
            "wall_work": sum(v for k, v in budget.items() if k.startswith("work_")),
            "budget_residual": budget["residual"] / max(abs(budget["heat_y_lower"]), 1e-300),
            "mass_drift": float(series["mass"][-1] / series["mass"][0] - 1.0)}
