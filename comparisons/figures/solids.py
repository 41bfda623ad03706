"""Book Figures 9.5, 9.6, 9.8, 9.9 and 9.10: the particle methods of chapter 9 on their own parameter sets.

Each figure runs the book's scene (data/scenes/book-9.*), draws particle snapshots (with the rigid ball where there
is one), writes the positions behind every panel as CSV, and compares what the book reports in words with what we
measure: where the neck forms, whether the ball bounces, cracks or perforates the plate.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons.figures.plot import plt, save
from comparisons.report import book_entry, write_csv
from comparisons.solids import ball_through, neck_position
from spam.core.paths import SCENES
from spam.effects import windows_of

#: tension load time of the figures: the book's 20 000 costs hours here (see README), 2000 is still quasi-static
#: (about 25 sound crossings of the bar); --quick uses 300
T_LOAD, T_LOAD_QUICK = 2000.0, 300.0


def _run(scene_file: str, out: Path, changes: dict):
    from comparisons.solvers import load_scene, solver_module

    scene = load_scene(SCENES / scene_file, changes)
    return scene, solver_module(scene.solver).run(scene, out_dir=out, progress=True)


def _snapshot(result, time: float) -> dict:
    """The stored snapshot nearest to `time`."""
    k = int(np.argmin([abs(s["time"] - time) for s in result.snapshots]))
    return result.snapshot_arrays(k)


def _panels(path: Path, panels, title: str, ball_radius=None, columns: int = 1):
    """Particles of each panel (label, y-state rows, ball row or None) on one figure; CSV of every panel."""
    rows = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(6.5 * columns, 2.3 * rows), squeeze=False)
    for ax, (label, x, ball) in zip(axes.ravel(), panels):
        ax.scatter(x[:, 0], x[:, 1], s=1.0, c="k")
        if ball is not None:
            ax.add_patch(plt.Circle(ball, ball_radius, fill=False, color="tab:red"))
        ax.set_aspect("equal")
        ax.set_title(label, fontsize=9)
        ax.axis("off")
    for ax in axes.ravel()[len(panels):]:
        ax.axis("off")
    fig.suptitle(title, fontsize=10)
    save(fig, path, dpi=130)
    for i, (label, x, ball) in enumerate(panels):
        write_csv(path.with_name(f"{path.stem}_panel{i}.csv"), [{"x": a, "y": b} for a, b in x[:, :2]])


# ---- tension: Figs. 9.3, 9.5 and 9.6 --------------------------------------------------------------------

def pieces(x, reach: float = 1.5, smallest: float = 0.05) -> int:
    """Number of fragments holding at least `smallest` of the particles (neighbours closer than `reach`)."""
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    graph = cKDTree(x).sparse_distance_matrix(cKDTree(x), reach, output_type="coo_matrix")
    _, labels = connected_components(graph, directed=False)
    sizes = np.bincount(labels)
    return int((sizes >= smallest * x.shape[0]).sum())


def figure_9_3(out: Path, quick: bool) -> list[dict]:
    """Standard MD tension (book 9.3-9.4): a phi_{4,8} crystal pulled by the windows slips and breaks near
    t = 618 at total loads of about +-130 (sigma_xx ~ 6, eps_xx ~ 0.10), then lies in four pieces. --quick loads
    four times faster to the same final load."""
    from comparisons.solvers import load_scene

    scale = 4.0 if quick else 1.0
    base = load_scene(SCENES / "book-9.3-md-tension.toml")
    t_max, t_end = base.effects.body_force_windows.t_max / scale, base.time.t_end / scale
    steps = int(round(t_end / base.time.dt))
    scene, result = _run("book-9.3-md-tension.toml", out / "run", {
        "effects.body_force_windows.t_max": t_max, "time.t_end": t_end, "output.snapshots": steps // 128,
        "output.every": max(1, steps // 400)})
    x0 = result.snapshot_arrays(0)["y"][:, :2]
    length0, width0 = np.ptp(x0[:, 0]) + 1.0, np.ptp(x0[:, 1]) + np.sqrt(3.0) / 2.0
    windows = windows_of(scene)  # the load the run's body-force unit applies (spam/effects/body_force_windows.py)
    right_profile = float((result.model.mass * windows.profile(x0[:, 0]))[x0[:, 0] > 0].sum())
    rows = []
    for k in range(len(result.snapshots)):
        a = result.snapshot_arrays(k)
        x, t = a["y"][:, :2], float(a["time"])
        load = windows.amplitude(t) * right_profile
        rows.append({"time": t, "strain": (np.ptp(x[:, 0]) + 1.0) / length0 - 1.0, "load": load,
                     "sigma_xx": load / width0, "largest_gap": _largest_gap(x)})
    write_csv(out / "fig9.3_history.csv", rows)
    broken = [r for r in rows if r["largest_gap"] > 2.0]
    first = broken[0] if broken else {"time": math.nan, "strain": math.nan, "load": math.nan, "sigma_xx": math.nan}
    before = rows[max(0, rows.index(broken[0]) - 1)] if broken else rows[-1]
    last = result.snapshot_arrays(-1)["y"][:, :2]
    panels = [(f"t = {r['time']:.0f}, load {r['load']:.0f}", _snapshot(result, r["time"])["y"][:, :2], None)
              for r in (rows[len(rows) // 2], before)] + [(f"t = {t_end:.0f}, {pieces(last)} pieces", last, None)]
    _panels(out / "fig9.3_snapshots.png", panels, "Fig. 9.3: MD tension, phi_{4,8} crystal (book 9.3)")
    return [book_entry("time of the first break (gap > 2 spacings), book load schedule", 618.0,
                       first["time"] * scale, "snapshots every 1/128 of the run"),
            book_entry("total load per half at the break", 130.0, first["load"]),
            book_entry("sigma_xx = load / width at the break", 6.0, first["sigma_xx"]),
            book_entry("overall strain at the break (book: eps_xx near the centre)", 0.10, first["strain"]),
            book_entry("pieces at the end", 4.0, float(pieces(last)))]


def _tension(out: Path, quick: bool, scene_file: str, name: str, book_text: str) -> list[dict]:
    from comparisons.solvers import load_scene

    t_load = T_LOAD_QUICK if quick else T_LOAD
    t_end = 1.25 * t_load
    steps = int(round(t_end / load_scene(SCENES / scene_file).time.dt))
    scene, result = _run(scene_file, out / "run", {"effects.body_force_windows.t_max": t_load, "time.t_end": t_end,
                                                    "output.snapshots": steps // 12,
                                                    "output.every": max(1, steps // 400)})
    x0 = result.snapshot_arrays(0)["y"][:, :2]
    times = np.linspace(0.0, t_end, 4)[1:]
    panels = []
    for t in times:
        x = _snapshot(result, t)["y"][:, :2]
        panels.append((f"t = {t:.0f} (load {min(t / t_load, 1.0):.2f} of the maximum)", x, None))
    _panels(out / f"{name}_snapshots.png", panels, f"{name}: {book_text}")
    neck = neck_position(x0[:, 0], panels[-1][1], 24)
    gap = _largest_gap(panels[-1][1])
    return [book_entry("neck position x (book: the centre, the taper's narrowest section)", 0.0, neck,
                       "absolute distance; relative difference undefined at 0"),
            book_entry("separated at the end (largest gap along x > 2 spacings)", 1.0, float(gap > 2.0),
                       f"largest gap {gap:.2f}; load time {t_load:g} (book 20000)")]


def _largest_gap(x) -> float:
    """Largest empty interval along x between particles (a separation of the bar into pieces)."""
    xs = np.sort(x[:, 0])
    return float(np.max(np.diff(xs))) if xs.size > 1 else 0.0


def figure_9_5(out: Path, quick: bool) -> list[dict]:
    """SPAM-like molecular dynamics tension (book 9.6): one neck at the centre, three equally spaced snapshots."""
    return _tension(out, quick, "book-9.6-spamlike-md-tension.toml", "fig9.5",
                    "SPAM-like MD tension, one neck at the centre (book 9.6)")


def figure_9_6(out: Path, quick: bool) -> list[dict]:
    """SPAM tension (book 9.7): plastic deformation, necking at the centre, then separation."""
    return _tension(out, quick, "book-9.7-spam-tension.toml", "fig9.6",
                    "SPAM tension: plastic necking, then separation (book 9.7)")


# ---- penetration: Figs. 9.8, 9.9 and 9.10 --------------------------------------------------------

def outcome(scene, result) -> str:
    """'perforation': the ball is wholly beyond the plate's far surface (`spam.core.perforation.perforated`) or coasts
    forward through a hole it has opened (out of contact over the last tenth of the run, moving away from the plate's
    centre of mass in its original direction); 'bounce': moving back out; 'embedded': neither."""
    s = result.series
    direction = math.copysign(1.0, scene.projectile.velocity[1])
    if ball_through(scene, s):
        return "perforation"
    tail = max(2, len(s["time"]) // 10)
    t, shift = np.asarray(s["time"][-tail:]), np.asarray(s["body_shift"][-tail:])
    relative = direction * (s["ball_vy"][-1] - np.polyfit(t, shift, 1)[0])
    if max(s["contact_energy"][-tail:]) == 0.0 and relative > 0.0:
        return "perforation"
    if direction * s["ball_vy"][-1] < 0:
        return "bounce"
    return "embedded"


def far_row_opening(x0, x, direction: float) -> float:
    """Largest gap along x between neighbouring particles of the plate's far-surface row (the row the ball meets
    last): a crack through the plate opens it [book 9.11, v = 2]."""
    far = direction * x0[:, 1] >= np.max(direction * x0[:, 1]) - 0.25
    return _largest_gap(x[far])


def _penetration(out: Path, scene_file: str, name: str, speeds, thickness: float, extra=None,
                 labels=None) -> tuple[list, list]:
    """One run per speed; the panel at 4 plate thicknesses / speed after first contact (book 9.11), the outcome at
    twice that time (the ball has then left, or stays); (panels, rows)."""
    from comparisons.solvers import load_scene

    dt = load_scene(SCENES / scene_file).time.dt
    panels, rows = [], []
    for k, v in enumerate(speeds):
        t_snap = 4.0 * thickness / v
        steps = int(round(2.0 * t_snap / dt))
        changes = {"projectile.velocity": [0.0, -v], "time.t_end": 2.0 * t_snap, "output.snapshots": steps // 2,
                   "output.every": max(1, steps // 400), **(extra[k] if extra else {})}
        tag = labels[k] if labels else f"v{v:g}"
        scene, result = _run(scene_file, out / tag, changes)
        snap = _snapshot(result, t_snap)["y"]
        result_outcome = outcome(scene, result)
        x0, last = result.snapshot_arrays(0)["y"][:-1, :2], result.snapshot_arrays(-1)["y"][:-1, :2]
        opening = far_row_opening(x0, last, math.copysign(1.0, scene.projectile.velocity[1]))
        panels.append((f"{tag}: t = {t_snap:.3g}; at t = {2 * t_snap:.3g}: {result_outcome}", snap[:-1, :2],
                       snap[-1, :2]))
        rows.append({"run": tag, "speed": v, "outcome": result_outcome, "far_row_opening": opening,
                     "ball_vy_end": result.series["ball_vy"][-1],
                     "max_deflection": float(np.max(result.series["deflection"])), "wall_s": result.wall_seconds,
                     "R": scene.projectile.radius})
    write_csv(out / f"{name}_runs.csv", rows)
    return panels, rows


def _agrees(rows, speed, expected: str) -> dict:
    ours = next(r["outcome"] for r in rows if r["speed"] == speed)
    return book_entry(f"v = {speed:g}: {expected} (1 = as the book)", 1.0, float(ours == expected), f"ours: {ours}")


def figure_9_8(out: Path, quick: bool) -> list[dict]:
    """Standard MD penetration (book 9.11) at ball speeds 1, 2, 4, 8: bounce, crack, perforation with debris."""
    speeds = (1.0, 4.0) if quick else (1.0, 2.0, 4.0, 8.0)
    panels, rows = _penetration(out, "book-9.11-md-penetration.toml", "fig9.8", speeds, 10.5)
    _panels(out / "fig9.8_snapshots.png", panels, "Fig. 9.8: MD penetration, phi_{4,8} plate (book 9.11)", 5.0)
    entries = [_agrees(rows, 1.0, "bounce"), _agrees(rows, 4.0, "perforation")]
    if not quick:
        entries.append(_agrees(rows, 8.0, "perforation"))
        v2 = rows[1]
        entries.append(book_entry("v = 2: the plate cracks (far-surface row opened by more than 2 spacings; 1 = as "
                                  "the book)", 1.0, float(v2["far_row_opening"] > 2.0),
                                  f"opening {v2['far_row_opening']:.2f}, ball: {v2['outcome']}"))
        v1 = rows[0]
        entries.append(book_entry("v = 1: the plate does not crack (opening below 2 spacings)", 1.0,
                                  float(v1["far_row_opening"] <= 2.0), f"opening {v1['far_row_opening']:.2f}"))
    return entries


def figure_9_9(out: Path, quick: bool) -> list[dict]:
    """SPAM-like MD penetration (book 9.12): the slow ball bounces after plastic strain, the fast one craters."""
    speeds = (0.5, 2.0) if quick else (0.5, 1.0, 2.0, 4.0)
    panels, rows = _penetration(out, "book-9.12-spamlike-md-penetration.toml", "fig9.9", speeds, 10.5)
    _panels(out / "fig9.9_snapshots.png", panels, "Fig. 9.9: SPAM-like MD penetration (book 9.12)", 5.0)
    return [_agrees(rows, 0.5, "bounce"), _agrees(rows, speeds[-1], "perforation")]


def figure_9_10(out: Path, quick: bool) -> list[dict]:
    """SPAM penetration (book 9.13) at speed 1, and the sensitivity to the unstated Y and sigma_tensile: each halved
    and doubled about the scene's Y = 0.01 B, sigma_t = 0.05 B."""
    from comparisons.solvers import load_scene

    base = load_scene(SCENES / "book-9.13-spam-penetration.toml")
    Y, st = base.effects.plasticity.yield_stress, base.effects.tensile_failure.stress
    variants = [("scene", {})] if quick else [
        ("scene", {}), ("Y x 0.5", {"effects.plasticity.yield_stress": Y / 2}),
        ("Y x 2", {"effects.plasticity.yield_stress": 2 * Y}),
        ("sigma_t x 0.5", {"effects.tensile_failure.stress": st / 2}),
        ("sigma_t x 2", {"effects.tensile_failure.stress": 2 * st})]
    labels = [v[0] for v in variants]
    panels, rows = _penetration(out, "book-9.13-spam-penetration.toml", "fig9.10", [1.0] * len(variants), 24.0,
                                extra=[v[1] for v in variants],
                                labels=[lab.replace(" ", "_") for lab in labels])
    _panels(out / "fig9.10_snapshots.png", panels, "Fig. 9.10: SPAM penetration, speed 1, and sensitivity to Y, "
            "sigma_t (book 9.13)", base.projectile.radius, columns=2 if len(panels) > 1 else 1)
    return [book_entry(f"{r['run']}: perforated (book: a typical penetration)", 1.0,
                       float(r["outcome"] == "perforation"), f"ours: {r['outcome']}, ball v_y {r['ball_vy_end']:.3f}")
            for r in rows]
