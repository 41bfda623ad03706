"""SPAM throughput on 2D periodic ideal-gas lattices, against a plain-C loop of the same passes [issue 2, part 5].

Run by `spamcv bench --only spam` (`--quick`: N = 1e4 only, fewer repeats). The scene: a square lattice at unit
density, N = n x n, a random displacement of +-0.1 spacing per axis, ideal gas e = 1 (P = rho e), Lucy's weight
with h = 3 spacings, periodic box, effects = pressure (and, for one line, heat conduction as well).

Definitions printed with the table:
* particle-updates/s = N x right-hand-side evaluations / wall second;
* pair interactions/s = neighbour-table entries processed per pair pass (sum of the counts, each ordered pair i, j
  once per pass) x pair passes per right-hand side (2: density, forces; 3 with conduction: + gradients) / second;
  the neighbour build is part of the timed right-hand side but not counted as a pass;
* C ratio = C time / our time per right-hand side on the same thread count (1 = as fast as C); tuned C ratio the
  same against the tuned cell walk (benchmarks/c/spam_cellwalk.c: no neighbour table, precomputed periodic shifts,
  cell-ordered copies), whose own row counts the same pairs;
* "skin 0" rebuilds the neighbour table at every evaluation; the other spam rows use the scene's default skin;
* "random order" is the same lattice stored in a seeded random order (a flow that has mixed its particles), and
  "renumbered by cell" the same with `resolution.cell_order` (spam/cell_order.py);
* rhs CPU ms and tuned C ratio (CPU) = the same from the process's CPU time, one thread only: waiting for a core
  the machine's other jobs hold does not count in it;
* parallel efficiency = t(1 thread) / (2 t(2 threads));
* memory = (peak resident set during one RK4 step - resident set before the state existed) / N, in a fresh process;
* compile time = first call minus later calls, in a fresh process with an empty numba cache (cold) and again with
  that cache filled (cached).
Every time is the best of several repeats, the cases timed round-robin within each repeat (the machine is shared;
best-of filters out other load, round-robin spreads a change of load over all cases).
"""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent / "c"))
import spam_pairs  # noqa: E402

H = 3.0
DISPLACEMENT = 0.1
DT = 0.01

SCENE = """
[scene]
name = "bench-ideal-gas-{n}x{n}"
solver = "spam"
description = "2D periodic ideal gas on a perturbed square lattice, h = 3 spacings (throughput benchmark)"
[domain]
dimension = 2
lower = [0.0, 0.0]
upper = [{n}.0, {n}.0]
[boundaries]
x = "periodic"
y = "periodic"
[material]
eos = "ideal_gas"
[initial]
lattice = "square"
counts = [{n}, {n}]
displacement = {displacement}
e = 1.0
seed = 5
[resolution]
kernel = "lucy"
h = {h}
[time]
dt = {dt}
steps = 1
[effects.pressure]
"""
CONDUCTION = "[effects.heat_conduction]\nD_T = 1.0\n"


def scene(n_side: int, conduction: bool = False):
    """The benchmark scene for an n_side x n_side lattice, validated like any scene file."""
    from comparisons.solvers import load_scene

    text = SCENE.format(n=n_side, displacement=DISPLACEMENT, h=H, dt=DT) + (CONDUCTION if conduction else "")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.toml"
        path.write_text(text)
        return load_scene(path)


def best_time(fn, repeats: int, calls: int = 1) -> float:
    """Best over `repeats` of the mean wall time of `calls` consecutive calls of fn."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


# ---- memory ----------------------------------------------------------------------------------------------

def _status_kb(field: str) -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise KeyError(field)


def _reset_peak() -> bool:
    """Reset the kernel's peak-RSS mark to the current RSS (Linux clear_refs); False where not possible."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
        return True
    except OSError:
        return False


def memory_per_particle(n_side: int) -> float:
    """Bytes per particle: peak RSS during an RK4 step (state, neighbour table and every temporary) minus the RSS
    before the state was made, over N. NaN where the peak cannot be reset (not Linux)."""
    from spam.integrators import rk4
    from spam.solver import initial_state

    gc.collect()
    before = _status_kb("VmRSS")
    y, model, rates = initial_state(scene(n_side))
    gc.collect()
    if not _reset_peak():
        return float("nan")
    rates.post_step(rk4(rates, y, 0.0, DT), DT)
    return (_status_kb("VmHWM") - before) * 1024.0 / len(y)


def _fresh_python(code: str, **env) -> dict:
    """Run `code` in a new interpreter (benchmarks/ on its path) and return the JSON it prints last."""
    prelude = f"import json, sys\nsys.path.insert(0, {str(Path(__file__).resolve().parent)!r})\n"
    run = subprocess.run([sys.executable, "-c", prelude + code], env=dict(os.environ, **env), capture_output=True,
                         text=True, check=True)
    return json.loads(run.stdout.strip().splitlines()[-1])


def memory_in_fresh_process(n_side: int) -> float:
    """`memory_per_particle` in a new process after a small warm-up run, with glibc's mmap threshold fixed at 64 kB
    so that every array lives in its own mapping (freed arrays leave the RSS; new ones are not hidden in it)."""
    code = ("import spam_throughput as b\n"
            "b.memory_per_particle(12)\n"  # compile / load the cache and start the thread pool first
            f"print(json.dumps(b.memory_per_particle({n_side})))")
    return _fresh_python(code, MALLOC_MMAP_THRESHOLD_="65536")


# ---- compile time ----------------------------------------------------------------------------------------

_COMPILE_PROBE = """
import time
t0 = time.perf_counter()
import spam_throughput as b
from spam.integrators import rk4
from spam.solver import initial_state
out = {"import_s": time.perf_counter() - t0}
for label, conduction in (("pressure", False), ("conduction", True)):
    y, model, rates = initial_state(b.scene(24, conduction))
    t0 = time.perf_counter(); rates.post_step(rk4(rates, y, 0.0, b.DT), b.DT); first = time.perf_counter() - t0
    later = b.best_time(lambda: rates.post_step(rk4(rates, y, 0.0, b.DT), b.DT), 5)
    out[label] = first - later
print(json.dumps(out))
"""


def compile_times() -> dict:
    """Numba compile time of one RK4 step (all passes), cold (empty cache) and from the filled on-disk cache."""
    with tempfile.TemporaryDirectory() as cache:
        return {state: _fresh_python(_COMPILE_PROBE, NUMBA_CACHE_DIR=cache) for state in ("cold", "cached")}


# ---- throughput ------------------------------------------------------------------------------------------

def _threads(wanted) -> list[int]:
    return sorted({t for t in (wanted or [1]) if 1 <= t <= numba.config.NUMBA_NUM_THREADS})


C_LABEL = "C reference (same passes)"
WALK_LABEL = "C tuned cell walk"
#: the pressure-only case with the particles stored in a seeded random order, and the same evaluated in cell order
SHUFFLED_LABEL, SHUFFLE_SEED = "spam pressure, particles in random order", 12
CELL_ORDER_LABEL = "spam pressure, random order renumbered by cell (resolution.cell_order)"
#: pair passes per right-hand side: density and forces, plus the gradient pass with conduction
PAIR_PASSES = {"spam pressure": 2, SHUFFLED_LABEL: 2, CELL_ORDER_LABEL: 2, "spam pressure, skin 0": 2,
               "spam pressure + heat conduction": 3, C_LABEL: 2, WALK_LABEL: 2}


#: a pause after each change of thread count: OpenMP's idle workers spin-wait for some milliseconds after a
#: parallel region, and a one-thread timing started in that while is charged their CPU time (measured: twice its own)
SETTLE_S = 0.2


def _round_robin(cases: dict, threads: list[int], repeats: int, steps: int, set_threads=()) -> dict:
    """Best wall and CPU seconds of each (case, thread count, quantity), the cases timed round-robin (each repeat
    runs every case once), so that a change of machine load during the run hits every case alike; repeat 0 warms
    up (compile or cache load, neighbour table sizes). `set_threads`: more thread-count setters than numba's."""
    best = {}
    for repeat in range(repeats + 1):
        for t in threads:
            numba.set_num_threads(t)
            for setter in set_threads:
                setter(t)
            time.sleep(SETTLE_S)
            for label, timed in cases.items():
                for quantity, fn in timed.items():
                    calls = steps if quantity == "rk4_step" else 1
                    start, cpu = time.perf_counter(), time.process_time()
                    for _ in range(calls):
                        fn()
                    seconds = (time.perf_counter() - start) / calls
                    if repeat:
                        for key, value in ((f"{label}|{t}|{quantity}", seconds),
                                           (f"{label}|{t}|{quantity}|cpu", (time.process_time() - cpu) / calls)):
                            best[key] = min(best.get(key, float("inf")), value)
    return best


def c_timings(n_side: int, threads: list[int], repeats: int) -> dict:
    """`_round_robin` of the two C loops on the benchmark lattice. Run in a process of its own (`_measure`): the C
    loops share numba's OpenMP runtime (one libgomp), and ours are not timed beside a pool they have used."""
    from spam.solver import initial_state

    y, model, rates = initial_state(scene(n_side))
    n = len(y)
    box = (model.boundaries.lower, model.boundaries.length, model.h, model.norm)
    c_ref, walk = spam_pairs.load(n, *box), spam_pairs.load_cellwalk(n, *box)
    x, dy = rates.positions(y, 0.0), np.empty_like(y)
    cases = {C_LABEL: {"rhs": lambda: c_ref.rhs(y, model.mass, dy), "build": lambda: c_ref.neighbours(x)},
             WALK_LABEL: {"rhs": lambda: walk.rhs(y, model.mass, dy)}}
    return _round_robin(cases, threads, repeats, 1, (c_ref.set_threads, walk.set_threads))


def _measure(n_side: int, threads: list[int], repeats: int, steps: int) -> list[dict]:
    """Rows for one lattice: ours without and with heat conduction, and the C reference, per thread count.

    Ours are timed round-robin in this process, then the C loops round-robin in a fresh one (`c_timings`)."""
    from spam.integrators import rk4
    from spam.solver import initial_state

    y, model, rates = initial_state(scene(n_side))
    _, _, rates_hc = initial_state(scene(n_side, conduction=True))  # the same lattice: the same state y
    _, _, rates_0 = initial_state(scene(n_side).replace({"resolution.skin": 0.0}))
    n = len(y)
    # the same lattice stored in a random order: a flow that has mixed its particles, with no re-sort; and the same
    # renumbered by cell at each rebuild (spam/cell_order.py), which wins back what it can of that order's cost
    shuffled = y[np.random.default_rng(SHUFFLE_SEED).permutation(n)]
    _, _, rates_shuffled = initial_state(scene(n_side))
    _, _, rates_cell_order = initial_state(scene(n_side).replace({"resolution.cell_order": True}))

    def ours(r, state=y):
        return {"rhs": lambda: r(state, 0.0), "build": lambda: r.cells.build(r.positions(state, 0.0), n),
                "rk4_step": lambda: r.post_step(rk4(r, state, 0.0, DT), DT)}

    cases = {"spam pressure": ours(rates), SHUFFLED_LABEL: ours(rates_shuffled, shuffled),
             CELL_ORDER_LABEL: ours(rates_cell_order, shuffled),
             "spam pressure, skin 0": ours(rates_0), "spam pressure + heat conduction": ours(rates_hc)}
    best = _round_robin(cases, threads, repeats, steps)
    best.update(_fresh_python(f"import spam_throughput as b\n"
                              f"print(json.dumps(b.c_timings({n_side}, {threads!r}, {repeats})))"))
    cases.update({C_LABEL: {"rhs": None, "build": None}, WALK_LABEL: {"rhs": None}})
    best = {tuple(int(k) if k.isdigit() else k for k in key.split("|")): value for key, value in best.items()}
    neighbours = float(rates.evaluate(y, 0.0)["count"].mean())  # within h (the table also lists the skin's)
    rows = []
    for label, timed in cases.items():
        for t in threads:
            rhs = best[(label, t, "rhs")]
            row = {"benchmark": label, "N": n, "threads": t, "neighbours": round(neighbours, 2),
                   "rhs_ms": rhs * 1e3, "build_ms": best[(label, t, "build")] * 1e3 if "build" in timed else "",
                   "rk4_step_ms": best[(label, t, "rk4_step")] * 1e3 if "rk4_step" in timed else "",
                   "particle_updates_per_s": n / rhs, "pair_interactions_per_s": n * neighbours * PAIR_PASSES[label] / rhs,
                   "C_ratio": best[(C_LABEL, t, "rhs")] / rhs if label != C_LABEL else "",
                   "tuned_C_ratio": best[(WALK_LABEL, t, "rhs")] / rhs if label != WALK_LABEL else ""}
            if t == 1:  # CPU time: what a shared machine's other jobs do not inflate (one thread only)
                cpu = best[(label, t, "rhs", "cpu")]
                row["rhs_cpu_ms"] = cpu * 1e3
                row["tuned_C_ratio_cpu"] = best[(WALK_LABEL, t, "rhs", "cpu")] / cpu if label != WALK_LABEL else ""
            if t == 2 and 1 in threads:
                row["parallel_efficiency"] = best[(label, 1, "rhs")] / (2.0 * rhs)
            rows.append(row)
    return rows


#: the remedy set of the Rayleigh-Benard comparison's converging rows (README, issue 15)
REMEDY_WORKLOAD = "recommended+gradient-correction+shifting"


def _rayleigh_benard(threads: list[int], repeats: int, N: int = 5000) -> list[dict]:
    """Rows for the Rayleigh-Benard comparison's workload (viscosity, conduction, gravity, dynamic mirrors; book
    5.10 scaled to N): RK4 steps of the book's scheme with the default skin and with skin 0, and of the remedy set
    the comparison's best rows use (REMEDY_WORKLOAD); particle-updates/s = 4 N / step time."""
    from comparisons.rayleigh_benard import spam_scene
    from spam.integrators import rk4
    from spam.solver import initial_state

    cases = {}
    for label, skin, remedy in (("spam Rayleigh-Benard", None, "book"), ("spam Rayleigh-Benard, skin 0", 0.0, "book"),
                                (f"spam Rayleigh-Benard, {REMEDY_WORKLOAD}", None, REMEDY_WORKLOAD)):
        base = spam_scene(N, 3.0, "dynamic", remedy=remedy)
        y, model, rates = initial_state(base if skin is None else base.replace({"resolution.skin": skin}))
        cases[label] = (y, rates)
    steps = {label: {"rk4_step": lambda y=y, rates=rates: rates.post_step(rk4(rates, y.copy(), 0.0, 0.2), 0.2)}
             for label, (y, rates) in cases.items()}
    best = _round_robin(steps, threads, repeats, 1)
    rows = []
    for label, (y, rates) in cases.items():
        neighbours = float(rates.evaluate(y, 0.0)["count"].mean())
        n = rates.m.n_mobile
        for t in threads:
            step = best[f"{label}|{t}|rk4_step"]
            row = {"benchmark": label, "N": n, "threads": t, "neighbours": round(neighbours, 2),
                   "rhs_ms": step / 4 * 1e3, "rk4_step_ms": step * 1e3, "particle_updates_per_s": 4 * n / step}
            if t == 2 and 1 in threads:
                row["parallel_efficiency"] = best[f"{label}|1|rk4_step"] / (2.0 * step)
            rows.append(row)
    return rows


def run(args) -> list[dict]:
    sizes = [10_000] if args.quick else (args.sizes or [10_000, 100_000, 1_000_000])
    threads = _threads(args.threads)
    repeats = 3 if args.quick else 5
    configured = numba.get_num_threads()
    print(__doc__.split("Definitions printed with the table:")[1].rstrip())
    print("Same algorithm in C and numba (cell list, full neighbour gather, no Newton's-third-law halving), so the "
          "C ratio measures implementation quality.")
    rows = []
    try:
        for size in sizes:
            n_side = int(round(np.sqrt(size)))
            steps = args.steps or max(1, 100_000 // size)
            block = _measure(n_side, threads, repeats if size < 1_000_000 else 3, steps)
            block[0]["memory_B_per_particle"] = memory_in_fresh_process(n_side)
            rows += block
        rows += _rayleigh_benard(threads, repeats)
        compiled = compile_times()
    finally:
        numba.set_num_threads(configured)
    for state in ("cold", "cached"):
        rows.append({"benchmark": f"numba compile ({state} cache)", "N": 24 * 24, "threads": configured,
                     "compile_s": compiled[state]["pressure"],
                     "note": f"first RK4 step minus later ones; the conduction scene adds "
                             f"{compiled[state]['conduction']:.2f} s; import {compiled[state]['import_s']:.2f} s"})
    columns = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    return [{c: row.get(c, "") for c in columns} for row in rows]
