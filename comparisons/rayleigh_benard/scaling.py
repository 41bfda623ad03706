"""The Rayleigh-Benard problem at each size, in the book's scaling [book 2.12, 5.10].

One physical problem: a 2:1 box, Ra = 40 000 in the book's definition, Pr = 1, Delta T = 1, g H = 1, ideal gas.
The book refines a particle calculation by enlarging it: unit lattice spacing, N = 2 n^2 particles in a 2n x n
box, H = n, g = 1/H, nu = D_T = H/200. Velocities, temperatures and the kinetic energy per unit mass are then
unchanged and lengths and times grow like H, so the steps to a given number of roll turnovers grow like N^(1/2) and
a run's cost like N^(3/2). Every result is reported in the book's units, the 100 x 50 box of the 5000-particle
scene (H0 = 50): positions x H0/H, times t H0/H, kinetic energies (KE/M) x M0.
"""

from __future__ import annotations

import math

from comparisons.walls import wall_choice
from spam.core.result.provenance import REPO

SCENES = REPO / "data" / "scenes"
SIDES = ("rigid", "periodic")
H0 = 50.0  # height of the book's 100 x 50 box
M0 = 5000.0  # its mass (unit density)
SNAPSHOTS = 20  # field snapshots per run: the last fifth's four and the final one give the time-mean fields
JOINT_H = 3.0  # h/dx at N = 5000 on the joint path; h/dx grows like N^(1/4), neighbours like N^(1/2)


def box_height(N: int) -> int:
    """n of the 2n x n lattice nearest to N particles."""
    return max(2, int(round(math.sqrt(N / 2.0))))


def rb_n(N: int) -> int:
    """The particle number of the 2n x n lattice chosen for N."""
    n = box_height(N)
    return 2 * n * n


def joint_h(N: int) -> float:
    """h/dx on the joint path: JOINT_H at N = 5000, growing like N^(1/4) (neighbours like N^(1/2))."""
    return round(JOINT_H * (N / 5000.0) ** 0.25, 3)


def spam_scene(N: int, h_dx: float, walls: str = "dynamic", sides: str = "rigid", dt: float = 0.2,
               t_book: float = 1000.0, every_book: float = 1.0, T_floor: float | None = None, remedy: str = "book",
               integrator: str = "rk4"):
    """The book 5.10 scene scaled to N particles (book scaling, see the module docstring); `T_floor` bounds the
    image temperatures of the mirror walls from below (the remedy for the dynamic mirror's negative images);
    `remedy` names the particle scheme (spam/remedies.py), `integrator` the time.integrator."""
    from comparisons.solvers import load_scene
    from spam.remedies import remedy_changes

    choice = wall_choice(walls)
    if sides not in SIDES:
        raise ValueError(f"sides = {sides!r}: expected one of {', '.join(SIDES)}")
    n = box_height(N)
    s = n / H0
    base = load_scene(SCENES / f"book-5.10-rayleigh-benard-spam-{choice.word}.toml")
    changes = {"domain.upper": [2.0 * n, float(n)], "initial.counts": [2 * n, n], "resolution.h": h_dx,
               "effects.viscosity.nu": base.effects.viscosity.nu * s,
               "effects.heat_conduction.D_T": base.effects.heat_conduction.D_T * s,
               "effects.gravity.g": [0.0, base.effects.gravity.g[1] / s],
               "time.dt": dt, "time.integrator": integrator, "time.t_end": t_book * s,
               "output.every": max(1, int(round(every_book * s / dt))),
               "output.snapshots": max(1, int(round(t_book * s / dt / SNAPSHOTS))),
               "scene.name": f"rb-{walls}-{sides}-N{2 * n * n}-h{h_dx:g}-{remedy}",
               **remedy_changes(remedy, base.effects.keys())}
    if sides == "periodic":
        changes["boundaries.x"] = "periodic"
    if T_floor is not None:
        changes.update({"boundaries.y_lower.T_floor": T_floor, "boundaries.y_upper.T_floor": T_floor})
    return base.replace(changes)
