"""`spamcv verify`: every verification flow at three or more resolutions, per particle scheme and wall rule,
at fixed h/dx and along the joint limit (h/dx growing like n^(1/3)), with the error, its observed order and
the wall time. Rows are appended to DIR/rows.jsonl as each run finishes, so an interrupted sweep resumes where
it stopped; DIR/rows.csv, DIR/orders.csv and DIR/verify.json are rewritten from them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from comparisons.convergence import observed_order
from comparisons.verify.flows import FLOWS, Run

H_DX = 3.0  # the book's h/dx, the fixed-ratio path and the joint path's start
PATHS = ("fixed", "joint")


def h_dx_of(flow, n: int, path: str, quick: bool) -> float:
    """h/dx of a run: H_DX on the fixed path; on the joint path H_DX (n / n_first)^(1/3) from the sweep's first
    size, so the neighbour count grows like N^(1/3) while h relative to the flow shrinks like N^(-1/3)."""
    return H_DX if path == "fixed" else round(H_DX * (n / flow_sizes(flow, quick)[0]) ** (1.0 / 3.0), 3)


def flow_sizes(flow, quick: bool) -> tuple:
    return flow.quick if quick else flow.resolutions


def run_case(flow, n: int, h_dx: float, remedy: str, walls: str | None) -> dict:
    """One run of a flow; its row (error and the flow's other measures, cost)."""
    from spam import solver
    from spam.core.result import SimulationError

    scene = flow.scene(n, h_dx, remedy, walls)
    start = {}

    def factory(sc):
        y, model, rates = solver.initial_state(sc)
        flow.start(flow, sc, y, model, rates)
        start["y"] = y.copy()
        return y, model, rates

    row = {"flow": flow.name, "remedy": remedy, "walls": walls or "periodic", "n": n, "h_dx": h_dx}
    try:
        result, samples = _run_sampled(scene, flow.samples, factory)
    except SimulationError as exc:
        return {**row, "error": math.nan, "status": f"blown-up: {exc}"}
    t = solver.steps_of(scene) * scene.time.dt
    run = Run(scene, start["y"], result.state, result.model, result.rates, t, result.series, samples)
    measures = flow.measure(flow, run)
    return {**row, "N": result.model.n_mobile, "neighbours": float(np.mean(result.series["neighbours"])),
            **{k: float(v) for k, v in measures.items()}, "t": t, "steps": solver.steps_of(scene),
            "wall_seconds": result.wall_seconds,
            "particle_updates_per_second": result.counters["particle_updates_per_second"], "status": "finished"}


def _run_sampled(scene, samples: int, factory):
    """The scene's run and, for samples > 1, the states at `samples` even steps over its last fifth (the run made
    in pieces, each continuing from the last one's state; the series and the wall time are the pieces' together)."""
    from spam import solver

    steps = solver.steps_of(scene)
    if samples <= 1 or steps < 5 * samples:  # too short a run to sample: its end state alone
        return solver.run(scene, out_dir=None, progress=False, state_factory=factory), ()
    window = steps // 5 // samples * samples
    ends = [steps - window + k * window // samples for k in range(samples + 1)]
    state, states, wall, series = {}, [], 0.0, {}

    def resumed(sc):
        if not state:
            return factory(sc)
        y, model, rates = solver.initial_state(sc)
        y[:] = state["y"]
        return y, model, rates

    for before, end in zip([0, *ends[:-1]], ends):
        piece = scene.replace({"time.t_end": (end - before) * scene.time.dt})
        result = solver.run(piece, out_dir=None, progress=False, state_factory=resumed)
        state["y"] = result.state
        wall += result.wall_seconds
        shift = {"time": before * scene.time.dt, "step": before}
        for key, values in result.series.items():
            series.setdefault(key, []).extend(np.asarray(values) + shift.get(key, 0))
        if before >= ends[0]:
            states.append(result.state.copy())
    result.wall_seconds, result.series = wall, series
    return result, tuple(states)


def flow_run(name: str, n: int, h_dx: float, remedy: str, walls: str | None, echo=print) -> dict:
    """`run_case` of the flow named `name`: what a worker of an executor runs (comparisons/executors.py)."""
    return run_case(FLOWS[name], n, h_dx, remedy, walls)


def _key(row) -> tuple:
    return row["flow"], row["remedy"], row["walls"], row["n"], row["h_dx"]


def orders(rows: list[dict]) -> list[dict]:
    """Observed order of |error| in n (n ~ 1/dx ~ N^(1/2)) per flow, remedy, wall rule and path, and of each
    measure the flow lists in `also_ordered` (`<measure>_order`, `<measure>_order_sigma`)."""
    groups: dict[tuple, list] = {}
    for r in rows:
        groups.setdefault((r["flow"], r["remedy"], r["walls"], r["path"]), []).append(r)
    out = []
    for (flow, remedy, walls, path), rs in groups.items():
        rs = sorted(rs, key=lambda r: r["n"])
        fit = observed_order([r["n"] for r in rs], [r["error"] for r in rs])
        out.append({"flow": flow, "remedy": remedy, "walls": walls, "path": path,
                    "n": " ".join(str(r["n"]) for r in rs),
                    "errors": " ".join(f"{r['error']:+.3g}" for r in rs),
                    "order": fit["order"], "order_sigma": fit["order_sigma"], "converges": fit["converges"],
                    "crosses_zero": fit["crosses_zero"], "wall_seconds": sum(r.get("wall_seconds", 0.0) for r in rs)})
        for measure in FLOWS[flow].also_ordered:
            fit = observed_order([r["n"] for r in rs], [r.get(measure, math.nan) for r in rs])
            out[-1].update({f"{measure}_order": fit["order"], f"{measure}_order_sigma": fit["order_sigma"]})
    return out


def verify(flows=tuple(FLOWS), remedies=("book",), paths=PATHS, quick=False, walls=None,
           out=Path("runs/verify"), echo=print, progress=True, executor=None) -> dict:
    """Run the sweep (skipping runs already in out/rows.jsonl) with `executor` (comparisons.executors.Executor,
    default serial; the rows in the plan's order whatever the order of finishing) and write the tables; returns
    {rows, orders}."""
    from comparisons.report import markdown_table, write_csv
    from spam.core.jsonio import dumps, nan_for_null, write_json
    from spam.core.result import provenance

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    log = out / "rows.jsonl"
    done = {}
    if log.exists():
        for line in log.read_text().splitlines():
            if line.strip():
                (r,) = nan_for_null([json.loads(line)])
                done[_key(r)] = r
    plan = []
    for name in flows:
        flow = FLOWS[name]
        for rule in (walls or flow.walls) if flow.walls != ("periodic",) else (None,):
            for remedy in remedies:
                for path in paths:
                    plan += [(flow, n, h_dx_of(flow, n, path, quick), remedy, rule, path) for n in flow_sizes(flow, quick)]
    from tqdm import tqdm

    from comparisons.executors import Executor

    executor = executor or Executor()
    keys = [(flow.name, remedy, rule or "periodic", n, h_dx) for flow, n, h_dx, remedy, rule, _ in plan]
    todo = [i for i, key in enumerate(keys) if key not in done and key not in keys[:i]]  # each key runs once
    tasks = [(plan[i][0].name, *plan[i][1:5]) for i in todo]
    names = [f"{flow.name} n = {n}, h/dx = {h_dx:g}, {remedy}, {rule or 'periodic'}"
             for flow, n, h_dx, remedy, rule, _ in (plan[i] for i in todo)]
    with tqdm(total=len(plan), desc="verify", disable=not progress, leave=False) as bar:
        def finished(j, row):
            done[keys[todo[j]]] = row
            with log.open("a") as f:
                f.write(dumps(row, indent=None) + "\n")
            bar.update(1)

        bar.update(len(plan) - len(todo))
        executor.run(flow_run, tasks, finished, names, echo=bar.write if progress else echo)
    rows = [{**done[key], "path": step[5]} for key, step in zip(keys, plan)]
    fits = orders(rows)
    write_csv(out / "rows.csv", rows)
    write_csv(out / "orders.csv", fits)
    write_json(out / "verify.json", {"provenance": provenance(), "rows": rows, "orders": fits,
                                     "quick": quick, "remedies": list(remedies), "paths": list(paths)})
    echo(markdown_table(rows, ["flow", "remedy", "walls", "path", "n", "N", "h_dx", "neighbours", "error",
                               "wall_seconds", "status"]))
    echo("\n" + markdown_table(fits, ["flow", "remedy", "walls", "path", "n", "errors", "order", "order_sigma",
                                      "converges", "wall_seconds"]))
    echo(f"\nwrote {out / 'rows.csv'}, {out / 'orders.csv'} and {out / 'verify.json'}")
    return {"rows": rows, "orders": fits}
