"""`spamcv reproduce fig9.1 | fig9.7`: the finite-element tension test (book 9.2) and penetration (book 9.10)."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np

from comparisons.figures.plot import curves
from comparisons.report import book_entry, write_csv
from comparisons.solvers import load_scene
from spam.core.paths import REFERENCE, SCENES

BOOK = json.loads((REFERENCE / "book-9.fe-solids.json").read_text())


def _run(scene_name: str, out_dir: Path, changes: dict):
    from continuum.fe import solver

    scene = load_scene(SCENES / scene_name, changes)
    return solver.run(scene, out_dir=out_dir, progress=False)


def _copy_renders(result, out_dir: Path, prefix: str):
    for snap in result.snapshots:
        png = snap.get("png")
        if png:
            shutil.copy(result.out_dir / png, out_dir / f"{prefix}_t{snap['time']:.0f}.png")


def figure_9_1(out_dir: Path, quick: bool) -> list[dict]:
    """Tapered bar pulled to strain 0.10: stress-strain at the centre, neck width, yield onset, void formation."""
    # snapshots = 3 puts renders at overall strains 0.025, 0.05, 0.075 (and 0.10 at the end), as in Fig. 9.1
    changes = {"output.snapshots": 3, "output.render": True}
    if quick:  # ten times faster pull (still ~100 sound traversals) on a 48 x 12 mesh
        changes.update({"resolution.nx": 48, "resolution.ny": 12, "time.t_end": 6400.0,
                        "boundaries.end_speed": 7.5e-4, "boundaries.ramp_time": 64.0})
    result = _run("book-9.2-fe-tension.toml", out_dir / "run", changes)
    s = {k: result.array(k) for k in ("time", "strain", "centre_stress", "engineering_stress", "neck_width",
                                      "eroded_mass", "plastic_strain_max", "energy_error")}
    Y = BOOK["yield_strength"]["value"]
    curves(out_dir / "fig9.1_stress_strain.png",
           {"centre section mean sigma_xx": (s["strain"], s["centre_stress"]),
            "end force / initial centre width": (s["strain"], s["engineering_stress"])},
           "overall strain dL/L", "stress", "Fig. 9.1 tension test (FE, plane strain)",
           rows=[dict(zip(s, values)) for values in zip(*s.values())], marks={"Y = 0.025 (book)": Y})
    curves(out_dir / "fig9.1_neck_width.png", {"centre width": (s["strain"], s["neck_width"])},
           "overall strain dL/L", "width at x = 0", "Fig. 9.1 neck width")
    _copy_renders(result, out_dir, "fig9.1_plastic_strain")
    onset = float(s["strain"][np.argmax(s["plastic_strain_max"] > 1e-4)])
    elastic = s["strain"] < 0.5 * BOOK["yield_onset_strain"]["value"]
    slope = float(np.polyfit(s["strain"][elastic], s["engineering_stress"][elastic], 1)[0])
    plateau = (s["strain"] > 0.015) & (s["strain"] < 0.03)
    flow = float(np.mean(s["engineering_stress"][plateau]))
    voided = s["eroded_mass"] > 0
    void_strain = float(s["strain"][np.argmax(voided)]) if voided.any() else math.nan
    return [
        book_entry("yield onset strain", BOOK["yield_onset_strain"]["value"], onset,
                   "first plastic element (centre of the taper)"),
        book_entry("small-strain slope", BOOK["young_modulus_3d"]["value"], slope,
                   "plane-strain uniaxial slope is 4 eta (lambda+eta)/(lambda+2 eta) = 8/3; the book's 2.5 is E_3D"),
        book_entry("flow stress (engineering, strain 0.015-0.03)", Y, flow),
        book_entry("strain at first void (erosion)", math.nan, void_strain,
                   "book: void near the centre between dL/L = 0.075 and 0.10 (snapshots only)"),
        book_entry("first void: distance from the bar centre", 0.0,
                   math.hypot(result.final.get("first_void_x", math.nan), result.final.get("first_void_y", math.nan)),
                   "book: near the centre"),
        book_entry("final overall strain", BOOK["tension_final_strain"]["value"], float(s["strain"][-1])),
        book_entry("energy balance error (relative)", math.nan, result.final["energy_error_relative"]),
    ]


def penetration(out_dir: Path, speed: float, quick: bool, extra=None, snapshots: int = 2, render: bool = True):
    """One penetration run at ball speed `speed` (`extra`: more scene changes); the result object."""
    changes = {"projectile.velocity": [0.0, -speed], "time.t_end": 200.0, "output.snapshots": snapshots,
               "output.render": render, **(extra or {})}
    if quick:
        changes.update({"resolution.nx": 120, "resolution.ny": 12})
    return _run("book-9.10-fe-penetration.toml", out_dir, changes)


def perforation_threshold(out_dir: Path, quick: bool, low=0.25, high=0.5, tolerance=0.01):
    """Bisection on the ball speed between a dent (low) and a perforation (high), to `tolerance`."""
    history = []
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        r = penetration(out_dir / f"bisect_{mid:.5f}", mid, quick, snapshots=0, render=False)
        perforated = bool(r.final["perforated"])
        history.append({"speed": mid, "perforated": perforated, "residual_velocity": r.final["residual_velocity"]})
        low, high = (low, mid) if perforated else (mid, high)
    return 0.5 * (low + high), high - low, history


def figure_9_7(out_dir: Path, quick: bool) -> list[dict]:
    """Rigid ball on a plate at speeds 0.25 (dent) and 0.5 (perforation): velocity history, residual velocity,
    deflection, eroded mass; failure plastic strain 1.0 (and 2.0 at 0.5); perforation threshold by bisection."""
    ref = BOOK["ball_speeds"]
    runs = {
        "v0.25_eps1": penetration(out_dir / "v0.25_eps1", ref["dent"], quick),
        "v0.50_eps1": penetration(out_dir / "v0.50_eps1", ref["perforation"], quick),
        "v0.50_eps2": penetration(out_dir / "v0.50_eps2", ref["perforation"], quick,
                                  extra={"effects.tensile_failure.plastic_strain": 2.0}),
    }
    rows = []
    for name, r in runs.items():
        for t, vy, d, m in zip(r.array("time"), r.array("ball_vy"), r.array("deflection"), r.array("eroded_mass")):
            rows.append({"run": name, "time": t, "ball_vy": vy, "deflection": d, "eroded_mass": m})
        _copy_renders(r, out_dir, f"fig9.7_{name}")
    curves(out_dir / "fig9.7_ball_velocity.png", {n: (r.array("time"), -r.array("ball_vy")) for n, r in runs.items()},
           "time", "ball speed", "Fig. 9.7 ball velocity history (FE)", rows=rows)
    dent, hole = runs["v0.25_eps1"].final, runs["v0.50_eps1"].final
    entries = [
        book_entry("v = 0.25 perforates (0/1)", 0.0, dent["perforated"]),
        book_entry("v = 0.50 perforates (0/1)", 1.0, hole["perforated"]),
        book_entry("v = 0.50 residual velocity", math.nan, hole["residual_velocity"]),
        book_entry("v = 0.50, plastic strain 2.0: residual velocity", math.nan,
                   runs["v0.50_eps2"].final["residual_velocity"]),
        book_entry("v = 0.25 maximum plate deflection", math.nan, dent["max_deflection"]),
        book_entry("v = 0.25 eroded mass", math.nan, dent["eroded_mass"]),
        book_entry("v = 0.50 eroded mass", math.nan, hole["eroded_mass"]),
        book_entry("energy balance error, worst run (relative)", math.nan,
                   max(r.final["energy_error_relative"] for r in runs.values())),
    ]
    if not quick:
        threshold, tol, history = perforation_threshold(out_dir / "bisection", quick)
        write_csv(out_dir / "fig9.7_bisection.csv", history)
        entries.append(book_entry(f"perforation threshold speed (+- {tol / 2:.4f})", math.nan, threshold,
                                  "book: between 0.25 and 0.5"))
    return entries
