"""Free expansion of a Lucy-fluid block into its periodic images [book 7.8, Fig. 7.6; book 8.4, Fig. 8.4]:
`spamcv reproduce fig7.6`.

The block expands into four times its area. From the particles' unwrapped paths (snapshots a few steps apart,
nearest-image increments) a run measures when the expansion front (the farthest particle) first comes within 1 %
of the box edge |x| = L/2, where it meets its periodic image (ideal vacuum front: 2c/(gamma - 1) = 4 for
gamma = 2, c = 2, so at t ~ 3 for the book's block), the front speed before that, and at the end the fraction of
particles that have crossed into their image's half of the plane (interpenetration: plain SPAM lets the fronts pass through each other, Monaghan's
averaged velocities do not [book 8.4]), with the energy and momentum errors.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures.plot import plt, save
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import solver

SCENE = "book-7.8-free-expansion"
#: the small CI variant: a 20 x 20 block (-5 < x, y < 5) in the periodic square -10 < x, y < 10, to t = 4
SMALL = {"domain.lower": [-10.0, -10.0], "domain.upper": [10.0, 10.0], "initial.counts": [20, 20],
         "initial.origin": [-4.75, -4.75], "time.t_end": 4.0}


def run(changes: dict | None = None, snapshots: int = 2) -> dict:
    """Run the scene with `changes` and measure it (module doc)."""
    scene = load_scene(SCENE, {**(changes or {}), "output.snapshots": snapshots})
    r = solver.run(scene, progress=True)
    half = 0.5 * (np.asarray(scene.domain.upper) - np.asarray(scene.domain.lower))
    frames = [r.snapshot_arrays(i)["x"] for i in range(len(r.snapshots))]
    times = np.array([s["time"] for s in r.snapshots])
    paths = [frames[0]]
    for a, b in zip(frames, frames[1:]):
        step = b - a
        step -= 2 * half * np.round(step / (2 * half))
        paths.append(paths[-1] + step)
    paths = np.array(paths)
    front = np.abs(paths).max(axis=(1, 2))  # the farthest any particle has got from the centre along an axis
    edge = half[0]
    meet = 0.99 * edge  # XSPH stops the front just short of the edge: within 1 % counts as met
    reached = np.flatnonzero(front >= meet)
    t_meet = float(np.interp(meet, front[:reached[0] + 1], times[:reached[0] + 1])) if reached.size else np.nan
    start = front[0]
    moving = (front > start + 0.1 * (edge - start)) & (front < start + 0.9 * (edge - start))
    speed = float(np.polyfit(times[moving], front[moving], 1)[0]) if moving.sum() >= 2 else np.nan
    crossed = (np.abs(paths[-1]) > edge).any(axis=1)
    s = {k: np.asarray(r.series[k]) for k in ("time", "total_energy", "momentum_x", "momentum_y", "rho_min",
                                              "rho_max")}
    mass = float(r.model.mass.sum())
    return {"meet_time": t_meet, "front_speed": speed, "interpenetration": float(crossed.mean()),
            "energy_error": float(np.abs(s["total_energy"] - s["total_energy"][0]).max() / s["total_energy"][0]),
            "momentum_error": float(np.hypot(s["momentum_x"], s["momentum_y"]).max() / mass),
            "rho_range": (float(s["rho_min"][-1]), float(s["rho_max"][-1])), "times": times, "front": front,
            "x0": frames[0], "x": frames[-1], "edge": edge, "t_end": float(times[-1]),
            "result": r}


def figure_7_6(out: Path, quick: bool) -> list[dict]:
    """The book's 2500-particle block (quick: the 400-particle CI variant) to t = 10 with plain SPAM and with
    averaged velocities: particles coloured by their initial quadrant (Fig. 8.4), and the front against time."""
    base = SMALL if quick else {}
    runs = {"plain SPAM": run(base), "XSPH": run({**base, "effects.xsph": {}})}
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))
    rows = []
    for ax, (label, r) in zip(axes, runs.items()):
        light = r["x0"][:, 0] * r["x0"][:, 1] > 0  # quadrants 1 and 3
        for mask, colour in ((light, "0.7"), (~light, "0.15")):
            ax.plot(r["x"][mask, 0], r["x"][mask, 1], ".", color=colour, ms=2)
        ax.set(aspect="equal", title=f"{label}, t = {r['t_end']:g}", xlim=(-r["edge"], r["edge"]),
               ylim=(-r["edge"], r["edge"]))
        axes[2].plot(r["times"], r["front"], label=label)
        rows += [{"scheme": label, "time": t, "front": f} for t, f in zip(r["times"], r["front"])]
    edge = runs["plain SPAM"]["edge"]
    axes[2].axhline(edge, color="k", ls=":", lw=1, label="box edge (meets the image)")
    t = runs["plain SPAM"]["times"]
    axes[2].plot(t, np.minimum(edge - 0.5 * edge + 4.0 * t, 1.5 * edge), "k--", lw=1, label="ideal front, speed 4")
    axes[2].set(xlabel="t", ylabel="max |x| of any particle", title="expansion front")
    axes[2].legend(fontsize=7)
    save(fig, out / "fig7.6.png", rows)
    entries = []
    book_meet = 0.5 * edge / 4.0  # from the block edge (edge / 2) to the box edge at the ideal front speed 4
    for label, r in runs.items():
        entries += [
            book_entry(f"{label}: time the front meets its image", book_meet, r["meet_time"],
                       "book: near t = 3 (ideal vacuum front 2c/(gamma - 1) = 4; SPAM smearing delays it)"),
            book_entry(f"{label}: front speed", 4.0, r["front_speed"], "ideal vacuum front 2c/(gamma - 1)"),
            book_entry(f"{label}: fraction of particles in their image's half at t = {r['t_end']:g}", float("nan"),
                       r["interpenetration"], "book 8.4: considerable with plain SPAM, none with XSPH"),
            book_entry(f"{label}: energy error max |E - E0| / E0", 0.0, r["energy_error"], "book: conserved"),
            book_entry(f"{label}: momentum error max |P| / M", 0.0, r["momentum_error"], "book: conserved"),
            book_entry(f"{label}: rho_max - rho_min at t = {r['t_end']:g}", float("nan"),
                       r["rho_range"][1] - r["rho_range"][0], "book: a slow approach to the uniform density 1"),
        ]
    return entries
