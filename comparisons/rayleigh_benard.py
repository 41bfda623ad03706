"""SPAM against the finite-difference grid on the Rayleigh-Benard problem of book 5.10 (Figs. 5.10-5.12).

One physical problem: a 2:1 box, Ra = 40 000 in the book's definition, Pr = 1, Delta T = 1, g H = 1, ideal gas.
The book refines a particle calculation by enlarging it (book 2.12, 5.10): unit lattice spacing, N = 2 n^2
particles in a 2n x n box, H = n, g = 1/H, nu = D_T = H/200. Velocities, temperatures and the kinetic energy per
unit mass are then unchanged and lengths and times grow like H, so the steps to a given number of roll turnovers
grow like N^(1/2) and a run's cost like N^(3/2). Every result is reported in the book's units, the 100 x 50 box of
the 5000-particle scene (H0 = 50): positions x H0/H, times t H0/H, kinetic energies (KE/M) x M0.

The grid reference is the 2.12 finite-difference solver on the book's 100 x 50 box run to its steady state, at a
resolution whose own error is known from its convergence study (data/reference/book-5.10-fd-converged.json).
"""

from __future__ import annotations

import json
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from spam.core.result import read_result, scene_name
from spam.core.result.provenance import REPO, code_version
from comparisons.convergence import observed_order, verdict

SCENES = REPO / "data" / "scenes"
WALLS = ("dynamic", "static", "fixed")
SIDES = ("rigid", "periodic")
H0 = 50.0  # height of the book's 100 x 50 box
M0 = 5000.0  # its mass (unit density)
#: default particle numbers of each sweep, and the smoothing lengths in lattice spacings
SWEEPS = {"N": dict(N=(1250, 5000, 20000), h=(3.0,)), "h": dict(N=(5000,), h=(2.0, 2.5, 3.0, 4.0)),
          "joint": dict(N=(1250, 5000, 20000), h=None)}
JOINT_H = 3.0  # h/dx at N = 5000 on the joint path; h/dx grows like N^(1/4), neighbours like N^(1/2)
COLUMNS = ("scene", "solver", "remedy", "integrator", "walls", "sides", "start", "N", "h_dx", "neighbours", "t_book",
           "steps", "dt",
           "ke_book", "ke_error", "ke_error_converged", "ke_field_book", "ke_field_error", "ke_drift",
           "ke_history_difference", "velocity_l2", "temperature_l2", "nusselt_bottom", "nusselt_top",
           "energy_change", "heat_in", "heat_out", "gravity_work", "wall_work", "budget_residual", "mass_drift",
           "zeroth_moment", "first_moment", "wall_seconds", "particle_updates_per_second", "git")


# ---- the problem at each size --------------------------------------------------------------------

def box_height(N: int) -> int:
    """n of the 2n x n lattice nearest to N particles."""
    return max(2, int(round(math.sqrt(N / 2.0))))


def spam_scene(N: int, h_dx: float, walls: str = "dynamic", sides: str = "rigid", dt: float = 0.2,
               t_book: float = 1000.0, every_book: float = 1.0, T_floor: float | None = None, remedy: str = "book",
               integrator: str = "rk4"):
    """The book 5.10 scene scaled to N particles (book scaling, see the module docstring); `T_floor` bounds the
    image temperatures of the mirror walls from below (the remedy for the dynamic mirror's negative images);
    `remedy` names the particle scheme (spam/remedies.py), `integrator` the time.integrator."""
    from comparisons.solvers import load_scene
    from spam.remedies import remedy_overrides

    if walls not in WALLS:
        raise ValueError(f"walls = {walls!r}: expected one of {', '.join(WALLS)}")
    if sides not in SIDES:
        raise ValueError(f"sides = {sides!r}: expected one of {', '.join(SIDES)}")
    n = box_height(N)
    s = n / H0
    base = load_scene(SCENES / f"book-5.10-rayleigh-benard-spam-{walls}.toml")
    nu, D = base.effects.viscosity.nu * s, base.effects.heat_conduction.D_T * s
    g = base.effects.gravity.g[1] / s
    overrides = [f"domain.upper=[{2.0 * n}, {float(n)}]", f"initial.counts=[{2 * n}, {n}]", f"resolution.h={h_dx}",
                 f"effects.viscosity.nu={nu}", f"effects.heat_conduction.D_T={D}", f"effects.gravity.g=[0.0, {g}]",
                 f"time.dt={dt}", f"time.integrator={integrator}", f"time.t_end={t_book * s}",
                 f"output.every={max(1, int(round(every_book * s / dt)))}",
                 "output.snapshots=0", f"scene.name=rb-{walls}-{sides}-N{2 * n * n}-h{h_dx:g}-{remedy}"]
    overrides += remedy_overrides(remedy, base.effects.keys())
    if sides == "periodic":
        overrides.append("boundaries.x=periodic")
    if T_floor is not None:
        overrides += [f"boundaries.y_lower.T_floor={T_floor}", f"boundaries.y_upper.T_floor={T_floor}"]
    return load_scene(SCENES / f"book-5.10-rayleigh-benard-spam-{walls}.toml", overrides)


def joint_h(N: int) -> float:
    """h/dx on the joint path: JOINT_H at N = 5000, growing like N^(1/4) (neighbours like N^(1/2))."""
    return round(JOINT_H * (N / 5000.0) ** 0.25, 3)


# ---- the grid reference ------------------------------------------------------------------------

@dataclass
class GridReference:
    """The steady finite-difference solution on the book's box: nodes, fields, history, cost."""

    sides: str
    nx: int
    ny: int
    model: object
    state: np.ndarray
    time: np.ndarray
    kinetic: np.ndarray
    final: dict
    wall_seconds: float
    converged: dict = field(default_factory=dict)

    def nodes(self):
        return self.model.grid.node_coordinates()

    def fields(self):
        """(vx, vy, T) at the nodes."""
        rho, vx, vy, e, _ = self.model.split(self.state)
        return vx, vy, e

    def sample(self, points):
        """Bilinear (vx, vy, T) at points (book units) [used to start particles from the grid state]."""
        from scipy.interpolate import RegularGridInterpolator

        g = self.model.grid
        xs = g.lower[0] + g.dx * np.arange(g.nx + 1)
        ys = g.lower[1] + g.dy * np.arange(g.ny + 1)
        pts = np.column_stack([np.clip(points[:, 1], ys[0], ys[-1]), np.clip(points[:, 0], xs[0], xs[-1])])
        out = []
        for f in self.fields():
            f = np.concatenate([f, f[:, :1]], axis=1) if g.periodic else f
            out.append(RegularGridInterpolator((ys, xs), f)(pts))
        return out

    @property
    def ke_per_mass(self) -> float:
        return self.final["kinetic_energy"] / self.final["mass"]


def converged_reference(sides: str) -> dict:
    """The convergence study's entry for the 5.10 grid (per-level rows and Richardson limits), if recorded."""
    path = REPO / "data" / "reference" / "book-5.10-fd-converged.json"
    if not path.is_file():
        return {}
    return json.loads(path.read_text())["cases"].get(f"5.10-{sides}", {})


def grid_reference(sides: str = "rigid", nx: int = 100, cache: Path | None = None, progress: bool = True):
    """Run (or load from `cache`) the grid solver from the book's initial rolls to its steady state."""
    from continuum.fd import solver
    from comparisons.solvers import load_scene

    ny = nx // 2
    scene = load_scene(SCENES / f"book-5.10-grid-{sides}.toml", [f"resolution.nx={nx}", f"resolution.ny={ny}"])
    model, _, _ = solver.build(scene)
    stored = None if cache is None else Path(cache) / f"grid-{sides}-{nx}x{ny}-{code_version()}.npz"
    if stored is not None and stored.is_file():
        data = np.load(stored, allow_pickle=False)
        final = json.loads(str(data["final"]))
        return GridReference(sides, nx, ny, model, data["state"], data["time"], data["kinetic"], final,
                             float(data["wall_seconds"]), converged_reference(sides))
    result = solver.run(scene, out_dir=None, progress=progress)
    final = {k: float(v) for k, v in result.final.items() if isinstance(v, (int, float, bool))}
    final["mass"] = float(result.series["mass"][-1])
    ref = GridReference(sides, nx, ny, model, result.state, np.asarray(result.series["time"]),
                        np.asarray(result.series["kinetic_energy"]), final, result.wall_seconds,
                        converged_reference(sides))
    if stored is not None:
        stored.parent.mkdir(parents=True, exist_ok=True)
        np.savez(stored, state=ref.state, time=ref.time, kinetic=ref.kinetic, final=json.dumps(final),
                 wall_seconds=ref.wall_seconds)
    return ref


# ---- SPAM runs ----------------------------------------------------------------------------------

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
        vx, vy, T = grid.sample(y[:n, :D] * s)
        y[:n, D], y[:n, D + 1] = vx, vy
        y[:n, rates.col_e] = T * model.cv
        return y, model, rates

    return factory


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


def particles_and_images(rates, y, t):
    """Positions, velocities and temperatures of every point a smooth-particle average sees: the particles, the
    fixed wall particles and the mirror images with the values their wall rule gives them [book 4.6, 5.10]."""
    m = rates.m
    D = m.dim
    x = rates.positions(y, t)
    v = y[:, D:2 * D]
    T = (m.gamma - 1.0) * y[:, rates.col_e]
    if rates.ghosts is None:
        return x, v, T
    return np.concatenate([x, rates.ghosts.build(x, t)]), rates.ghosts.velocity(v), rates.ghosts.temperature(T)


def average_at(points, rates, X, values):
    """f0 (mesh) average [book 4.6] of `values` carried by points X (from `particles_and_images`) at `points`."""
    from spam.interpolation import to_grid
    from spam.kernels import KERNELS, Kernel

    m = rates.m
    b = m.boundaries
    k = Kernel(next(name for name, code in KERNELS.items() if code == m.kernel), m.dim, m.h)
    lower = np.where(b.periodic, b.lower, b.lower - 3.0 * m.h)
    upper = np.where(b.periodic, b.upper, b.upper + 3.0 * m.h)
    return to_grid(points, X, values, k, lower=lower, upper=upper, periodic=b.periodic)[0]


def spam_on_grid(rates, y, t, grid: GridReference, scale: float):
    """SPAM (vx, vy, T) f0-averaged onto the grid's nodes, images and wall particles included."""
    X, V, T = particles_and_images(rates, y, t)
    gx, gy = grid.nodes()
    points = np.column_stack([gx.ravel(), gy.ravel()]) / scale
    return [average_at(points, rates, X, f).reshape(gx.shape) for f in (V[:, 0], V[:, 1], T)]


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
            "ke_field_book": float(smooth * M0), "ke_field_error": float(smooth / grid.ke_per_mass - 1.0)}


def run_spam(N: int, h_dx: float, grid: GridReference, walls="dynamic", start="grid", dt=0.2, t_book=1000.0,
             out_dir=None, progress=True, T_floor=None, remedy="book", integrator="rk4") -> dict:
    """One SPAM run against the grid: the row of the comparison table, plus its KE history (book units)."""
    from comparisons.report import git_revision
    from spam import solver
    from spam.diagnostics import energy_budget, moment_errors

    scene = spam_scene(N, h_dx, walls, grid.sides, dt, t_book, T_floor=T_floor, remedy=remedy, integrator=integrator)
    factory = from_grid(grid) if start == "grid" else solver.initial_state
    result = solver.run(scene, out_dir=out_dir, progress=progress, state_factory=factory)
    H = scene.domain.upper[1] - scene.domain.lower[1]
    scale = H0 / H
    s = result.series
    t_b = np.asarray(s["time"]) * scale
    mass = s["mass"][-1]
    ke = np.asarray(s["kinetic_energy"]) / mass * M0
    ke_grid = grid.ke_per_mass * M0
    # the history against the grid's at the same book time (a steady grid state when started from it)
    history = np.full_like(ke, ke_grid) if start == "grid" else \
        np.interp(t_b, grid.time, grid.kinetic / grid.final["mass"] * M0)
    grid_steady = start == "grid" or t_b[-1] >= grid.final.get("steady_at", float("inf"))
    tail = t_b >= 0.8 * t_b[-1]
    fields = spam_on_grid(result.rates, result.state, s["time"][-1], grid, scale)
    budget = energy_budget(s)
    # the rest state's wall heat W kappa Delta T / H, kappa = rho c_v D_T, unit mean density, c_v = 1, W = 2 H
    walls_heat = 2.0 * scene.effects.heat_conduction.D_T * grid.final.get("delta_T", 1.0)
    converged = grid.converged.get("kinetic_energy", {}).get("extrapolated", float("nan"))
    row = {
        "scene": scene.name, "solver": "spam", "remedy": remedy, "integrator": integrator, "walls": walls,
        "sides": grid.sides, "start": start,
        "N": result.model.n_mobile, "h_dx": h_dx, "neighbours": float(np.mean(s["neighbours"])),
        "t_book": float(t_b[-1]), "steps": result.resolution["steps"], "dt": dt,
        # against the grid's KE at the same time (its steady value once it is steady, or when started from it)
        "ke_book": float(ke[-1]), "ke_error": float(ke[-1] / history[-1] - 1.0),
        "ke_error_converged": float(ke[-1] / converged - 1.0) if grid_steady else float("nan"),
        # relative change of KE over the last fifth of the run: how far from steady the row still is
        "ke_drift": float((ke[-1] - ke[tail][0]) / ke_grid),
        "ke_history_difference": float(np.sqrt(np.mean((ke - history) ** 2)) / ke_grid),
        **compare_fields(fields, grid),
        **moment_errors(result.rates, result.state, s["time"][-1]),
        "nusselt_bottom": float(np.mean(np.asarray(s["heat_y_lower"])[tail]) / walls_heat),
        "nusselt_top": float(-np.mean(np.asarray(s["heat_y_upper"])[tail]) / walls_heat),
        "energy_change": budget["energy_change"], "heat_in": budget["heat_y_lower"],
        "heat_out": -budget["heat_y_upper"], "gravity_work": budget["gravity_work"],
        "wall_work": sum(v for k, v in budget.items() if k.startswith("work_")),
        "budget_residual": budget["residual"] / max(abs(budget["heat_y_lower"]), 1e-300),
        "mass_drift": float(s["mass"][-1] / s["mass"][0] - 1.0),
        "wall_seconds": result.wall_seconds,
        "particle_updates_per_second": result.counters["particle_updates_per_second"],
        "git": git_revision(),
    }
    return {"row": row, "t_book": t_b, "ke_book": ke, "fields": fields, "result": result}


def blown_up(run_dir: Path, N: int, h_dx: float, walls: str, grid: GridReference, start: str, dt: float,
             message: str, remedy: str = "book", integrator: str = "rk4") -> dict:
    """The row (and KE history to the failure) of a run that stopped on a numerical blow-up: its measures are NaN,
    `status` says where and when, and its last good state is in run_dir/fields."""
    from comparisons.report import git_revision

    run = read_result(run_dir)
    scale = H0 / box_height(N)
    s = run["series"]
    t_b = np.asarray(s["time"]) * scale
    ke = np.asarray(s["kinetic_energy"], dtype=float) / s["mass"][-1] * M0
    row = {**{c: float("nan") for c in COLUMNS}, "scene": scene_name(run),
           "solver": "spam", "remedy": remedy, "integrator": integrator, "walls": walls, "sides": grid.sides,
           "start": start, "N": rb_n(N),
           "h_dx": h_dx,
           "dt": dt, "t_book": float(t_b[-1]), "ke_book": float(ke[-1]), "wall_seconds": run["wall_seconds"],
           "status": f"blown-up: {message}", "git": git_revision()}
    return {"row": row, "t_book": t_b, "ke_book": ke}


def rb_n(N: int) -> int:
    """The particle number of the 2n x n lattice chosen for N."""
    n = box_height(N)
    return 2 * n * n


def grid_row(grid: GridReference) -> dict:
    """The grid reference as a table row: its own KE error against the Richardson limit of its study."""
    from comparisons.report import git_revision

    converged = grid.converged.get("kinetic_energy", {}).get("extrapolated", float("nan"))
    ke = grid.ke_per_mass * M0
    f = grid.final
    return {**{c: float("nan") for c in COLUMNS},
            "scene": f"book-5.10-grid-{grid.sides}", "solver": "fd", "walls": "grid", "sides": grid.sides,
            "start": "rest", "N": grid.nx * grid.ny, "h_dx": float("nan"), "neighbours": float("nan"),
            "t_book": f["time"], "steps": f["steps"], "dt": f["dt"], "ke_book": ke, "ke_error": 0.0,
            "ke_error_converged": ke / converged - 1.0, "ke_drift": 0.0, "ke_history_difference": 0.0,
            "velocity_l2": 0.0, "temperature_l2": 0.0, "ke_field_book": ke, "ke_field_error": 0.0,
            "nusselt_bottom": f["nusselt_bottom"],
            "nusselt_top": f["nusselt_top"], "mass_drift": f["mass_relative_drift"],
            "budget_residual": f["energy_budget_relative"], "wall_seconds": grid.wall_seconds,
            "zone_updates_per_second": grid.nx * grid.ny * f["steps"] / max(grid.wall_seconds, 1e-12),
            "git": git_revision()}


# ---- sweeps, orders, cost ------------------------------------------------------------------------

def runs_of(sweep: str, Ns=None, hs=None) -> list[tuple[int, float]]:
    """(N, h/dx) of each run of a sweep ('N', 'h', 'joint'), or of the given lists."""
    plan = SWEEPS[sweep]
    Ns = Ns or plan["N"]
    if sweep == "joint":
        return [(N, joint_h(N)) for N in Ns]
    return [(N, h) for N in Ns for h in (hs or plan["h"])]


def predicted_seconds(runs, t_book: float, dt: float, updates_per_second: float,
                      integrator: str = "rk4") -> list[float]:
    """Cost of each run: N particles x steps (proportional to H = sqrt(N/2)) x the integrator's evaluations per
    step / throughput, times the neighbour count relative to h/dx = 3 (each pair pass costs in proportion to it)."""
    from spam.integrators import EVALUATIONS

    out = []
    for N, h in runs:
        n = box_height(N)
        steps = t_book * n / H0 / dt
        out.append(2 * n * n * steps * EVALUATIONS[integrator] / updates_per_second * (h / 3.0) ** 2)
    return out


def measure_throughput(walls="dynamic", sides="rigid", N=1250, dt=0.2) -> float:
    """Particle-updates per second (one update = one right-hand-side evaluation of one particle) of full RK4 steps
    of the Rayleigh-Benard scene at N, compiled code, with the time loop's per-step work, for at least a second."""
    from spam.integrators import EVALUATIONS, INTEGRATORS
    from spam.solver import initial_state

    y, model, rates = initial_state(spam_scene(N, 3.0, walls, sides))
    rk4 = INTEGRATORS["rk4"]
    y = rates.post_step(rk4(rates, y, 0.0, dt), dt)
    start, steps = time.perf_counter(), 0
    while time.perf_counter() - start < 1.0 or steps < 3:
        y = rates.post_step(rk4(rates, y, 0.0, dt), dt)
        steps += 1
    return EVALUATIONS["rk4"] * model.n_mobile * steps / (time.perf_counter() - start)


def work_precision(rows: list[dict], grid: GridReference) -> list[dict]:
    """Error against wall time for every SPAM row and every grid level of the convergence study, error being the
    KE's distance from the grid's Richardson limit, cheapest first."""
    table = [{"solver": r["solver"], "run": f"N = {r['N']}, h/dx = {r['h_dx']:g}, {r['walls']}, from {r['start']}, "
                                             f"{r.get('integrator', 'rk4')}, dt = {r['dt']:g}",
              "wall_seconds": r["wall_seconds"], "ke_error": abs(r["ke_error_converged"]),
              "velocity_l2": r["velocity_l2"]} for r in rows if r["solver"] == "spam"]
    levels = grid.converged.get("levels", [])
    limit = grid.converged.get("kinetic_energy", {}).get("extrapolated", float("nan"))
    for lv in levels:
        table.append({"solver": "fd", "run": f"{lv['nx']} x {lv['ny']} zones (started from the coarser level)",
                      "wall_seconds": lv["wall_seconds"], "ke_error": abs(lv["kinetic_energy"] / limit - 1.0),
                      "velocity_l2": float("nan")})
    table.append({"solver": "fd", "run": f"{grid.nx} x {grid.ny} zones from rest (the reference)",
                  "wall_seconds": grid.wall_seconds, "ke_error": abs(grid.ke_per_mass * M0 / limit - 1.0),
                  "velocity_l2": 0.0})
    return sorted(table, key=lambda r: r["wall_seconds"])


def fits(rows: list[dict]) -> list[dict]:
    """Observed orders of each error measure along each line of runs at fixed h/dx (the N sweep), fixed N (the h
    sweep, order in h/dx) and on the joint path (neighbours ~ N^(1/2))."""
    spam = [r for r in rows if r["solver"] == "spam"]
    out = []
    groups = {}
    for r in spam:
        groups.setdefault(("N", r["walls"], r["start"], r["h_dx"]), []).append(r)
        groups.setdefault(("h", r["walls"], r["start"], r["N"]), []).append(r)
        if abs(r["h_dx"] - joint_h(r["N"])) < 1e-9:
            groups.setdefault(("joint", r["walls"], r["start"], None), []).append(r)
    for (kind, walls, start, fixed), members in groups.items():
        if len(members) < 2:
            continue
        if kind == "N" and len({m["N"] for m in members}) < 2 or kind == "h" and len({m["h_dx"] for m in members}) < 2:
            continue
        x = [math.sqrt(m["N"]) if kind != "h" else m["h_dx"] for m in members]
        label = f"N sweep at h/dx = {fixed:g}" if kind == "N" else f"h sweep at N = {fixed}" if kind == "h" else \
            "joint N, h path"
        for measure in ("ke_error", "ke_field_error", "velocity_l2", "temperature_l2"):
            fit = observed_order(x, [m[measure] for m in members])
            out.append({"sweep": f"{label}, {walls}, from {start}", "measure": measure, **fit,
                        "statement": verdict(f"{measure} ({label}, {walls})", fit).replace(
                            "in N^(1/2)", "in h/dx" if kind == "h" else "in N^(1/2)")})
    return out


def plots(out: Path, histories: dict, grid: GridReference, rows: list[dict], wp: list[dict]):
    """ke_history.png (Fig. 5.12 style), work_precision.png and convergence.png in out."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(grid.time, grid.kinetic / grid.final["mass"] * M0, "k-", lw=2, label=f"grid {grid.nx} x {grid.ny}")
    for label, (t, ke) in histories.items():
        ax.plot(t, ke, lw=1, label=label)
    ax.set_xlabel("time (book units, H = 50)")
    ax.set_ylabel("kinetic energy (book units, M = 5000)")
    ax.set_title("Rayleigh-Benard kinetic energy, SPAM and grid (book Fig. 5.12)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "ke_history.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.2))
    for solver, marker in (("spam", "o"), ("fd", "s")):
        pts = [(r["wall_seconds"], r["ke_error"]) for r in wp if r["solver"] == solver and r["ke_error"] > 0]
        if pts:
            ax.loglog(*zip(*pts), marker, label={"spam": "SPAM", "fd": "finite differences"}[solver])
    ax.set_xlabel("wall seconds")
    ax.set_ylabel("|KE / KE_converged - 1|")
    ax.set_title("What accuracy costs: work-precision")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "work_precision.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.2))
    spam = [r for r in rows if r["solver"] == "spam"]
    for measure in ("ke_error", "velocity_l2", "temperature_l2"):
        pts = sorted((r["N"], abs(r[measure])) for r in spam if r[measure] == r[measure])
        if pts:
            ax.loglog(*zip(*pts), "o-", label=measure)
    ax.set_xlabel("N")
    ax.set_ylabel("error against the grid")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=120)
    plt.close(fig)


def compare(runs, walls=("dynamic",), sides="rigid", start="grid", dt=0.2, t_book=1000.0, grid_nx=100,
            out=Path("runs/compare-rayleigh-benard"), json_path=None, progress=True, echo=print, T_floor=None,
            remedies=("book",), integrators=("rk4",)) -> dict:
    """Grid reference, predicted cost, then one SPAM run per (N, h/dx, walls, remedy, integrator); rows written
    after every run so that Ctrl-C keeps what is finished. Returns {rows, fits, work_precision}."""
    from comparisons.report import markdown_table, write_csv
    from spam.core.jsonio import write_json
    from spam.core.guards import require_eta
    from spam.core.result import SimulationError, provenance

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    grid = grid_reference(sides, grid_nx, cache=out / "cache", progress=progress)
    conv = grid.converged.get("kinetic_energy", {})
    echo(f"grid reference: {grid.nx} x {grid.ny} zones, {sides} sides, KE = {grid.ke_per_mass * M0:.4f} "
         f"(Richardson limit {conv.get('extrapolated', float('nan')):.4f}, so the grid's own KE error is "
         f"{grid.ke_per_mass * M0 / conv.get('extrapolated', float('nan')) - 1.0:+.2%}), {grid.wall_seconds:.1f} s")
    # per evaluation, so probed at the default dt: at a --dt beyond the stable step the probe itself would blow up
    rate = measure_throughput(walls[0], sides)
    plan = [(N, h, w, rem, i) for N, h in runs for w in walls for rem in remedies for i in integrators]
    cost = [predicted_seconds([(N, h)], t_book, dt, rate, i)[0] for N, h, _, _, i in plan]
    echo(f"measured {rate:.3g} particle-updates/s; predicted cost of the sweep (N^1.5 at fixed h/dx): "
         + ", ".join(f"N = {N}, h/dx = {h:g}, {w}, {rem}, {i}: {c:.0f} s" for (N, h, w, rem, i), c in zip(plan, cost))
         + f"; total {sum(cost):.0f} s")
    for (N, h, w, rem, i), c in zip(plan, cost):  # the measured speed refuses a sweep that would not end
        require_eta(c * rate, f"the run at N = {N}, h/dx = {h:g}, {w}, {rem}, {i}", per_second=rate)
    rows, histories, run_dirs = [grid_row(grid)], {}, {}
    meta = {"provenance": provenance(), "grid": {"nx": grid.nx, "ny": grid.ny, "sides": sides,
            "ke_book": grid.ke_per_mass * M0, "converged": conv, "history": {
                "t_book": grid.time.tolist(), "ke_book": (grid.kinetic / grid.final["mass"] * M0).tolist()}},
            "dt": dt, "t_book": t_book, "start": start, "T_floor": T_floor}
    report = {}

    def write():
        spam_rows = [r for r in rows if r["solver"] == "spam"]
        report.update(rows=rows, fits=fits(rows), work_precision=work_precision(rows, grid), **meta,
                      histories={k: {"t_book": t.tolist(), "ke_book": ke.tolist()} for k, (t, ke) in histories.items()},
                      run_dirs=run_dirs)
        write_csv(out / "rows.csv", rows)
        write_csv(out / "work_precision.csv", report["work_precision"])
        write_json(out / "comparison.json", report)
        if json_path:
            write_json(json_path, report)
        for label, (t, ke) in histories.items():
            write_csv(out / f"ke_history-{re.sub(r'[^A-Za-z0-9.]+', '-', label).strip('-')}.csv",
                      [{"t_book": a, "ke_book": b} for a, b in zip(t, ke)])
        if spam_rows:
            plots(out, histories, grid, rows, report["work_precision"])

    try:
        for (N, h, w, rem, i), predicted in zip(plan, cost):
            name = f"N{N}-h{h:g}-{w}" + ("" if rem == "book" else f"-{rem}") + ("" if i == "rk4" else f"-{i}")
            try:
                r = run_spam(N, h, grid, w, start, dt, t_book, out_dir=out / name, progress=progress,
                             T_floor=T_floor, remedy=rem, integrator=i)
            except SimulationError as exc:  # a blown-up run is a row that says so; the sweep goes on
                echo(f"N = {N}, h/dx = {h:g}, {w}, {rem}, {i}: {exc}")
                r = blown_up(out / name, N, h, w, grid, start, dt, str(exc), rem, i)
            r["row"]["predicted_seconds"] = predicted
            rows.append(r["row"])
            label = f"SPAM N = {r['row']['N']}, h/dx = {h:g}, {w}, {rem}" + ("" if i == "rk4" else f", {i}")
            histories[label] = (r["t_book"], r["ke_book"])
            run_dirs[label] = name
            write()
    finally:
        write()
        shown = ("solver", "remedy", "integrator", "walls", "start", "N", "h_dx", "neighbours", "t_book", "ke_book",
                 "ke_error", "ke_error_converged", "ke_field_error", "ke_drift", "ke_history_difference", "velocity_l2",
                 "temperature_l2", "nusselt_bottom", "nusselt_top", "budget_residual", "zeroth_moment", "first_moment",
                 "wall_seconds", "particle_updates_per_second")
        echo("\n" + markdown_table(rows, list(shown)))
        if report.get("fits"):
            echo("\n" + "\n".join(f["statement"] for f in report["fits"]))
        echo("\nwork-precision (cheapest first):\n" + markdown_table(report["work_precision"]))
        echo(f"\nwrote {out / 'rows.csv'}, {out / 'comparison.json'} and the plots in {out}")
    return report


def finished_runs(out: Path, report: dict):
    """(label, run folder, result.json, its row, its scene) of every SPAM run of the comparison in `out` that did
    not blow up; the scene rebuilt with the run's own remedy and integrator."""
    for label, folder in report["run_dirs"].items():
        run = read_result(Path(out) / folder)
        row = next(r for r in report["rows"] if r["scene"] == scene_name(run))
        if str(row.get("status", "")).startswith("blown-up"):
            continue
        scene = spam_scene(row["N"], row["h_dx"], row["walls"], row["sides"], row["dt"], row["t_book"],
                           T_floor=report.get("T_floor"), remedy=row.get("remedy", "book"),
                           integrator=row.get("integrator", "rk4"))
        yield label, Path(out) / folder, run, row, scene


def rescore(out: Path, progress: bool = True, echo=print) -> dict:
    """Re-evaluate the field measures (L2 errors, smoothed-field KE) of the finished runs in `out` with the current
    code, from each run's final snapshot, and rewrite the rows; the runs themselves are not repeated."""
    from comparisons.report import write_csv
    from spam.core.jsonio import nan_for_null, write_json
    from spam.diagnostics import moment_errors
    from spam.solver import initial_state

    out = Path(out)
    report = json.loads((out / "comparison.json").read_text())
    report["rows"] = nan_for_null(report["rows"])
    grid = grid_reference(report["grid"]["sides"], report["grid"]["nx"], cache=out / "cache", progress=progress)
    for label, folder, run, row, scene in finished_runs(out, report):
        state = np.load(folder / run["snapshots"][-1]["npz"])
        _, _, rates = initial_state(scene)
        H = scene.domain.upper[1] - scene.domain.lower[1]
        t = float(state["time"])
        row.update(compare_fields(spam_on_grid(rates, state["y"], t, grid, H0 / H), grid))
        row.update(moment_errors(rates, state["y"], t))
        row["rescored_with"] = code_version()
        echo(f"{label}: velocity_l2 {row['velocity_l2']:.4g}, temperature_l2 {row['temperature_l2']:.4g}, "
             f"ke_field_error {row['ke_field_error']:+.4g}, zeroth_moment {row['zeroth_moment']:.3g}, "
             f"first_moment {row['first_moment']:.3g}")
    report["fits"] = fits(report["rows"])
    write_csv(out / "rows.csv", report["rows"])
    write_json(out / "comparison.json", report)
    return report
