"""`spamcv reproduce fig2.10` and `fig6.1`: the book's Rayleigh-Benard grid results (book 2.12, 6.2) beside ours."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons.figures.plot import curves
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from continuum.fd import solver
from continuum.fd.plots import plot_fields
from spam.core.paths import REFERENCE, SCENES
NAN = float("nan")

#: Fig. 2.10 cases: (scene stem, label, book KE key in data/reference/book-2.12.json)
CASES_2_10 = (
    ("book-2.12-rayleigh-benard-periodic", "periodic sides", "kinetic_energy_periodic"),
    ("book-2.12-rayleigh-benard-rigid-insulated", "rigid insulated sides", "kinetic_energy_static_walls"),
    ("book-2.12-rayleigh-benard-rigid-conducting", "rigid conducting sides", "kinetic_energy_static_walls"),
)
NOTE_2_10 = (
    "Literal reading of SPEC B.6 (rho at zones; v, e at nodes; eta = rho nu, kappa = rho D_T; no-slip fixed-T walls). "
    "The book's 9 matches rigid side walls that conduct (linear T held), not insulated ones. Nothing we tried reaches "
    "23 as a steady periodic value: the grid-converged value is 15.32 and the initial amplitude does not change the "
    "attractor. The periodic transient overshoots to about 25 near t = 500 (a not-yet-stationary reading would be "
    "near 23, but then the static value would not be 9). Probes at 40 x 20: constant eta = kappa gives 16.0; larger g "
    "lowers KE (the layer nears the adiabat; g = 1/40 maximises Ra_eff); nu = 0.2 gives 38. Not tuned."
)


def _reference() -> dict:
    return json.loads((REFERENCE / "book-2.12.json").read_text())


def _converged() -> dict:
    path = REFERENCE / "book-2.12-fd-converged.json"
    return json.loads(path.read_text()) if path.is_file() else {}


def _run_case(stem: str, out_dir: Path, quick: bool):
    scene = load_scene(SCENES / f"{stem}.toml", {"resolution.nx": 40, "resolution.ny": 20} if quick else {})
    return solver.run(scene, out_dir=out_dir / stem, progress=False)


def _case_entries(label: str, result, book_ke: float) -> list[dict]:
    f = result.final
    res = f"{result.resolution['nx']}x{result.resolution['ny']}"
    steady = "steady" if f["steady"] else "NOT steady at t_end"
    return [
        book_entry(f"KE {label} {res}", book_ke, f["kinetic_energy"], f"{steady}, t = {f['time']:.0f}"),
        book_entry(f"Nu (raw, mean of walls) {label} {res}", NAN, f["nusselt_mean"],
                   f"bottom {f['nusselt_bottom']:.4f}, top {f['nusselt_top']:.4f}"),
        book_entry(f"Nu superadiabatic {label} {res}", NAN, f["nusselt_superadiabatic"], "SPEC B.6.12"),
        book_entry(f"energy budget residual / heat in {label} {res}", NAN, f["energy_budget_relative"]),
    ]


def _history(results: dict, out_dir: Path, name: str, book: dict):
    lines, rows = {}, []
    for label, r in results.items():
        t, ke = r.array("time"), r.array("kinetic_energy")
        lines[label] = (t, ke)
        rows += [{"case": label, "time": a, "kinetic_energy": b, "nusselt_bottom": c, "nusselt_top": d}
                 for a, b, c, d in zip(t, ke, r.array("nusselt_bottom"), r.array("nusselt_top"))]
    curves(out_dir / f"{name}_kinetic_energy.png", lines, "t", "kinetic energy", rows=rows, size=(7, 4),
           marks={f"book: {label} = {value:g}": value for label, value in book.items()}, legend={"fontsize": 8})


def figure_2_10(out_dir: Path, quick: bool) -> list[dict]:
    """Two-roll steady states for periodic, rigid insulated and rigid conducting sides (book Fig. 2.10)."""
    ref = _reference()["rayleigh_benard"]
    entries, results = [], {}
    for stem, label, key in CASES_2_10:
        r = _run_case(stem, out_dir, quick)
        results[label] = r
        plot_fields(r.model, r.state, out_dir / f"fig2.10_{stem.replace('book-2.12-rayleigh-benard-', '')}.png",
                    f"{label}: KE = {r.final['kinetic_energy']:.2f} (book {ref[key]['value']:g})")
        entries += _case_entries(label, r, ref[key]["value"])
    f = results["periodic sides"].final
    entries += [book_entry("Rayleigh number (book's definition)", ref["rayleigh_number"]["value"], f["rayleigh_book"]),
                book_entry("Rayleigh number, superadiabatic (SPEC B.6.12)", NAN, f["rayleigh_superadiabatic"],
                           f"Pr_eff = {f['prandtl_superadiabatic']:.3g}; Delta T_ad = {f['delta_T_adiabatic']:.3g}")]
    for label, c in _converged().get("cases", {}).items():
        book = ref["kinetic_energy_periodic" if label == "periodic" else "kinetic_energy_static_walls"]["value"]
        entries.append(book_entry(f"KE {label}, Richardson-extrapolated", book, c["kinetic_energy"]["extrapolated"],
                                  f"order {c['kinetic_energy'].get('order', NAN):.2f} +- "
                                  f"{c['kinetic_energy'].get('uncertainty', NAN):.2g}; from {c['command']}"))
    _history(results, out_dir, "fig2.10", {"periodic": ref["kinetic_energy_periodic"]["value"],
                                           "static": ref["kinetic_energy_static_walls"]["value"]})
    entries[0]["note"] = entries[0].get("note", "") + ". " + NOTE_2_10
    return entries


def figure_6_1(out_dir: Path, quick: bool) -> list[dict]:
    """Coexisting two-roll and four-roll steady states with identical boundaries and transport (book 6.2, Fig. 6.1)."""
    entries, results = [], {}
    for stem, label in (("book-2.12-rayleigh-benard-periodic", "two rolls"),
                        ("book-2.12-rayleigh-benard-four-roll", "four rolls")):
        r = _run_case(stem, out_dir, quick)
        results[label] = r
        plot_fields(r.model, r.state, out_dir / f"fig6.1_{label.replace(' ', '_')}.png",
                    f"{label}: KE = {r.final['kinetic_energy']:.2f}, Nu = {r.final['nusselt_mean']:.3f}")
        rolls = _count_rolls(r)
        entries += _case_entries(label, r, NAN)
        entries.append(book_entry(f"rolls counted, {label}", 2.0 if label == "two rolls" else 4.0, rolls,
                                  "sign changes of v_y along the mid-height line"))
    _history(results, out_dir, "fig6.1", {})
    return entries


def _count_rolls(result) -> float:
    """Number of rolls = number of sign changes of v_y along the mid-height node row (periodic: around the ring)."""
    vy = result.model.split(result.state)[2]
    row = vy[vy.shape[0] // 2]
    s = np.sign(row[np.abs(row) > 1e-3 * np.abs(row).max()])
    changes = np.count_nonzero(s[1:] != s[:-1])
    if result.model.grid.periodic:
        changes += int(s[0] != s[-1])
    else:
        changes += 1
    return float(changes)
