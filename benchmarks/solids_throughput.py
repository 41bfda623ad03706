"""Particle solids throughput (book chapter 9): SPAM elastic-plastic bar and plate, SPAM-like MD, standard MD.

particle-updates/s = N x right-hand-side evaluations / wall second (as in spam_throughput), pair interactions/s
= that times the mean neighbour count; time to solution = the scene's run length at the measured rate.
Run by `spamcv bench --only solids` (`--quick`: fewer steps).
"""

from __future__ import annotations

import time

import numba

from spam.integrators import INTEGRATORS
from spam.result.provenance import REPO
from spam.scene import load_scene, solver_module

#: case -> (scene file, overrides)
CASES = {
    "SPAM tension bar (FE material), dx = 1": ("book-9.4-spam-tension-windows.toml", []),
    "SPAM penetration plate (FE material), dx = 1": ("book-9.10-spam-penetration.toml", []),
    "SPAM penetration plate (FE material), dx = 0.5": (
        "book-9.10-spam-penetration.toml",
        ["initial.counts=[240, 24]", "initial.spacing=0.5", "material.mass=0.25", "resolution.h=1.5", "time.dt=0.05",
         "projectile.sigma=0.5", "projectile.epsilon=25.0"]),
    "SPAM-like MD plate (book 9.12)": ("book-9.12-spamlike-md-penetration.toml", []),
    "MD phi_{4,8} plate (book 9.11)": ("book-9.11-md-penetration.toml", []),
}


def _measure(scene_file, overrides, steps, threads):
    numba.set_num_threads(threads)
    scene = load_scene(REPO / "data" / "scenes" / scene_file, overrides)
    module = solver_module(scene.solver)
    y, model, rates = module.initial_state(scene)
    step = INTEGRATORS[scene.time.integrator]
    y = rates.post_step(step(rates, y, 0.0, scene.time.dt), scene.time.dt)  # compile outside the timing
    calls0, start = rates.calls["forces"], time.perf_counter()
    t = scene.time.dt
    for _ in range(steps):
        y = rates.post_step(step(rates, y, t, scene.time.dt), t + scene.time.dt)
        t += scene.time.dt
    wall = time.perf_counter() - start
    evaluations = rates.calls["forces"] - calls0
    neighbours = float(rates.evaluate(y, t)["count"].mean())
    n = model.n_mobile
    total_steps = int(round(scene.time.t_end / scene.time.dt))
    return n, neighbours, evaluations / wall, wall / steps * total_steps, scene.time.t_end


def run(args) -> list[dict]:
    rows = []
    steps = 20 if args.quick else (args.steps or 200)
    threads = sorted({t for t in (args.threads or [1]) if t <= numba.config.NUMBA_NUM_THREADS})
    for name, (scene_file, overrides) in CASES.items():
        for k in threads:
            n, neighbours, rhs_per_s, solution, t_end = _measure(scene_file, overrides, steps, k)
            rows.append({"benchmark": name, "N": n, "threads": k, "neighbours": round(neighbours, 1),
                         "particle_updates_per_s": round(n * rhs_per_s),
                         "pair_interactions_per_s": round(n * neighbours * rhs_per_s),
                         "time_to_solution_s": round(solution, 1), "scene_t_end": t_end})
    return rows
