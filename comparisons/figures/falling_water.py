"""Book 7.7, "Embedded-Atom Model of Falling Water" (Figs. 7.3, 7.4): `spamcv reproduce fig7.3`.

Columns of n_x x (8/5) n_x particles of the embedded-atom fluid, n_x = H = 20, 40, 80, settle between walls at
x = -+H/2 on a floor under g = 5/(2H) into H x H squares (rho from 2 at the floor to 1 at the top), damped with
tau = H/8 for ten sound traversal times (t = 5 H; one vertical traversal is int dy/c = 0.506 H); then the side walls
go and the damping stops, and each column collapses (data/scenes/book-7.7-falling-water.toml, spam/effects/walls.py).
The book finds the three sizes "correspond very nicely" at snapshot times proportional to H (0, 20, 40 for H = 80,
i.e. t/H = 0, 1/4, 1/2) and draws the positive-pressure part of each (Fig. 7.4): a tensile (P < 0) void in the
centre of every collapsing column, of a well-defined shape even at 640 particles.

We measure the shapes in units of H at t/H = 1/4 and 1/2 after the release: the front x_front/H (the outermost
particles, mean of both sides), the height y_top/H of the column's middle (|x| < H/10), both also as the motion
since the release (the front's shift, the middle's drop: without the free surfaces' static offsets, a fixed
length of order h), and the tensile region: the fraction of the interior particles (away from free surfaces:
h |sum_j V_j grad w_ij| < 0.25) with P < 0, their mean height and mean |x|. We compare them between sizes, for
both readings of the book's surface coefficient, "Phi_surface proportional to sum (grad rho)^2 with the
proportionality constant equal to 0.1": c = 0.2 in our Phi = c sum |grad rho|^2 / 2 (the book's constant
multiplies the sum), and c = 0.1 (it is our c).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons.figures.plot import plt, save
from comparisons.report import book_entry, write_csv
from comparisons.solvers import load_scene
from spam import solver
from spam.core.jsonio import dumps
from spam.core.paths import REFERENCE, SCENES

SCENE = "book-7.7-falling-water.toml"
#: the two readings of "proportional to sum (grad rho)^2 with the constant 0.1" as c of Phi = c sum |grad rho|^2 / 2
READINGS = {"0.1 sum (grad rho)^2": 0.2, "0.05 sum (grad rho)^2": 0.1}
RELEASE = 5.0  # release time over H: ten vertical sound traversal times, 10 x 0.506 H (book 7.7; derived)
SCALED_TIMES = (0.25, 0.5)  # t/H after the release, the book's snapshot times [book 7.7]
SNAPSHOTS_PER_H = 16  # snapshots per H of time, so t/H = k/16 is a snapshot
SURFACE_MOMENT = 0.25  # h |sum_j V_j grad w_ij| above this marks a particle near a free surface


BOOK = json.loads((REFERENCE / "book-7.7-falling-water.json").read_text())


def column(H: int, c_surface: float) -> dict:
    """The scene changes for the column of the book's size n_x = H: (8/5) H rows, g = 5/(2H), tau = H/8, walls at
    -+H/2 until t = 5 H, to t = 5.5 H."""
    if (8 * H) % 5:
        raise ValueError(f"column height (8/5) H must be a whole number of rows: H = {H}")
    scene = load_scene(SCENES / SCENE)
    every = int(round(H / SNAPSHOTS_PER_H / scene.time.dt))
    release = RELEASE * H
    return {"domain.lower": [-2.0 * H, 0.0], "domain.upper": [2.0 * H, 2.0 * H],
            "initial.counts": [H, 8 * H // 5], "initial.origin": [-H / 2.0 + 0.5, 0.5],
            "effects.gravity.g": [0.0, -5.0 / (2.0 * H)], "effects.damping.tau": H / 8.0,
            "effects.damping.stop": release, "effects.walls.x_lower": -H / 2.0, "effects.walls.x_upper": H / 2.0,
            "effects.walls.release": release, "effects.surface_tension.coefficient": c_surface,
            "time.t_end": release + 0.5 * H, "output.every": every, "output.snapshots": every}


def shape(rates, y, t: float, H: float) -> dict:
    """The column's shape in units of H at state y: front, middle height, the interior's tensile part."""
    f = rates.evaluate(y, t)
    x, P = f["x"], f["P"]
    zeroth, _ = rates.kernel_moments(y, t)
    interior = np.linalg.norm(zeroth, axis=1) * rates.m.h < SURFACE_MOMENT
    tensile = interior & (P < 0.0)
    middle = np.abs(x[:, 0]) < 0.1 * H
    return {"front": 0.5 * (x[:, 0].max() - x[:, 0].min()) / H, "height": float(x[middle, 1].max()) / H,
            "tensile_fraction": float(tensile.sum() / max(interior.sum(), 1)),
            "tensile_height": float(x[tensile, 1].mean() / H) if tensile.any() else float("nan"),
            "tensile_width": float(np.abs(x[tensile, 0]).mean() / H) if tensile.any() else float("nan"),
            "x": x, "P": P, "rho": f["rho"], "interior": interior}


def collapse(H: int, c_surface: float, out: Path) -> dict:
    """Equilibrate and release the column of size H with surface coefficient c: its shapes after the release and
    the conservation account of the collapse."""
    scene = load_scene(SCENES / SCENE, column(H, c_surface))
    folder = out / f"column-H{H}-c{c_surface:g}"
    if _finished(folder, scene):  # measured again from its snapshots (a finished run of this scene in `out`)
        r = solver.stored(scene, folder)
    else:
        r = solver.run(scene, out_dir=folder, progress=False)
    release, s = RELEASE * H, r.series
    shapes = {}
    for k, snap in enumerate(r.snapshots):
        tau = (snap["time"] - release) / H
        if tau > -1e-9:
            shapes[round(tau * SNAPSHOTS_PER_H) / SNAPSHOTS_PER_H] = shape(r.rates, r.snapshot_arrays(k)["y"],
                                                                         snap["time"], H)
    for sh in shapes.values():  # the motion since the release, without the surfaces' static offsets of order h
        sh["front_shift"] = sh["front"] - shapes[0.0]["front"]
        sh["height_drop"] = shapes[0.0]["height"] - sh["height"]
    t = np.asarray(s["time"])
    after = t >= release - 1e-9
    i0 = int(np.flatnonzero(after)[0])
    M, g = float(s["mass"][i0]), scene.effects.gravity.g[1]
    energy = np.asarray(s["total_energy"])[after]
    py = np.asarray(s["momentum_y"])[after] - s["momentum_y"][i0]
    px = np.asarray(s["momentum_x"])[after] - s["momentum_x"][i0]
    jy = np.asarray(s["wall_impulse_y"])[after] - s["wall_impulse_y"][i0]
    jx = np.asarray(s["wall_impulse_x"])[after] - s["wall_impulse_x"][i0]
    gravity_impulse = M * g * (t[after] - t[i0])
    scale = abs(gravity_impulse[-1])
    return {"H": H, "c": c_surface, "N": r.model.n, "shapes": shapes, "wall_seconds": r.wall_seconds,
            "kinetic_at_release": float(s["kinetic_energy"][i0]) / r.model.n,
            "energy_error": float(np.abs(energy - energy[0]).max() / abs(energy[0])),
            "momentum_error": float(max(np.abs(py - gravity_impulse - jy).max(), np.abs(px - jx).max()) / scale),
            "rho_floor": float(s["rho_max"][i0]), "released_wall_energy": float(s["released_wall_energy"][-1])}


def _finished(folder: Path, scene) -> bool:
    """A finished run of exactly this scene (path and overrides) in `folder`."""
    if not (folder / "result.json").is_file():
        return False
    saved = json.loads((folder / "result.json").read_text())
    return saved["status"] == "finished" and saved["provenance"]["scene"] == json.loads(dumps(scene.provenance()))


def release_speed(rho: float) -> float:
    """Speed of a free surface released from rest at density rho, the planar rarefaction to P = 0 at rho = 1:
    int_1^rho c/rho' drho' with c/rho = sqrt(3 - 2/rho) for P = rho^2 (rho - 1) [book 7.7]."""
    r = np.linspace(1.0, rho, 2001)
    return float(np.trapezoid(np.sqrt(3.0 - 2.0 / r), r))


def front_speed(c: dict, start: float = 0.125, end: float = 0.5) -> float:
    """Mean front speed dx_front/dt over start < t/H < end after the release (book units: x/H over t/H)."""
    sh = c["shapes"]
    return (sh[end]["front"] - sh[start]["front"]) / (end - start)


#: what is compared between sizes, and at which t/H: the shapes at both snapshot times, the tensile region at the
#: book's Fig. 7.4 time (the bottom row of Fig. 7.3, t/H = 1/2)
COMPARED = {"front": SCALED_TIMES, "height": SCALED_TIMES, "front_shift": SCALED_TIMES, "height_drop": SCALED_TIMES,
            "tensile_fraction": (0.5,), "tensile_height": (0.5,), "tensile_width": (0.5,)}


def similarity(runs: list[dict]) -> dict:
    """Largest differences of the scaled shapes from the largest column's (COMPARED)."""
    big = max(runs, key=lambda c: c["H"])
    return {key: max((abs(c["shapes"][tau][key] - big["shapes"][tau][key]) for c in runs if c is not big
                      for tau in times), default=0.0) for key, times in COMPARED.items()}


def figure_7_3(out: Path, quick: bool) -> list[dict]:
    """Collapse shapes of the three columns at t/H = 0, 1/4, 1/2 after the release [book 7.7, Figs. 7.3, 7.4] and
    their P > 0 parts, for both readings of the surface coefficient; quick: H = 20 only."""
    sizes = (20,) if quick else (20, 40, 80)
    runs = {reading: [collapse(H, c, out) for H in sizes] for reading, c in READINGS.items()}
    entries, rows = [], []
    for reading, cols in runs.items():
        _draw(cols, reading, out)
        for c in cols:
            for tau, sh in sorted(c["shapes"].items()):
                rows.append({"reading": reading, "c": c["c"], "H": c["H"], "N": c["N"], "t_over_H": tau,
                             "front_over_H": sh["front"], "height_over_H": sh["height"],
                             "front_shift_over_H": sh["front_shift"], "height_drop_over_H": sh["height_drop"],
                             "tensile_fraction": sh["tensile_fraction"], "tensile_height_over_H":
                             sh["tensile_height"], "tensile_width_over_H": sh["tensile_width"]})
            entries.append(book_entry(f"relative energy error of the collapse, H = {c['H']}, c = {c['c']:g}", 0.0,
                                      c["energy_error"], "conserved"))
            entries.append(book_entry(f"momentum balance error (walls and gravity), H = {c['H']}, c = {c['c']:g}",
                                      0.0, c["momentum_error"], "exact"))
            entries.append(book_entry(f"floor density at the release, H = {c['H']}, c = {c['c']:g}", 2.0,
                                      c["rho_floor"], "the densest particle; book 7.7: twice the stress-free density "
                                                      "at the base"))
            entries.append(book_entry(f"kinetic energy per particle at the release, H = {c['H']}, c = {c['c']:g}",
                                      0.0, c["kinetic_at_release"], "equilibrated: at rest"))
            for tau in SCALED_TIMES:
                sh = c["shapes"][tau]
                for key, what in (("front", "x_front/H"), ("height", "y_top/H"),
                                  ("front_shift", "front's shift since the release over H"),
                                  ("height_drop", "middle's drop since the release over H"),
                                  ("tensile_fraction", "interior tensile fraction"),
                                  ("tensile_height", "tensile region's mean y/H"),
                                  ("tensile_width", "tensile region's mean |x|/H")):
                    entries.append(book_entry(f"{what} at t/H = {tau:g}, H = {c['H']}, c = {c['c']:g}",
                                              float("nan"), sh[key], "not printed in the book"))
            entries.append(book_entry(f"front speed over t/H = 1/8-1/2, H = {c['H']}, c = {c['c']:g}",
                                      BOOK["derived"]["ritter_front_speed"], front_speed(c),
                                      f"the Ritter dam-break speed 2 sqrt(gH) bounds it above, the floor's release "
                                      f"speed {release_speed(c['rho_floor']):.3f} below"))
        for small in cols[:-1]:
            for key, d in similarity([small, cols[-1]]).items():
                entries.append(book_entry(f"largest difference of {key}, H = {small['H']} from H = {cols[-1]['H']}, "
                                          f"c = {cols[0]['c']:g}", 0.0, d,
                                          "the three sizes 'correspond very nicely' (book 7.7)"))
    write_csv(out / "fig7.3-shapes.csv", rows)
    return entries


def _draw(cols: list[dict], reading: str, out: Path):
    """Fig. 7.3 (density at t/H = 0, 1/4, 1/2, one row per size) and Fig. 7.4 (the P > 0 particles dark)."""
    tag = f"c{cols[0]['c']:g}"
    for name, positive_only in (("fig7.3", False), ("fig7.4", True)):
        fig, axes = plt.subplots(len(cols), 3, figsize=(10, 2.6 * len(cols)), squeeze=False)
        for row, c in zip(axes, cols):
            for ax, tau in zip(row, (0.0,) + SCALED_TIMES):
                sh = c["shapes"][tau]
                x = sh["x"] / c["H"]
                if positive_only:
                    pos = sh["P"] > 0.0
                    ax.scatter(x[~pos, 0], x[~pos, 1], s=1, c="0.85")
                    ax.scatter(x[pos, 0], x[pos, 1], s=1, c="k")
                else:
                    ax.scatter(x[:, 0], x[:, 1], s=1, c=sh["rho"], cmap="viridis", vmin=0.8, vmax=2.0)
                ax.set(xlim=(-1.6, 1.6), ylim=(0, 1.1), aspect="equal",
                       title=f"H = {c['H']} (N = {c['N']}), t/H = {tau:g}")
        what = "P > 0 black, P < 0 grey" if positive_only else "density 0.8-2"
        fig.suptitle(f"Book 7.7: falling water, {what}; surface {reading} (c = {cols[0]['c']:g}); x/H, y/H")
        save(fig, out / f"{name}-{tag}.png")
