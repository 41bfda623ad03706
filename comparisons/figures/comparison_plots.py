"""The plots a comparison draws of its own runs (`spamcv compare`), kept below both the comparisons and the book
figures that reuse them: the Rayleigh-Benard KE histories, work-precision and convergence plots, and the
tension/penetration curves. Saved one way, by comparisons/figures/plot.py."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures.plot import curves, plt, save


def ke_histories(path, grid_history, grid_label: str, histories: dict, title: str, t_end=None):
    """Kinetic-energy histories in book units, (t, KE) of the grid (thick, black) and {label: (t, KE)} of the
    SPAM runs, with the CSV behind them [the style of book Fig. 5.12]."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(*grid_history, "k-", lw=2, label=grid_label)
    rows = [{"source": "grid", "t_book": t, "ke_book": k} for t, k in zip(*grid_history)]
    for label, (times, ke) in histories.items():
        ax.plot(times, ke, lw=1.2, label=label)
        rows += [{"source": label, "t_book": t, "ke_book": k} for t, k in zip(times, ke)]
    if t_end is not None:
        ax.set_xlim(0, t_end)
    ax.set(xlabel="time (book units, H = 50)", ylabel="kinetic energy (book units, M = 5000)", title=title)
    ax.legend(fontsize=7)
    save(fig, path, rows)


def comparison_plots(out: Path, histories: dict, grid, rows: list[dict], wp: list[dict]):
    """The plots of a Rayleigh-Benard comparison in `out`: ke_history.png (Fig. 5.12 style, with its CSV),
    work_precision.png (error against wall time) and convergence.png (each error against N; their numbers are in
    work_precision.csv and rows.csv)."""
    ke_histories(out / "ke_history.png", (grid.time, grid.ke_history_book), f"grid {grid.nx} x {grid.ny}", histories,
                 "Rayleigh-Benard kinetic energy, SPAM and grid (book Fig. 5.12)")
    costs = {}
    for solver, marker, name in (("spam", "o", "SPAM"), ("fd", "s", "finite differences")):
        pts = [(r["wall_seconds"], r["ke_error"]) for r in wp if r["solver"] == solver and r["ke_error"] > 0]
        if pts:
            costs[name] = (*zip(*pts), marker)
    curves(out / "work_precision.png", costs, "wall seconds", "|KE / KE_converged - 1|",
           "What accuracy costs: work-precision", log="xy", size=(6, 4.2))
    errors = {}
    for measure in ("ke_error", "velocity_l2", "temperature_l2"):
        pts = sorted((r["N"], abs(r[measure])) for r in rows if r["solver"] == "spam" and r[measure] == r[measure])
        if pts:
            errors[measure] = (*zip(*pts), "o-")
    curves(out / "convergence.png", errors, "N", "error against the grid", log="xy", size=(6, 4.2))


def comparison_plot(out: Path, problem: str, rows: list[dict], curves: dict, quantity: str):
    """compare-<problem>.png of `spamcv compare tension|penetration`: the response curves of every run on one
    plot (stress against strain, or the ball's v_y against time), and the SPAM - FE difference of `quantity`
    against wall time (the numbers are in rows.csv)."""
    x, y = ("strain", "stress") if problem == "tension" else ("time", "ball_vy")
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for tag, c in curves.items():
        if c:  # a run that blew up has no curve
            a.plot(c[x], c[y], label=tag)
    a.set(xlabel=x, ylabel="centre-section stress" if problem == "tension" else "ball v_y", title=problem)
    a.legend()
    for r in rows:
        if r["method"] == "spam":
            e = max(abs(r.get(f"{quantity}_diff", np.nan)), 1e-12)
            b.loglog([r["wall_s"]], [e], "o")
            b.annotate(r["resolution"], (r["wall_s"], e))
    b.set(xlabel="wall time [s]", ylabel=f"|{quantity} SPAM - FE|", title="error against cost")
    save(fig, out / f"compare-{problem}.png")
