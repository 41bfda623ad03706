"""The plots a comparison draws of its own runs (`spamcv compare`), kept below both the comparisons and the book
figures that reuse them: the Rayleigh-Benard KE histories, work-precision and convergence plots, and the
tension/penetration curves. Saved one way, by comparisons/figures/plot.py; each function returns its Figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures.plot import plt, save, signed_axis

#: marker, colour and legend name of each kind of work-precision row
KINDS = {"spam": ("o", "C0", "SPAM"), "fd": ("s", "k", "grid, measured by this comparison"),
         "stored": ("D", "0.55", "grid convergence study, stored (not measured in this run)")}
#: the error measures of the convergence plot: axis label, and whether the measure is signed
MEASURES = {"ke_error": ("KE / KE_grid - 1 at the run's end", True),
            "ke_field_error": ("smoothed-field KE / KE_grid - 1", True),
            "velocity_l2": ("velocity L2 error, relative", False),
            "temperature_l2": ("temperature L2 error, relative", False)}


def ke_histories(path, grid_history, grid_label: str, histories: dict, title: str, t_end=None, start="rest"):
    """Kinetic-energy histories in book units of the SPAM runs {label: (t, KE)} against the grid's (t, KE), with
    the CSV behind them. Runs from rest are drawn against the grid's history from the same rolls [the style of
    book Fig. 5.12]; runs started from the grid's steady state (`start` 'grid') on the time since that start,
    against the grid's steady value (the end of its history), a horizontal line."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if start == "rest":
        time, xlabel = "t_book", "time (book units, H = 50)"
        ax.plot(*grid_history, "k-", lw=2, label=grid_label)
        rows = [{"source": "grid", time: t, "ke_book": k} for t, k in zip(*grid_history)]
    else:
        time, xlabel = "t_since_start_book", "time since the start from the grid's steady state (book units, H = 50)"
        steady = grid_history[1][-1]
        ax.axhline(steady, color="k", lw=2, label=f"{grid_label}, steady state")
        rows = [{"source": "grid steady state", time: 0.0, "ke_book": steady}]
    for label, (times, ke) in histories.items():
        ax.plot(times, ke, lw=1.2, label=label)
        rows += [{"source": label, time: t, "ke_book": k} for t, k in zip(times, ke)]
    if t_end is not None:
        ax.set_xlim(0, t_end)
    ax.set(xlabel=xlabel, ylabel="kinetic energy (book units, M = 5000)", title=title)
    ax.legend(fontsize=7)
    save(fig, path, rows)
    return fig


def _kind(row: dict) -> str:
    """The KINDS entry of a work-precision row."""
    return "stored" if row["source"].startswith("stored") else row["solver"]


def work_precision_plot(path, table: list[dict]):
    """Error against wall time of the rows of the work-precision table (`report.work_precision`): filled at the
    cost including the start the run needed, open at the run's own cost where that is less (joined by a dotted
    line); the levels of the stored grid study marked as stored. Each point is numbered, and the key beside the
    plot names its run and states both costs."""
    fig, (ax, key) = plt.subplots(1, 2, figsize=(13, 5.5), width_ratios=(3, 2))
    shown = [r for r in table if r["ke_error"] > 0]
    for kind, (marker, colour, name) in KINDS.items():
        pts = [r for r in shown if _kind(r) == kind]
        if not pts:
            continue
        ax.loglog([r["wall_seconds_with_start"] for r in pts], [r["ke_error"] for r in pts], marker, color=colour,
                  ls="none", label=name)
        started = [r for r in pts if r["wall_seconds"] < r["wall_seconds_with_start"]]
        if started:
            ax.loglog([r["wall_seconds"] for r in started], [r["ke_error"] for r in started], marker, color=colour,
                      mfc="none", ls="none", label=f"{name}: the run alone, without the start it needed")
        for r in started:
            ax.plot([r["wall_seconds"], r["wall_seconds_with_start"]], [r["ke_error"]] * 2, ":", color=colour, lw=0.8)
    lines = []
    for number, r in enumerate(shown, 1):
        ax.annotate(str(number), (r["wall_seconds_with_start"], r["ke_error"]), xytext=(4, 3),
                    textcoords="offset points", fontsize=7)
        start = r["wall_seconds_with_start"] - r["wall_seconds"]
        lines.append(f"{number}. {r['run']}{', stored' if _kind(r) == 'stored' else ''}: "
                     f"{r['wall_seconds']:.3g} s" + (f" + {start:.3g} s for its start" if start > 0 else ""))
    ax.set(xlabel="wall seconds, including the start each run needed (open: the run alone)",
           ylabel="|KE / KE_limit - 1| (KE_limit: the grid study's Richardson limit)",
           title="What accuracy costs: work-precision")
    key.axis("off")
    key.text(0.0, 1.0, "\n".join(lines), va="top", fontsize=6.5, transform=key.transAxes)
    key.legend(*ax.get_legend_handles_labels(), loc="lower left", fontsize=7)
    save(fig, path)
    return fig


def convergence_plot(path, rows: list[dict]):
    """Each error measure of the SPAM rows against N, one panel per measure and one line per h/dx, walls, remedy,
    integrator and start: the signed KE errors on a symmetric-log axis (a sign change shows), the L2 norms
    log-log."""
    lines = {}
    for r in sorted((r for r in rows if r["solver"] == "spam"), key=lambda r: r["N"]):
        key = f"h/dx = {r['h_dx']:g}, {r['walls']}, {r['remedy']}, {r['integrator']}, from {r['start']}"
        lines.setdefault(key, []).append(r)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    for ax, (measure, (ylabel, signed)) in zip(axes.flat, MEASURES.items()):
        values = []
        for label, members in lines.items():
            pts = [(m["N"], m[measure]) for m in members if np.isfinite(m[measure])]
            if pts:
                ax.plot(*zip(*pts), "o-", label=label)
                values += [v for _, v in pts]
        ax.set_xscale("log")
        if signed:
            signed_axis(ax, values)
        else:
            ax.set_yscale("log")
        ax.set(xlabel="N", ylabel=ylabel, title=measure)
    axes.flat[0].legend(fontsize=6)
    fig.suptitle("SPAM against the grid: each error against N (KE errors signed)")
    save(fig, path)
    return fig


def comparison_plots(out: Path, histories: dict, grid, rows: list[dict], wp: list[dict]) -> dict:
    """The plots of a Rayleigh-Benard comparison in `out`, {name: Figure}: ke_history.png (with its CSV),
    work_precision.png and convergence.png (their numbers are in work_precision.csv and rows.csv). The runs of a
    comparison share one start (`Options.start`), which sets the KE plot's time axis and reference."""
    start = next(r["start"] for r in rows if r["solver"] == "spam")
    title = ("Rayleigh-Benard kinetic energy, SPAM and grid (book Fig. 5.12)" if start == "rest" else
             "Rayleigh-Benard kinetic energy, SPAM started from the grid's steady state")
    return {"ke_history": ke_histories(out / "ke_history.png", (grid.time, grid.ke_history_book),
                                       f"grid {grid.nx} x {grid.ny}", histories, title, start=start),
            "work_precision": work_precision_plot(out / "work_precision.png", wp),
            "convergence": convergence_plot(out / "convergence.png", rows)}


def comparison_plot(out: Path, problem: str, rows: list[dict], curves: dict, quantity: str):
    """compare-<problem>.png of `spamcv compare tension|penetration`: the response curves of every run on one
    plot (stress against strain, or the ball's v_y against time), and the signed difference SPAM - FE (the finest
    mesh, the reference) of `quantity` against wall time, every run labelled (the numbers are in rows.csv)."""
    x, y = ("strain", "stress") if problem == "tension" else ("time", "ball_vy")
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for tag, c in curves.items():
        if c:  # a run that blew up has no curve
            a.plot(c[x], c[y], label=tag)
    a.set(xlabel=x, ylabel="centre-section stress" if problem == "tension" else "ball v_y", title=problem)
    a.legend()
    diff = f"{quantity}_diff"
    values = []
    for method, marker in (("fe", "s"), ("spam", "o")):
        pts = [r for r in rows if r["method"] == method and np.isfinite([r["wall_s"], r.get(diff, np.nan)]).all()]
        if not pts:  # every run of the method blew up
            continue
        b.plot([r["wall_s"] for r in pts], [r[diff] for r in pts], marker, ls="none", label=method.upper())
        for r in pts:
            label = (f"dx = {r['dx']:g}, h/dx = {r['h_dx']:g}, N = {r['N']}" if method == "spam" else
                     f"{r['resolution']} elements")
            b.annotate(label, (r["wall_s"], r[diff]), xytext=(4, 3), textcoords="offset points", fontsize=7)
        values += [r[diff] for r in pts]
    b.set_xscale("log")
    signed_axis(b, values)
    b.margins(0.15)  # room for the labels
    b.set(xlabel="wall time [s]", ylabel=f"{quantity}: SPAM - FE (finest mesh), signed",
          title="difference against cost")
    b.legend()
    save(fig, out / f"compare-{problem}.png")
    return fig
