"""FD Rayleigh-Benard throughput (book 2.12 scheme): zone-updates per second and wall time to steady state.

Rows for the 80 x 40 and 320 x 160 Figure 2.10 periodic scene on each thread count. A zone-update is one zone
advanced by one full RK4 step (four right-hand sides). The 80 x 40 steady state starts from the scene's initial
rolls; the 320 x 160 one from the 160 x 80 steady state prolonged onto it (as in the grid-convergence sweep), since
from the initial rolls it would take about four times longer. `args.quick`: 40 x 20 and 80 x 40 only, short.
"""

from __future__ import annotations

import time
from pathlib import Path

import numba

from continuum.fd import solver
from continuum.fd.convergence import prolong
from continuum.fd.rk4 import rk4_step
from comparisons.solvers import load_scene

SCENE = Path(__file__).resolve().parents[1] / "data" / "scenes" / "book-2.12-rayleigh-benard-periodic.toml"


def _scene(nx, ny, *extra):
    return load_scene(SCENE, [f"resolution.nx={nx}", f"resolution.ny={ny}", *extra])


def throughput(nx: int, ny: int, steps: int) -> dict:
    model, y, _ = solver.build(_scene(nx, ny))
    dt = 0.8 * min(model.stable_dt(y).values())
    y = rk4_step(model.rates, y, 0.0, dt)  # compile / warm up
    start = time.perf_counter()
    for k in range(steps):
        y = rk4_step(model.rates, y, k * dt, dt)
    wall = time.perf_counter() - start
    return _row(nx, ny, steps, wall)


def _row(nx, ny, steps, wall, t_steady=float("nan"), kinetic_energy=float("nan")) -> dict:
    return {"steps": steps, "wall_s": wall, "zone_updates_per_s": nx * ny * steps / wall, "t_steady": t_steady,
            "kinetic_energy": kinetic_energy}


def to_steady(nx: int, ny: int, start_from=None) -> dict:
    scene = _scene(nx, ny)
    state = None
    if start_from is not None:
        coarse = solver.run(_scene(*start_from), progress=False)
        state = prolong(coarse.model, coarse.state, solver.build(scene)[0])
    t0 = time.perf_counter()
    r = solver.run(scene, progress=False, state=state)
    wall = time.perf_counter() - t0
    t_steady = r.final["time"] if r.final["steady"] else float("nan")
    return _row(nx, ny, r.final["steps"], wall, t_steady, r.final["kinetic_energy"])


def run(args) -> list[dict]:
    threads = [t for t in (getattr(args, "threads", None) or [1, 2]) if t <= numba.config.NUMBA_NUM_THREADS]
    quick = getattr(args, "quick", False)
    grids = ((40, 20), (80, 40)) if quick else ((80, 40), (320, 160))
    rows = []
    for n in threads:
        numba.set_num_threads(n)
        for nx, ny in grids:
            steps = max(50, int((100 if quick else 1000) * 3200 / (nx * ny)))
            rows.append({"benchmark": f"fd throughput {nx}x{ny}", "threads": n, **throughput(nx, ny, steps)})
        for nx, ny in grids:
            start = None if nx <= 80 else (nx // 2, ny // 2)
            label = f"fd to steady {nx}x{ny}" + ("" if start is None else f" (from {start[0]}x{start[1]} steady)")
            rows.append({"benchmark": label, "threads": n, **to_steady(nx, ny, start)})
    return rows
