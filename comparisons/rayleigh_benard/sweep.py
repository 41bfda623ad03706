"""The sweep: the runs of a sweep and their predicted cost, one SPAM run against the grid (its row), the row of a
run that blew up, the whole comparison written after every run, and the walk over a finished comparison's runs
(rescore, diagnose)."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from comparisons.rayleigh_benard.measures import compare_fields, from_grid, kinetic_energy_measures, last_fifth, \
    sampling_floor, spam_on_grid, wall_measures, window_measures
from comparisons.rayleigh_benard.reference import GridReference, grid_reference
from comparisons.rayleigh_benard.report import COLUMNS, SHOWN, fits, work_precision
from comparisons.rayleigh_benard.scaling import H0, M0, box_height, joint_h, rb_n, spam_scene
from comparisons.runstore import RunStore
from spam.core.result import deferred_interrupts, read_result, scene_name
from spam.core.result.provenance import code_version

#: default particle numbers of each sweep, and the smoothing lengths in lattice spacings
SWEEPS = {"N": dict(N=(1250, 5000, 20000), h=(3.0,)), "h": dict(N=(5000,), h=(2.0, 2.5, 3.0, 4.0)),
          "joint": dict(N=(1250, 5000, 20000), h=None)}


@dataclass(frozen=True)
class Options:
    """What every SPAM run of a comparison shares: the side walls (the grid's too), the start ('grid' or 'rest'),
    the time step, the run length in book time units and the floor of the mirror images' temperature."""

    sides: str = "rigid"
    start: str = "grid"
    dt: float = 0.2
    t_book: float = 1000.0
    T_floor: float | None = None


@dataclass(frozen=True)
class Case:
    """One SPAM run of a sweep: particle number, h/dx, wall rule, particle scheme and time integrator."""

    N: int
    h_dx: float
    walls: str = "dynamic"
    remedy: str = "book"
    integrator: str = "rk4"

    def scene(self, options: Options):
        return spam_scene(self.N, self.h_dx, self.walls, options.sides, options.dt, options.t_book,
                          T_floor=options.T_floor, remedy=self.remedy, integrator=self.integrator)

    @property
    def label(self) -> str:
        """The run's name in the KE histories and the plots."""
        return (f"SPAM N = {rb_n(self.N)}, h/dx = {self.h_dx:g}, {self.walls}, {self.remedy}"
                + ("" if self.integrator == "rk4" else f", {self.integrator}"))

    def __str__(self) -> str:
        return f"N = {self.N}, h/dx = {self.h_dx:g}, {self.walls}, {self.remedy}, {self.integrator}"


def runs_of(sweep: str, Ns=None, hs=None) -> list[tuple[int, float]]:
    """(N, h/dx) of each run of a sweep ('N', 'h', 'joint'), or of the given lists."""
    plan = SWEEPS[sweep]
    Ns = Ns or plan["N"]
    if sweep == "joint":
        return [(N, joint_h(N)) for N in Ns]
    return [(N, h) for N in Ns for h in (hs or plan["h"])]


def cases_of(runs, walls=("dynamic",), remedies=("book",), integrators=("rk4",)) -> list[Case]:
    """One case per (N, h/dx) of `runs`, wall rule, particle scheme and integrator, in that order."""
    return [Case(N, h, w, rem, i) for N, h in runs for w in walls for rem in remedies for i in integrators]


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


def measure_throughput(walls="dynamic", sides="rigid", N=1250, dt=0.2, remedy="book") -> float:
    """Particle-updates per second (one update = one right-hand-side evaluation of one particle) of full RK4 steps
    of the Rayleigh-Benard scene at N with particle scheme `remedy`, compiled code, with the time loop's per-step
    work, for at least a second."""
    from spam.integrators import EVALUATIONS, INTEGRATORS
    from spam.solver import initial_state

    y, model, rates = initial_state(spam_scene(N, 3.0, walls, sides, remedy=remedy))
    rk4 = INTEGRATORS["rk4"]
    y = rates.post_step(rk4(rates, y, 0.0, dt), dt)
    start, steps = time.perf_counter(), 0
    while time.perf_counter() - start < 1.0 or steps < 3:
        y = rates.post_step(rk4(rates, y, 0.0, dt), dt)
        steps += 1
    return EVALUATIONS["rk4"] * model.n_mobile * steps / (time.perf_counter() - start)


def start_of(options: Options, grid: GridReference) -> str:
    """What a run starts from besides its scene, part of its key in the run store: the grid state, or rest."""
    return f"grid {grid.sides} {grid.nx}x{grid.ny}" if options.start == "grid" else "rest"


def run_spam(case: Case, grid: GridReference, options: Options = Options(), store: RunStore | None = None,
             progress=True) -> dict:
    """One SPAM run against the grid (taken from `store` where it holds it, see RunStore.run; without a store,
    kept in memory only): the row of the comparison table, plus its KE history (book units)."""
    from comparisons.report import git_revision
    from spam import solver
    from spam.diagnostics import moment_errors

    scene = case.scene(options)
    factory = from_grid(grid) if options.start == "grid" else solver.initial_state
    if store is None:
        result = solver.run(scene, progress=progress, state_factory=factory)
    else:
        result = store.run(scene, solver, progress, start_of(options, grid), state_factory=factory)
    scale = H0 / (scene.domain.upper[1] - scene.domain.lower[1])
    s = result.series
    time, kinetic = result.curve("kinetic_energy")
    t_b = time * scale
    ke = kinetic / s["mass"][-1] * M0
    fields = spam_on_grid(result.on_grid, grid, scale)
    window = [(snap["time"], result.snapshot_arrays(i)["y"]) for i, snap in enumerate(result.snapshots)
              if last_fifth(snap["time"], time[-1])]
    row = {
        "scene": scene.name, "solver": "spam", "remedy": case.remedy, "integrator": case.integrator,
        "walls": case.walls, "sides": grid.sides, "start": options.start,
        "N": result.model.n_mobile, "h_dx": case.h_dx, "neighbours": float(np.mean(s["neighbours"])),
        "t_book": float(t_b[-1]), "steps": result.resolution["steps"], "dt": options.dt,
        **kinetic_energy_measures(t_b, ke, grid, options.start),
        **compare_fields(fields, grid),
        **window_measures(result.rates, window, grid, scale),
        **sampling_floor(result.rates, result.state, time[-1], grid, scale),
        **moment_errors(result.rates, result.state, time[-1]),
        **wall_measures(s, last_fifth(t_b, t_b[-1])),
        "wall_seconds": result.wall_seconds,
        "particle_updates_per_second": result.counters["particle_updates_per_second"],
        "git": git_revision(),
    }
    return {"row": row, "t_book": t_b, "ke_book": ke, "fields": fields, "result": result}


def blown_up(case: Case, grid: GridReference, options: Options, run_dir: Path, message: str) -> dict:
    """The row (and KE history to the failure) of a run that stopped on a numerical blow-up: its measures are NaN,
    `status` says where and when, and its last good state is in run_dir/fields."""
    from comparisons.report import git_revision

    run = read_result(run_dir)
    s = run["series"]
    scale = H0 / box_height(case.N)
    t_b = np.asarray(s["time"]) * scale
    ke = np.asarray(s["kinetic_energy"], dtype=float) / s["mass"][-1] * M0
    row = {**{c: float("nan") for c in COLUMNS}, "scene": scene_name(run),
           "solver": "spam", "remedy": case.remedy, "integrator": case.integrator, "walls": case.walls,
           "sides": grid.sides, "start": options.start, "N": rb_n(case.N), "h_dx": case.h_dx, "dt": options.dt,
           "t_book": float(t_b[-1]), "ke_book": float(ke[-1]), "wall_seconds": run["wall_seconds"],
           "status": f"blown-up: {message}", "git": git_revision()}
    return {"row": row, "t_book": t_b, "ke_book": ke}


def grid_row(grid: GridReference) -> dict:
    """The grid reference as a table row: its own KE error against the Richardson limit of its study."""
    from comparisons.report import git_revision

    f = grid.final
    return {**{c: float("nan") for c in COLUMNS},
            "scene": f"book-5.10-grid-{grid.sides}", "solver": "fd", "walls": "grid", "sides": grid.sides,
            "start": "rest", "N": grid.nx * grid.ny, "h_dx": float("nan"), "neighbours": float("nan"),
            "t_book": f["time"], "steps": f["steps"], "dt": f["dt"], "ke_book": grid.ke_book, "ke_error": 0.0,
            "ke_error_converged": grid.ke_book / grid.ke_limit - 1.0, "ke_drift": 0.0, "ke_history_difference": 0.0,
            "velocity_l2": 0.0, "temperature_l2": 0.0, "ke_field_book": grid.ke_book, "ke_field_error": 0.0,
            "nusselt_bottom": f["nusselt_bottom"],
            "nusselt_top": f["nusselt_top"], "mass_drift": f["mass_relative_drift"],
            "budget_residual": f["energy_budget_relative"], "wall_seconds": grid.wall_seconds,
            "zone_updates_per_second": grid.nx * grid.ny * f["steps"] / max(grid.wall_seconds, 1e-12),
            "git": git_revision()}


class Comparison:
    """The comparison as it grows: the rows, KE histories and run folders, written to `out` (and `json_path`)
    with the plots after every run, so that Ctrl-C keeps what is finished."""

    def __init__(self, out: Path, grid: GridReference, options: Options, json_path=None):
        from spam.core.result import provenance

        self.out, self.grid, self.json_path = out, grid, json_path
        self.rows, self.histories, self.run_dirs, self._added = [grid_row(grid)], {}, {}, []
        self.meta = {"provenance": provenance(), "grid": {
            "nx": grid.nx, "ny": grid.ny, "sides": grid.sides, "ke_book": grid.ke_book,
            "converged": grid.converged.get("kinetic_energy", {}),
            "history": {"t_book": grid.time.tolist(), "ke_book": grid.ke_history_book.tolist()}},
            "dt": options.dt, "t_book": options.t_book, "start": options.start, "T_floor": options.T_floor}
        self.report = {}

    def add(self, case: Case, run: dict, folder: Path, position: int | None = None):
        """The run's row, history and folder, in its `position` in the sweep (default: after the others), so that
        runs finishing in another order still give the serial order."""
        self._added.append((len(self._added) if position is None else position, case, run, folder))
        self._added.sort(key=lambda added: added[0])
        self.rows[1:] = [run["row"] for _, _, run, _ in self._added]
        self.histories = {case.label: (run["t_book"], run["ke_book"]) for _, case, run, _ in self._added}
        self.run_dirs = {case.label: str(folder.relative_to(self.out)) for _, case, _, folder in self._added}
        self.write()

    def write(self):
        """Rows, JSON and plots, written whole: Ctrl-C or SIGTERM during the writing (the plots' first import of
        matplotlib among it, which an interrupt leaves half done) waits for its end and is delivered then."""
        with deferred_interrupts():
            self._write()

    def _write(self):
        from comparisons.report import write_csv
        from spam.core.jsonio import write_json

        out, rows = self.out, self.rows
        self.report.update(rows=rows, fits=fits(rows), work_precision=work_precision(rows, self.grid), **self.meta,
                           histories={k: {"t_book": t.tolist(), "ke_book": ke.tolist()}
                                      for k, (t, ke) in self.histories.items()}, run_dirs=self.run_dirs)
        write_csv(out / "rows.csv", rows)
        write_csv(out / "work_precision.csv", self.report["work_precision"])
        write_json(out / "comparison.json", self.report)
        if self.json_path:
            write_json(self.json_path, self.report)
        if any(r["solver"] == "spam" for r in rows):
            from comparisons.figures.comparison_plots import comparison_plots

            comparison_plots(out, self.histories, self.grid, rows, self.report["work_precision"])

    def print(self, echo=print):
        from comparisons.report import markdown_table

        echo("\n" + markdown_table(self.rows, list(SHOWN)))
        if self.report.get("fits"):
            echo("\n" + "\n".join(f["statement"] for f in self.report["fits"]))
        echo("\nwork-precision (cheapest first):\n" + markdown_table(self.report["work_precision"]))
        echo(f"\nwrote {self.out / 'rows.csv'}, {self.out / 'comparison.json'} and the plots in {self.out}")


def _predicted_costs(cases: list[Case], options: Options, store: RunStore, start: str, echo) -> list[float]:
    """Each case's predicted seconds still to run (0 for a run the store holds, the remaining steps of one it
    resumes) at the throughput measured now; a sweep that would not end is refused."""
    from spam.core.guards import require_eta

    plans = [store.plan(c.scene(options), start) for c in cases]
    todo = [c for c, (_, left) in zip(cases, plans) if left]
    if not todo:
        echo(f"every run of the sweep is in the run store {store.folder}: all reused")
        return [0.0] * len(cases)
    # per evaluation, so probed at the default dt: at a --dt beyond the stable step the probe itself would blow up;
    # once per particle scheme, whose passes set the cost of an evaluation (the book's is the cheapest)
    speeds = {c.remedy: None for c in todo}
    for remedy in speeds:
        speeds[remedy] = measure_throughput(todo[0].walls, options.sides, remedy=remedy)
    slowest = min(speeds.values())
    cost = [left * predicted_seconds([(c.N, c.h_dx)], options.t_book, options.dt, speeds.get(c.remedy, slowest),
                                     c.integrator)[0] for c, (_, left) in zip(cases, plans)]
    said = [plan if plan == "reused" else f"{s:.0f} s" + ("" if plan == "new" else f" ({plan})")
            for s, (plan, _) in zip(cost, plans)]
    echo("measured " + ", ".join(f"{r:.3g} particle-updates/s ({remedy})" for remedy, r in speeds.items())
         + "; predicted cost of the sweep (N^1.5 at fixed h/dx): "
         + ", ".join(f"{c}: {what}" for c, what in zip(cases, said)) + f"; total {sum(cost):.0f} s")
    for c, s in zip(cases, cost):  # the measured speed refuses a sweep that would not end
        speed = speeds.get(c.remedy, slowest)
        require_eta(s * speed, f"the run at {c}", per_second=speed)
    return cost


def sweep_run(case: Case, grid: GridReference, options: Options, stores: tuple, start: str, progress: bool,
              echo=print) -> dict:
    """One run of a sweep through the run store `stores` (its folder and the earlier ones): its row and KE
    history (book units), or those of a blow-up, and its folder as this process keys it; what a worker of an
    executor runs (comparisons/executors.py)."""
    from spam.core.result import SimulationError

    store = RunStore(*stores, echo=echo)
    folder = store.place(case.scene(options), start)
    try:
        run = run_spam(case, grid, options, store, progress=progress)
    except SimulationError as exc:  # a blown-up run is a row that says so; the sweep goes on
        echo(f"{case}: {exc}")
        run = blown_up(case, grid, options, folder, str(exc))
    return {**{k: run[k] for k in ("row", "t_book", "ke_book")}, "folder": folder}


def compare(cases: list[Case], options: Options = Options(), grid_nx=100, out=Path("runs/compare-rayleigh-benard"),
            json_path=None, progress=True, echo=print, earlier=(), executor=None) -> dict:
    """Grid reference, predicted cost, then one SPAM run per case (`cases_of`), each kept in the run store
    out/runs (which reuses the runs it, or the stores `earlier`, hold and resumes the stopped ones), run by
    `executor` (comparisons.executors.Executor, default serial); rows written after every run, in the order of
    `cases` whatever the order of finishing, so that Ctrl-C keeps what is finished. Returns {rows, fits,
    work_precision, ...}."""
    from comparisons.executors import Executor

    executor = executor or Executor()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    store = RunStore(out / "runs", earlier, echo)
    grid = grid_reference(options.sides, grid_nx, cache=out / "cache", progress=progress)
    echo(f"grid reference: {grid.nx} x {grid.ny} zones, {options.sides} sides, KE = {grid.ke_book:.4f} "
         f"(Richardson limit {grid.ke_limit:.4f}, so the grid's own KE error is "
         f"{grid.ke_book / grid.ke_limit - 1.0:+.2%}), {grid.wall_seconds:.1f} s")
    start = start_of(options, grid)
    cost = _predicted_costs(cases, options, store, start, echo)
    table = Comparison(out, grid, options, json_path)
    folders = [store.place(case.scene(options), start) for case in cases]
    tasks = [(case, grid, options, (store.folder, store.earlier), start, progress and executor.serial)
             for case in cases]

    def done(i, run):
        run["row"]["predicted_seconds"] = cost[i]
        table.add(cases[i], run, run["folder"], i)

    try:
        executor.run(sweep_run, tasks, done, [str(c) for c in cases], folders, echo)
    finally:
        table.write()
        table.print(echo)
    return table.report


def finished_runs(out: Path, report: dict):
    """(label, run folder, result.json, its row, its scene) of every SPAM run of the comparison in `out` that did
    not blow up; the scene rebuilt with the run's own remedy and integrator."""
    for label, folder in report["run_dirs"].items():
        run = read_result(Path(out) / folder)
        row = next(r for r in report["rows"] if r["scene"] == scene_name(run))
        if str(row.get("status", "")).startswith("blown-up"):
            continue
        case = Case(row["N"], row["h_dx"], row["walls"], row.get("remedy", "book"), row.get("integrator", "rk4"))
        scene = case.scene(Options(row["sides"], row["start"], row["dt"], row["t_book"], report.get("T_floor")))
        yield label, Path(out) / folder, run, row, scene


def rescore(out: Path, progress: bool = True, echo=print) -> dict:
    """Re-evaluate the field measures (L2 errors, smoothed-field KE) of the finished runs in `out` with the current
    code, from each run's final snapshot, and rewrite the rows; the runs themselves are not repeated."""
    from comparisons.report import write_csv
    from spam.core.jsonio import nan_for_null, write_json
    from spam.diagnostics import moment_errors
    from spam.interpolation import ParticleSampler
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
        row.update(compare_fields(spam_on_grid(ParticleSampler(rates, state["y"], t), grid, H0 / H), grid))
        window = [(snap["time"], np.load(folder / snap["npz"])["y"]) for snap in run["snapshots"]
                  if last_fifth(snap["time"], t)]
        row.update(window_measures(rates, window, grid, H0 / H))
        row.update(sampling_floor(rates, state["y"], t, grid, H0 / H))
        row.update(moment_errors(rates, state["y"], t))
        row["rescored_with"] = code_version()
        echo(f"{label}: velocity_l2 {row['velocity_l2']:.4g}, temperature_l2 {row['temperature_l2']:.4g}, "
             f"ke_field_error {row['ke_field_error']:+.4g}, zeroth_moment {row['zeroth_moment']:.3g}, "
             f"first_moment {row['first_moment']:.3g}")
    report["fits"] = fits(report["rows"])
    write_csv(out / "rows.csv", report["rows"])
    write_json(out / "comparison.json", report)
    return report
