"""FE throughput: element-updates per second and time to solution, tension and penetration, two mesh sizes.

Run by `spamcv bench --only fe` (`--quick`: short runs on the small meshes only).
"""

from __future__ import annotations

import time

import numba

from spam.core.paths import SCENES
from comparisons.solvers import load_scene

CASES = {
    "tension": ("book-9.2-fe-tension.toml", [(48, 12), (96, 24)]),
    "penetration": ("book-9.10-fe-penetration.toml", [(120, 12), (240, 24)]),
}


def _measure(scene_file, nx, ny, t_end, threads):
    from continuum.fe.solver import build_body

    scene = load_scene(SCENES / scene_file, [f"resolution.nx={nx}", f"resolution.ny={ny}"])
    numba.set_num_threads(threads)
    body = build_body(scene)
    body.advance()  # compile outside the timing
    steps0, start = body.steps, time.perf_counter()
    body.advance_to(t_end)
    wall = time.perf_counter() - start
    updates = (body.steps - steps0) * len(body.t_conn)
    return len(body.t_conn), body.steps - steps0, wall, updates / wall


def run(args) -> list[dict]:
    rows = []
    threads = sorted({t for t in (args.threads or [1]) if t <= numba.config.NUMBA_NUM_THREADS})
    for name, (scene_file, meshes) in CASES.items():
        scene = load_scene(SCENES / scene_file)
        meshes = meshes[:1] if args.quick else meshes
        t_end = scene.time.t_end * (0.01 if args.quick else 0.1)
        for nx, ny in meshes:
            for n in threads:
                elements, steps, wall, rate = _measure(scene_file, nx, ny, t_end, n)
                rows.append({"benchmark": f"fe {name}", "elements": elements, "threads": n, "steps": steps,
                             "simulated_time": t_end, "wall_s": round(wall, 3),
                             "element_updates_per_s": round(rate), "time_to_solution_s (scene t_end)":
                             round(wall * scene.time.t_end / t_end, 1)})
    return rows
