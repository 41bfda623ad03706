"""Particle solids throughput (book chapter 9): SPAM elastic-plastic bar and plate, SPAM-like MD, standard MD.

particle-updates/s = N x right-hand-side evaluations / wall second (as in spam_throughput), pair interactions/s
= that times the mean neighbour count; best of three runs of 100 RK4 steps (spam_throughput's timer); time to
solution = the scene's run length at the measured rate.
Run by `spamcv bench --only solids` (`--quick`: fewer steps).
"""

from __future__ import annotations

import numba

from spam_throughput import _threads, best_time
from spam.integrators import INTEGRATORS
from spam.core.paths import SCENES
from comparisons.solvers import load_scene, solver_module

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


def _measure(scene_file, overrides, steps, repeats, threads):
    """(N, mean neighbours, right-hand sides per second: best of `repeats` runs of `steps` RK4 steps, time to the
    scene's t_end) for one case."""
    numba.set_num_threads(threads)
    scene = load_scene(SCENES / scene_file, overrides)
    y, model, rates = solver_module(scene.solver).initial_state(scene)
    step, dt = INTEGRATORS[scene.time.integrator], scene.time.dt
    state = {"y": y, "t": 0.0}

    def advance():
        state["y"] = rates.post_step(step(rates, state["y"], state["t"], dt), state["t"] + dt)
        state["t"] += dt

    advance()  # compile outside the timing
    calls = rates.calls["evaluations"]
    advance()
    per_step = rates.calls["evaluations"] - calls
    seconds = best_time(advance, repeats, steps)
    neighbours = float(rates.evaluate(state["y"], state["t"])["count"].mean())
    return model.n_mobile, neighbours, per_step / seconds, seconds * scene.time.t_end / dt, scene.time.t_end


def run(args) -> list[dict]:
    rows = []
    steps, repeats = (20, 1) if args.quick else (args.steps or 100, 3)
    for name, (scene_file, overrides) in CASES.items():
        for k in _threads(args.threads):
            n, neighbours, rhs_per_s, solution, t_end = _measure(scene_file, overrides, steps, repeats, k)
            rows.append({"benchmark": name, "N": n, "threads": k, "neighbours": round(neighbours, 1),
                         "particle_updates_per_s": round(n * rhs_per_s),
                         "pair_interactions_per_s": round(n * neighbours * rhs_per_s),
                         "time_to_solution_s": round(solution, 1), "scene_t_end": t_end})
    return rows
