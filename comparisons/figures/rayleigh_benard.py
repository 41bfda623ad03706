"""Book Figures 5.10, 5.11 and 5.12: SPAM Rayleigh-Benard with static and dynamic mirrors against the grid, and
the plots of `spamcv compare rayleigh-benard` (KE histories, work-precision, convergence).

Figs. 5.10 and 5.12 come from one comparison run (static and dynamic mirrors from the book's initial rolls, and the
grid), kept in OUT/runs and reused by the other figure; Fig. 5.11 draws the boundary constructions from the very
image code the solver uses.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons import rayleigh_benard as rb
from comparisons.figures.comparison_plots import ke_histories
from comparisons.figures.plot import plt, save
from comparisons.report import book_entry, write_csv
from spam.core.jsonio import nan_for_null
from spam.core.result import read_result, scene_name

MIRRORS = ("static", "dynamic")


#: the particle scheme of the remedied Fig. 5.12 (README, "Keeping the arrangement ordered meets the grid")
REMEDY = "recommended+shifting"


def book_runs(out: Path, quick: bool, remedy: str = "book") -> tuple[dict, Path]:
    """The comparison behind Figs. 5.10 and 5.12: N = 5000, h/dx = 3, both mirrors from the initial rolls to
    t = 5000 (the book's run length) with particle scheme `remedy`; quick: N = 450 to t = 300. Kept beside OUT and
    reused when it is there."""
    N, t_book = (450, 300.0) if quick else (5000, 5000.0)
    target = Path(out).parent / (f"rayleigh-benard-5.10-N{N}-t{t_book:g}" + ("" if remedy == "book" else f"-{remedy}"))
    done = target / "comparison.json"
    if done.is_file():
        report = json.loads(done.read_text())
        report["rows"] = nan_for_null(report["rows"])
        have = {r["walls"] for r in report["rows"]
                if r["solver"] == "spam" and r["N"] == rb.rb_n(N) and r.get("remedy", "book") == remedy}
        if report["t_book"] == t_book and report["start"] == "rest" and have >= set(MIRRORS):
            return report, target
    cases = rb.cases_of([(N, 3.0)], MIRRORS, (remedy,))
    return rb.compare(cases, rb.Options("rigid", "rest", 0.2, t_book), 100, target), target


def _spam_rows(report):
    return {r["walls"]: r for r in report["rows"] if r["solver"] == "spam"}


def _run_folder(report, target: Path, row: dict) -> Path:
    """The run store folder of the SPAM run behind `row` (matched by its scene, which names walls and scheme)."""
    return next(target / f for f in report["run_dirs"].values() if scene_name(read_result(target / f)) == row["scene"])


def figure_5_12(out: Path, quick: bool, remedy: str = "book") -> list[dict]:
    """Kinetic-energy histories of the grid and of SPAM with static and dynamic mirrors [book 5.10, Fig. 5.12], with
    the book's particle scheme or with `remedy`."""
    report, _ = book_runs(out, quick, remedy)
    g = report["grid"]["history"]
    name = "fig5.12-kinetic-energy" + ("" if remedy == "book" else "-remedies")
    ke_histories(out / f"{name}.png", (g["t_book"], g["ke_book"]),
                 f"grid {report['grid']['nx']} x {report['grid']['ny']}",
                 {label: (h["t_book"], h["ke_book"]) for label, h in report["histories"].items()},
                 "Book Fig. 5.12: Rayleigh-Benard kinetic energy, Ra = 40 000"
                 + ("" if remedy == "book" else f", SPAM with {remedy}"), t_end=report["t_book"])
    spam = _spam_rows(report)
    ke_grid = report["grid"]["ke_book"]
    apart = abs(spam["static"]["ke_book"] - spam["dynamic"]["ke_book"]) / ke_grid
    off = min(abs(spam[w]["ke_error"]) for w in MIRRORS)
    N, scheme = spam["static"]["N"], "" if remedy == "book" else f" with {remedy}"
    stopped = [book_entry(f"{w} mirror{scheme}: run stopped at t", report["t_book"], spam[w]["t_book"],
                          spam[w]["status"]) for w in MIRRORS if spam[w].get("status", "").startswith("blown-up")]
    return stopped + [
        book_entry(f"static mirror{scheme}: KE error against the grid, N = {N}", 0.03,
                   abs(spam["static"]["ke_error"]),
                   "book 5.10: a few thousand particles agree with the grid within a few percent (static mirror)"),
        book_entry(f"dynamic mirror{scheme}: KE error against the grid, N = {N}", 0.03,
                   abs(spam["dynamic"]["ke_error"]),
                   "book 5.10: no improvement over static in two dimensions"),
        book_entry("KE difference static - dynamic over the smaller deviation from the grid", float("nan"),
                   apart / off if off else float("nan"),
                   "book 5.10: the two mirrors differ, but by less than either differs from the grid (< 1)"),
    ]


def figure_5_12_remedies(out: Path, quick: bool) -> list[dict]:
    """Fig. 5.12 with the convection remedies (REMEDY) in place of the book's particle scheme."""
    return figure_5_12(out, quick, REMEDY)


def figure_5_10(out: Path, quick: bool) -> list[dict]:
    """Particles and velocity arrows at the end of the static (top) and dynamic (bottom) runs [book Fig. 5.10]."""
    report, target = book_runs(out, quick)
    fig, axes = plt.subplots(2, 1, figsize=(8, 8.4))
    entries = []
    spam = _spam_rows(report)
    for ax, walls in zip(axes, MIRRORS):
        folder = _run_folder(report, target, spam[walls])
        run = read_result(folder)
        state = np.load(folder / run["snapshots"][-1]["npz"])
        x, v = state["x"], state["v"]
        scale = rb.H0 / rb.box_height(x.shape[0])
        ax.plot(x[:, 0], x[:, 1], ".", ms=1.5, color="0.6")
        step = max(1, x.shape[0] // 1250)
        longest = float(np.sqrt((v ** 2).sum(axis=1)).max())
        ax.quiver(x[::step, 0], x[::step, 1], v[::step, 0], v[::step, 1], angles="xy", scale_units="xy",
                  scale=longest / (2.5 * np.sqrt(step)), width=0.002)
        ax.set_aspect("equal")
        ax.set_title(f"{walls} mirror, N = {x.shape[0]}, t = {run['snapshots'][-1]['time'] * scale:.0f}, "
                     f"KE = {spam[walls]['ke_book']:.3g} (grid {report['grid']['ke_book']:.3g})")
        write_csv(out / f"fig5.10-{walls}.csv", [{"x": a, "y": b, "vx": c, "vy": d} for (a, b), (c, d) in zip(x, v)])
        entries.append(book_entry(f"{walls} mirror: velocity L2 error against the grid", float("nan"),
                                  spam[walls]["velocity_l2"], "book: two rolls, similar for both mirrors"))
    save(fig, out / "fig5.10-particles.png")
    return entries


def figure_5_11(out: Path, quick: bool) -> list[dict]:
    """The boundary constructions [book Fig. 5.11]: fixed wall particles, static mirror (images carry the wall
    temperature and v = 0) and dynamic mirror ((T, v)_image = 2 (T, v)_wall - (T, v)_particle), drawn from the
    solver's own images for a hot bottom wall, with the f0-interpolated wall temperature of each."""
    from spam.interpolation import ParticleSampler
    from spam.solver import initial_state

    T_wall = 1.5
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharey=True)
    entries, rows = [], []
    for ax, walls in zip(axes, ("fixed", "static", "dynamic")):
        scene = rb.spam_scene(450, 3.0, walls, "periodic")
        y, model, rates = initial_state(scene)
        n = model.n_mobile
        sampler = ParticleSampler(rates, y, 0.0)
        X, V, TT = sampler.sources()
        kind = np.array(["particle"] * n + ["wall particle"] * model.frozen + ["image"] * (X.shape[0] - y.shape[0]))
        near = X[:, 1] < 4.5
        kk = kind[near]
        sc = None
        for k, marker in (("particle", "o"), ("wall particle", "s"), ("image", "D")):
            sel = kk == k
            if sel.any():
                sc = ax.scatter(X[near][sel, 0], X[near][sel, 1], c=TT[near][sel], cmap="coolwarm", vmin=1.3, vmax=1.7,
                                marker=marker, s=30, edgecolors="k", linewidths=0.3, label=k)
        ax.quiver(X[near, 0], X[near, 1], V[near, 0], V[near, 1], angles="xy", scale_units="xy", scale=0.04, width=0.004)
        ax.axhline(0.0, color="k", lw=1.5)
        ax.set(xlim=(0, 12), ylim=(-6.5, 4.5), title=f"{walls}", xlabel="x")
        ax.legend(fontsize=7, loc="upper right")
        wall = np.column_stack([np.linspace(1, 11, 11), np.zeros(11)])
        T_on_wall = sampler.average(wall, TT)
        error = float(np.max(np.abs(T_on_wall - T_wall)))
        entries.append(book_entry(f"{walls}: largest error of the interpolated wall T (book: exact for the dynamic mirror)",
                                  0.0, error))
        rows += [{"construction": walls, "kind": a, "x": p[0], "y": p[1], "vx": q[0], "vy": q[1], "T": t}
                 for a, p, q, t in zip(kind[near], X[near], V[near], TT[near])]
    axes[0].set_ylabel("y (wall at 0)")
    fig.colorbar(sc, ax=axes, label="temperature", shrink=0.8)
    fig.suptitle("Book Fig. 5.11: boundary constructions at a hot wall (T_wall = 1.5)")
    save(fig, out / "fig5.11-boundaries.png", rows, tight=False)
    return entries
