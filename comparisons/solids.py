"""Chapter 9's solid problems, finite elements against SPAM on one scene: the tension test and penetration.

Each problem pairs an FE scene with a particle scene of the same body, material, load and failure rule
(data/scenes/book-9.4-*-tension-windows.toml, book-9.10-*-penetration.toml): both fail where the mean tensile
stress exceeds 0.1 or the equivalent plastic strain exceeds 1.0 [book 9.10]. Both methods are measured by the same
functions of positions and stresses:

* tension: the centre-section stress against the overall strain (bar extent / original length - 1), the strain at
  yield (where the centre stress first reaches the flow stress Y of uniaxial tension, book 2.9),
  the neck position (distance of the narrowest section from the centre, in material x, at the end: the bar is
  symmetric, so a neck at -x is the same as one at +x) and the strain at failure (where the centre
  stress falls below 10 % of its maximum after the maximum);
* penetration: the ball's residual speed, the plate's largest deflection relative to its centre of mass, and
  whether the ball perforated (wholly beyond the plate's original far surface), as `continuum.fe.solver` defines.

A sweep runs the particle method at several spacings dx (N = body area / dx^2, h and dt in proportion) against the
FE run at its scene resolution, and fits observed orders where the differences fall.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from comparisons.convergence import observed_order, verdict
from comparisons.runstore import RunStore
from comparisons.solvers import load_scene
from spam.core.perforation import perforated as went_through
from spam.core.scene import parse_override


@dataclass(frozen=True)
class Problem:
    name: str
    fe: str
    spam: str
    length: float
    width: float
    quantities: tuple


PROBLEMS = {
    "tension": Problem("tension", "book-9.4-fe-tension-windows.toml", "book-9.4-spam-tension-windows.toml", 96.0,
                       24.0, ("yield_strain", "max_stress", "neck_position", "failure_strain", "curve_difference")),
    "penetration": Problem("penetration", "book-9.10-fe-penetration.toml", "book-9.10-spam-penetration.toml",
                           120.0, 12.0, ("residual_velocity", "max_deflection", "perforated")),
}


# ---- scenes -------------------------------------------------------------------------------------------

def shared_load(problem: str, t_load: float, speed: float, t_end: float) -> dict:
    """The shared load: window time t_load (tension) or ball speed (penetration), and the end time."""
    if problem == "tension":
        return {"effects.body_force_windows.t_max": t_load, "time.t_end": t_end}
    return {"projectile.velocity": [0.0, -speed], "time.t_end": t_end}


def fe_scene(problem: str, element: float, shared: dict):
    p = PROBLEMS[problem]
    return load_scene(p.fe).replace(shared, **{
        "output.render": False, "resolution.nx": int(round(p.length / element)),
        "resolution.ny": int(round(p.width / element)), "output.observations": 400, "output.snapshots": 20})


def spam_scene(problem: str, dx: float, h_dx: float, dt_dx: float, shared: dict, samples: int = 100, extra=()):
    """The particle scene at spacing dx: unit density (mass dx^2), h = h_dx dx, dt = dt_dx dx; the ball's contact
    range is one spacing and its energy scale 100 per unit mass (book 9.11) times the particle mass. `extra`:
    'key=value' overrides from the command line, applied last."""
    p = PROBLEMS[problem]
    dx, h_dx, dt_dx = float(dx), float(h_dx), float(dt_dx)
    base = load_scene(p.spam).replace(shared)
    steps = int(round(base.time.t_end / (dt_dx * dx)))
    changes = {"initial.counts": [int(round(p.length / dx)), int(round(p.width / dx))], "initial.spacing": dx,
               "material.mass": dx * dx, "resolution.h": h_dx * dx, "time.dt": dt_dx * dx,
               "output.every": max(1, steps // 400), "output.snapshots": max(1, steps // samples)}
    if problem == "penetration":
        changes.update({"projectile.sigma": dx, "projectile.epsilon": 100.0 * dx * dx})
    return base.replace(changes, **{".".join(keys): value for keys, value in map(parse_override, extra)})


# ---- measurements shared by both methods ----------------------------------------------------------

def tension_curve(times, strains, stresses, flow_stress: float) -> dict:
    """Yield strain, maximum stress and failure strain from a centre-stress history (definitions above)."""
    strains, stresses = np.asarray(strains), np.asarray(stresses)
    peak = int(np.argmax(stresses))
    smax = float(stresses[peak])
    yielded = np.flatnonzero(stresses >= flow_stress)
    after = np.flatnonzero(stresses[peak:] < 0.1 * smax)
    return {"max_stress": smax, "yield_strain": float(strains[yielded[0]]) if yielded.size else float("nan"),
            "failure_strain": float(strains[peak + after[0]]) if after.size else float("nan"),
            "failure_time": float(times[peak + after[0]]) if after.size else float("nan")}


def ball_through(scene, series) -> bool:
    """A particle run ends with the ball through the plate (`spam.core.perforation.perforated`, the FE's rule): the far
    surface is the domain's side away from the ball, moved with the body's centre of mass."""
    direction = -1.0 if scene.projectile.velocity[1] <= 0 else 1.0
    far = scene.domain.lower[1] if direction < 0 else scene.domain.upper[1]
    return went_through(series["ball_y"][-1], scene.projectile.radius, direction, far, series["body_shift"][-1])


def flow_stress(scene) -> float:
    """Uniaxial flow stress sigma_xx at yield: Y for the longitudinal rule, 2 Y for the shear rule (book 9.13)."""
    p = scene.effects.plasticity
    return {"longitudinal_2d": p.yield_stress, "shear": 2.0 * p.yield_stress}[p.rule]


def neck_position(x0, x, bins: int) -> float:
    """Material x (reference coordinate) of the narrowest cross-section, |x0| within the inner 3/4 of the bar."""
    edges = np.linspace(x0.min(), x0.max(), bins + 1)
    which = np.clip(np.digitize(x0, edges) - 1, 0, bins - 1)
    width = np.full(bins, np.inf)
    for b in np.unique(which):  # a few dozen bins, not particles
        ys = x[which == b, 1]
        width[b] = np.ptp(ys) if ys.size > 1 else np.inf
    centres = 0.5 * (edges[1:] + edges[:-1])
    inner = np.abs(centres) < 0.375 * (x0.max() - x0.min())
    return float(centres[inner][np.argmin(width[inner])])


def curve_difference(a: dict, b: dict) -> float:
    """RMS difference of a stress-strain curve from the reference b on strains up to b's maximum stress (before
    b necks), relative to that maximum; NaN if curve a does not reach that strain."""
    ea, sa, eb, sb = (np.asarray(a["strain"]), np.asarray(a["stress"]), np.asarray(b["strain"]),
                      np.asarray(b["stress"]))
    top = eb[np.argmax(sb)]
    if top <= 0 or ea.max() < top:
        return float("nan")
    grid = np.linspace(0.0, top, 50)[1:]
    fa = np.interp(grid, *_monotone(ea, sa))
    fb = np.interp(grid, *_monotone(eb, sb))
    return float(np.sqrt(np.mean((fa - fb) ** 2)) / max(sb.max(), 1e-300))


def _monotone(strain, stress):
    """The curve up to its maximum strain so far (interpolation needs increasing abscissae)."""
    keep = np.concatenate([[True], strain[1:] > np.maximum.accumulate(strain)[:-1]])
    return strain[keep], stress[keep]


# ---- one run of each method ---------------------------------------------------------------------

def run_fe(problem: str, element: float, shared: dict, store: RunStore, progress=True) -> dict:
    from continuum.fe import solver as fe

    scene = fe_scene(problem, element, shared)
    r = store.run(scene, fe, progress)
    s = r.series
    row = {"method": "fe", "resolution": f"{scene.resolution.nx}x{scene.resolution.ny}", "dx": element,
           "N": r.resolution["elements"], "h": float("nan"), "wall_s": r.wall_seconds,
           "updates_per_second": r.counters["element_updates"] / max(r.wall_seconds, 1e-12),
           "update_unit": "element-updates/s", "status": "ok"}
    if problem == "tension":
        curve = {"time": s["time"], "strain": s["strain"], "stress": s["centre_stress"]}
        row.update(tension_curve(s["time"], s["strain"], s["centre_stress"], flow_stress(scene)))
        x0, x = r.snapshot_arrays(0)["x"], r.snapshot_arrays(-1)["x"]  # the first snapshot is the reference
        row["neck_position"] = abs(neck_position(x0[:, 0], x, scene.resolution.nx // 4))
        return {"row": row, "curve": curve}
    row.update(residual_velocity=r.final["residual_velocity"], max_deflection=r.final["max_deflection"],
               perforated=bool(r.final["perforated"]))
    return {"row": row, "curve": {"time": s["time"], "ball_vy": s["ball_vy"]}}


def run_spam(problem: str, dx: float, h_dx: float, dt_dx: float, shared: dict, store: RunStore, progress=True,
             extra=()) -> dict:
    from spam import solver
    from spam.core.result import SimulationError

    scene = spam_scene(problem, dx, h_dx, dt_dx, shared, extra=extra)
    base = {"method": "spam", "resolution": f"dx={dx:g}", "dx": dx, "h": h_dx * dx}
    try:
        r = store.run(scene, solver, progress)
    except SimulationError as exc:  # blown up: a row that says where and when; the last good state is on disk
        return {"row": {**base, "h_dx": h_dx, "N": int(np.prod(scene.initial.counts)), "status": f"blown up: {exc}",
                        "wall_s": float("nan"), "updates_per_second": float("nan"),
                        "update_unit": "particle-updates/s"}, "curve": {}}
    s = r.series
    wall = r.wall_seconds
    row = {**base, "h_dx": h_dx, "N": int(r.resolution["N"]), "wall_s": wall,
           "updates_per_second": r.counters["particle_updates"] / max(wall, 1e-12),
           "update_unit": "particle-updates/s", "status": "ok"}
    if problem == "penetration":
        perforated = ball_through(scene, s)
        speed = float(np.hypot(s["ball_vx"][-1], s["ball_vy"][-1]))
        row.update(residual_velocity=speed if perforated else 0.0, max_deflection=float(np.max(s["deflection"])),
                   perforated=perforated)
        return {"row": row, "curve": {"time": s["time"], "ball_vy": s["ball_vy"]}}
    curve = spam_tension_history(r, scene, dx)
    row.update(tension_curve(curve["time"], curve["strain"], curve["stress"], flow_stress(scene)))
    row["neck_position"] = abs(curve.pop("neck_position"))
    return {"row": row, "curve": curve}


def spam_tension_history(result, scene, dx: float) -> dict:
    """Strain, centre-section stress and neck from the run's snapshots (the same definitions as the FE probes)."""
    rates, D = result.rates, 2
    length0 = scene.domain.upper[0] - scene.domain.lower[0]
    x0 = None
    times, strains, stresses = [], [], []
    for k in range(len(result.snapshots)):
        a = result.snapshot_arrays(k)
        y = a["y"]
        f = rates.evaluate(y, float(a["time"]))
        if x0 is None:
            x0 = y[:, :D].copy()
            centre = np.abs(x0[:, 0] - 0.5 * (scene.domain.lower[0] + scene.domain.upper[0])) < dx
        x = f["x"]
        times.append(float(a["time"]))
        strains.append((np.ptp(x[:, 0]) + dx) / length0 - 1.0)
        stresses.append(float(f["stress"][centre, 0, 0].mean()))
    return {"time": times, "strain": strains, "stress": stresses,
            "neck_position": neck_position(x0[:, 0], x, int(round(length0 / dx)) // 4)}


def solid_run(problem: str, method: str, size: float, h_dx: float, dt_dx: float, shared: dict, stores: tuple,
              progress: bool, extra=(), echo=print) -> dict:
    """One run of a sweep, FE at element size `size` or SPAM at spacing `size`, through the run store `stores` (its
    folder and the earlier ones): what a worker of an executor runs (comparisons/executors.py)."""
    store = RunStore(*stores, echo=echo)
    if method == "fe":
        return run_fe(problem, size, shared, store, progress)
    return run_spam(problem, size, h_dx, dt_dx, shared, store, progress, extra)


# ---- the comparison -------------------------------------------------------------------------------

COLUMNS = ("problem", "method", "resolution", "dx", "N", "h", "h_dx", "status", "wall_s", "updates_per_second",
           "update_unit")


def differences(rows: list[dict], problem: str) -> None:
    """Add each particle row's difference from the FE reference (the finest FE row), quantity by quantity."""
    fe = [r for r in rows if r["method"] == "fe"]
    if not fe:
        return
    ref = min(fe, key=lambda r: r["dx"])
    for r in rows:
        for q in PROBLEMS[problem].quantities:
            if q in r and q in ref and q != "perforated" and q != "curve_difference":
                r[f"{q}_diff"] = float(r[q]) - float(ref[q])
        if "perforated" in r and "perforated" in ref:
            r["perforated_agrees"] = r["perforated"] == ref["perforated"]


def score(rows: list[dict], curves: dict, problem: str) -> None:
    """Differences from the reference (the finest FE row) and, for tension, each particle curve's difference from
    the reference curve; rows and curves are in the same (run) order."""
    differences(rows, problem)
    if problem != "tension":
        return
    tagged = list(zip(rows, curves))
    fe = [(r["dx"], tag) for r, tag in tagged if r["method"] == "fe"]
    if not fe:
        return
    reference = curves[min(fe)[1]]
    for r, tag in tagged:
        if r["method"] == "spam" and curves[tag]:
            r["curve_difference"] = curve_difference(curves[tag], reference)


@dataclass(frozen=True)
class Options:
    """What every run of a solid comparison shares: h/dx values, SPAM's time step per unit spacing, the FE element
    sizes (the finest is the reference; None: the problem's default), the window load's ramp time (tension), the
    ball's speed (penetration), the run length (None: 1.2 t_load or 160), the threshold bisection (penetration)
    and `--spam-set` overrides of the particle scene."""

    h_dx: tuple = (3.0,)
    dt_dx: float = 0.1
    fe_element: object = None
    t_load: float = 2000.0
    speed: float = 0.5
    t_end: float | None = None
    threshold: bool = False
    spam_set: tuple = ()

    @property
    def h_dxs(self) -> tuple:
        return tuple(np.atleast_1d(self.h_dx).astype(float))

    def fe_elements(self, problem: str) -> tuple:
        return tuple(np.atleast_1d(self.fe_element or (1.0 if problem == "tension" else 0.5)).astype(float))

    def end(self, problem: str) -> float:
        return self.t_end if self.t_end is not None else 1.2 * self.t_load if problem == "tension" else 160.0


def plan_of(problem: str, dxs, options: Options) -> list[tuple]:
    """(tag, method, size, h/dx) of each run of the comparison: FE at each element size, then SPAM at each spacing
    and h/dx."""
    h_dxs = options.h_dxs
    return [(f"fe-{element:g}", "fe", element, float("nan")) for element in options.fe_elements(problem)] + [
        (f"spam-dx{dx:g}" + (f"-h{h:g}" if len(h_dxs) > 1 else ""), "spam", dx, h) for dx in dxs for h in h_dxs]


def compare(problem: str, dxs=(2.0, 1.0), options: Options = Options(), out=Path("runs/compare-tension"),
            progress=True, echo=print, earlier=(), executor=None) -> dict:
    """FE at each element size of `options` (the finest is the reference), then SPAM at each spacing dx and each
    h/dx, each run kept in the run store out/runs (which reuses the runs it, or the stores `earlier`, hold and
    resumes the stopped ones) and run by `executor` (comparisons.executors.Executor, default serial; the threshold
    bisection runs after them, one run at a time); rows written after each run, in the plan's order whatever the
    order of finishing (Ctrl-C keeps them)."""
    from comparisons.executors import Executor
    from comparisons.report import write_csv
    from spam.core.jsonio import write_json
    from spam.core.result import provenance

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    store = RunStore(out / "runs", earlier, echo)
    shared = shared_load(problem, options.t_load, options.speed, options.end(problem))
    rows, curves, finished = [], {}, {}
    report = {"problem": problem, "shared": shared, "h_dx": list(options.h_dxs), "dt_dx": options.dt_dx,
              "spam_set": list(options.spam_set), "provenance": provenance()}
    executor, plan = executor or Executor(), plan_of(problem, dxs, options)

    def record(i, res):
        """The rows and curves of the runs finished so far, in the plan's order, scored."""
        finished[i] = res
        rows[:] = [{"problem": problem, **finished[j]["row"]} for j in sorted(finished)]
        curves.clear()
        curves.update({plan[j][0]: {k: list(map(float, v)) for k, v in finished[j]["curve"].items()}
                       for j in sorted(finished)})
        score(rows, curves, problem)
        report.update(rows=rows, fits=fits(rows, problem), curves=curves)
        write_csv(out / "rows.csv", rows)
        write_json(out / "comparison.json", report)

    started = time.perf_counter()
    tasks = [(problem, method, size, h, options.dt_dx, shared, (store.folder, store.earlier),
              progress and executor.serial, options.spam_set) for _, method, size, h in plan]
    names = [f"{method} {'element' if method == 'fe' else 'dx'} {size:g}" + ("" if method == "fe" else f", h/dx {h:g}")
             for _, method, size, h in plan]
    executor.run(solid_run, tasks, record, names, [tag for tag, *_ in plan], echo)  # one tag, one run
    if options.threshold and problem == "penetration":
        report["thresholds"] = thresholds(dxs, options.h_dxs[0], options.dt_dx, min(options.fe_elements(problem)),
                                          options.end(problem), store, echo)
        write_json(out / "comparison.json", report)
    _summary(out, problem, rows, curves, report, time.perf_counter() - started, echo)
    return report


def _summary(out: Path, problem: str, rows, curves, report: dict, seconds: float, echo=print):
    """The comparison's plot, its table and fits on the screen."""
    from comparisons.figures.comparison_plots import comparison_plot
    from comparisons.report import markdown_table

    comparison_plot(out, problem, rows, curves, PROBLEMS[problem].quantities[0])
    show = [c for c in COLUMNS if c != "problem"] + [k for k in rows[-1] if k.endswith(("_diff", "_agrees"))
                                                      or k in PROBLEMS[problem].quantities]
    echo(markdown_table(rows, list(dict.fromkeys(show))))
    for f in report["fits"]:
        echo(f["verdict"])
    echo(f"total wall {seconds:.0f} s; wrote {out / 'rows.csv'}, {out / 'comparison.json'}")


def rescore(out: Path, echo=print) -> dict:
    """Recompute the differences, curve differences and fits of a finished comparison from its comparison.json
    (the stored rows and curves; no new runs)."""
    from comparisons.report import markdown_table, write_csv
    from spam.core.jsonio import nan_for_null, write_json

    out = Path(out)
    report = json.loads((out / "comparison.json").read_text())
    report["rows"] = nan_for_null(report["rows"])
    problem, rows, curves = report["problem"], report["rows"], report["curves"]
    for r in rows:
        if "neck_position" in r:
            r["neck_position"] = abs(r["neck_position"])
        r.pop("curve_difference", None)
    score(rows, curves, problem)
    report.update(rows=rows, fits=fits(rows, problem))
    write_csv(out / "rows.csv", rows)
    write_json(out / "comparison.json", report)
    keys = [k for k in rows[-1] if k.endswith("_diff") or k in PROBLEMS[problem].quantities]
    echo(markdown_table(rows, ["method", "resolution", "N", "wall_s"] + keys))
    for f in report["fits"]:
        echo(f["verdict"])
    return report


def perforation_threshold(perforates, low=0.25, high=1.0, tolerance=0.05):
    """Bisection on the ball speed between a speed that does not perforate and one that does."""
    history = []
    if not perforates(high):
        return {"threshold": float("nan"), "note": f"no perforation at {high}", "history": history}
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        p = perforates(mid)
        history.append({"speed": mid, "perforated": p})
        low, high = (low, mid) if p else (mid, high)
    return {"threshold": 0.5 * (low + high), "uncertainty": 0.5 * (high - low), "history": history}


def thresholds(dxs, h_dx, dt_dx, fe_element, t_end, store: RunStore, echo=print) -> list[dict]:
    """The perforation threshold speed of the FE run and of SPAM at each spacing."""
    def fe_perforates(v):
        shared = shared_load("penetration", 0.0, v, t_end)
        return run_fe("penetration", fe_element, shared, store, False)["row"]["perforated"]

    rows = [{"method": "fe", "dx": fe_element, **perforation_threshold(fe_perforates)}]
    for dx in dxs:
        def spam_perforates(v, dx=dx):
            shared = shared_load("penetration", 0.0, v, t_end)
            return run_spam("penetration", dx, h_dx, dt_dx, shared, store, False)["row"]["perforated"]
        rows.append({"method": "spam", "dx": dx, **perforation_threshold(spam_perforates)})
    for r in rows:
        echo(f"perforation threshold, {r['method']} dx = {r['dx']:g}: {r['threshold']:.3f} +- "
             f"{r.get('uncertainty', float('nan')):.3f}")
    return rows


def fits(rows: list[dict], problem: str) -> list[dict]:
    """Per h/dx, the observed order of each particle-FE difference in 1/dx (= N^(1/2) at fixed body size); at one
    spacing with several h/dx, a plain statement of how the difference moves with h (no limit is expected there:
    at fixed N a smaller h only means fewer neighbours)."""
    spam = [r for r in rows if r["method"] == "spam" and r["status"] == "ok"]
    out = []
    for q in PROBLEMS[problem].quantities:
        key = "curve_difference" if q == "curve_difference" else f"{q}_diff"
        have = [r for r in spam if key in r and np.isfinite(r[key])]
        for h in sorted({r["h_dx"] for r in have}):
            pts = [(1.0 / r["dx"], r[key]) for r in have if r["h_dx"] == h]
            fit = observed_order([p[0] for p in pts], [p[1] for p in pts])
            out.append({"quantity": q, "h_dx": h, "sweep": "N", **fit,
                        "verdict": verdict(f"{problem} {q} (SPAM - FE), h/dx = {h:g}", fit)})
        for dx in sorted({r["dx"] for r in have}):
            at = sorted((r["h_dx"], r[key]) for r in have if r["dx"] == dx)
            if len(at) > 1:
                out.append({"quantity": q, "dx": dx, "sweep": "h", "points": len(at), "order": float("nan"),
                            "verdict": f"{problem} {q} (SPAM - FE) at dx = {dx:g} against h/dx: " +
                            ", ".join(f"{h:g}: {d:+.4g}" for h, d in at)})
    return out
