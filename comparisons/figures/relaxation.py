"""Book 7.6, "Embedded-Atom Gravitational Relaxation" (Fig. 7.2): `spamcv reproduce fig7.2`.

The embedded-atom column relaxes under gravity to the force balance (3 rho - 2) drho = -g dy with rho = 1 at the
top: rho(y) = [2 + sqrt(1 + 6 g (H - y))]/3, H = 5 L. The book draws the particles' density contours from 1.1 to
1.9 with the analytic heights as arrows, and finds good agreement at L = 10 and 20; the deviations should shrink
with L (SPEC B.18). We compare the height at which the column's lateral-mean density crosses each contour level
with the analytic height, and the particle densities with rho(y_i) in the interior.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures.plot import plt, save
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import solver
from spam.core.paths import SCENES

SCENE = "book-7.6-embedded-atom-relaxation.toml"
LEVELS = (1.1, 1.3, 1.5, 1.7, 1.9)


def column(L: int) -> dict:
    """The scene changes for a column of width L: 8 L^2 particles, g = 1/(2L), relaxed for 6 L^2 time units
    (the damped column's diffusive settling time H^2 / (c^2 tau) is about 3 L^2)."""
    return {"domain.lower": [-L / 2.0, 0.0], "domain.upper": [L / 2.0, 9.0 * L], "initial.counts": [L, 8 * L],
            "effects.gravity.g": [0.0, -1.0 / (2.0 * L)], "time.t_end": 6.0 * L * L, "output.every": 500}


def analytic_density(y, g: float, H: float):
    return (2.0 + np.sqrt(np.maximum(1.0 + 6.0 * g * (H - y), 0.0))) / 3.0


def analytic_height(level: float, g: float, H: float) -> float:
    """Where rho(y) = level: (3/2) rho^2 - 2 rho + 1/2 = g (H - y)."""
    return H - (1.5 * level * level - 2.0 * level + 0.5) / g


def contour_heights(y, rho, H: float) -> dict:
    """Height at which the lateral-mean density (unit bins in y) falls through each level."""
    edges = np.arange(0.0, H + 6.0, 1.0)
    which = np.digitize(y, edges) - 1
    centres, mean = [], []
    for k in range(edges.size - 1):
        if np.any(which == k):
            centres.append(0.5 * (edges[k] + edges[k + 1]))
            mean.append(rho[which == k].mean())
    centres, mean = np.array(centres), np.array(mean)
    return {level: float(np.interp(-level, -mean, centres)) for level in LEVELS}


def relax(L: int, out: Path) -> dict:
    """Relax the column of width L; its heights, interior density deviation and particles."""
    scene = load_scene(SCENES / SCENE, column(L))
    r = solver.run(scene, out_dir=out / f"column-L{L}", progress=True)
    f = r.rates.evaluate(r.state, r.series["time"][-1])
    y, rho = f["x"][:, 1], f["rho"]
    g, H = 1.0 / (2.0 * L), 5.0 * L
    interior = (y > scene.resolution.h) & (y < H - scene.resolution.h)
    deviation = rho[interior] - analytic_density(y[interior], g, H)
    return {"L": L, "g": g, "H": H, "x": f["x"], "rho": rho, "heights": contour_heights(y, rho, H),
            "rms_deviation": float(np.sqrt(np.mean(deviation ** 2))), "kinetic_energy": r.series["kinetic_energy"][-1],
            "wall_seconds": r.wall_seconds}


def figure_7_2(out: Path, quick: bool) -> list[dict]:
    """Density of the relaxed columns with the analytic contour heights [book 7.6, Fig. 7.2]; quick: L = 10 only."""
    columns = [relax(L, out) for L in ((10,) if quick else (10, 20))]
    fig, axes = plt.subplots(1, len(columns) + 1, figsize=(3.2 * (len(columns) + 1), 6))
    rows, entries = [], []
    for ax, c in zip(axes, columns):
        im = ax.scatter(c["x"][:, 0], c["x"][:, 1], c=c["rho"], s=2 if c["L"] > 10 else 5, cmap="viridis",
                        vmin=1.0, vmax=2.0)
        for level in LEVELS:
            ax.annotate("", (c["L"] / 2.0, analytic_height(level, c["g"], c["H"])),
                        (c["L"] / 2.0 + 0.15 * c["L"], analytic_height(level, c["g"], c["H"])),
                        arrowprops={"arrowstyle": "<->", "color": "r"})
        ax.set(title=f"L = {c['L']}, {8 * c['L'] ** 2} particles", xlabel="x", ylabel="y", aspect="equal",
               xlim=(-c["L"] / 2.0, 0.7 * c["L"]), ylim=(0, 1.1 * c["H"]))
        fig.colorbar(im, ax=ax, shrink=0.6, label="density")
        for level, height in c["heights"].items():
            book = analytic_height(level, c["g"], c["H"])
            rows.append({"L": c["L"], "level": level, "analytic_height": book, "spam_height": height,
                         "difference_over_L": (height - book) / c["L"]})
            if level in (1.1, 1.5, 1.9):
                entries.append(book_entry(f"height of the rho = {level} contour, L = {c['L']}", book, height,
                                          "the force-balance profile (book 7.6)"))
        entries.append(book_entry(f"interior rms of rho - rho(y), L = {c['L']}", 0.0, c["rms_deviation"],
                                  "zero for the force balance"))
    profile = axes[-1]
    for c in columns:
        yy = np.linspace(0.0, c["H"], 200)
        profile.plot(c["rho"], c["x"][:, 1] / c["L"], ".", ms=1, label=f"SPAM, L = {c['L']}")
        profile.plot(analytic_density(yy, c["g"], c["H"]), yy / c["L"], "k-", lw=1)
    profile.set(xlabel="density", ylabel="y / L", title="rho(y) = [2 + sqrt(1 + 6g(H - y))]/3", ylim=(0, 6))
    profile.legend(markerscale=8)
    fig.suptitle("Book 7.6: embedded-atom gravitational relaxation")
    save(fig, out / "fig7.2.png", rows)
    return entries
