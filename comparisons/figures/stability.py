"""Lattice stability of the Lucy fluid [book 6.11]: `spamcv reproduce fig6.4|fig6.5|fig6.6`.

Each figure runs its scene from data/scenes/ (the book's displacements of +-0.05 from rest, to t = 100), draws the
kinetic energy (and for the 2D lattices the particle trajectories), and compares the run with the lattice dynamics
of the pair potential w (spam/lattice_stability.py) and with the book's words.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons.figures.plot import plt, save
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import lattice_stability
from spam.core.paths import REFERENCE

BOOK = json.loads((REFERENCE / "book-6.json").read_text())["lattice_stability_6_11"]
BOOK_DIGITS = BOOK["energy_digits"]  # "the total energy is conserved with ten-digit accuracy" [book 6.11]
SEEDS = (611, 612, 613, 614, 615, 616, 617, 618)


def _frequency(h: float, seeds) -> tuple[float, float]:
    """Mean and standard error over random displacements of the measured chain frequency v_rms / u_rms."""
    f = [lattice_stability.run(load_scene("book-6.11-lattice-chain", {"resolution.h": h, "initial.seed": s}))
         ["frequency"] for s in seeds]
    return float(np.mean(f)), float(np.std(f, ddof=1) / np.sqrt(len(f))) if len(f) > 1 else float("nan")


def figure_6_4(out: Path, quick: bool) -> list[dict]:
    """Kinetic energy of the 24-particle chain at h = 2 and 5, and its vibration frequency against h [book 6.11,
    Fig. 6.4]; the frequency averaged over 8 random displacements (quick: 2)."""
    runs = {h: lattice_stability.run(load_scene("book-6.11-lattice-chain", {"resolution.h": h})) for h in (2.0, 5.0)}
    hs = np.arange(2.0, 12.0)
    einstein = [lattice_stability.harmonic_analysis(load_scene("book-6.11-lattice-chain", {"resolution.h": h}))
                ["einstein_frequency"] for h in hs]
    seeds = SEEDS[:2] if quick else SEEDS
    measured = {h: _frequency(h, seeds) for h in (2.0, 5.0)}
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for h, r in runs.items():
        a1.plot(r["time"], r["kinetic_energy"], "-" if h == 2 else "--", label=f"h = {h:g}")
    a1.set(xlabel="t", ylabel="kinetic energy", title="24 Lucy particles, P = rho^2/2")
    a1.legend()
    a2.loglog(hs, einstein, "o-", label="lattice dynamics, Einstein frequency")
    a2.loglog(hs, np.sqrt(15.0) * hs ** -1.5, "k:", label="book: sqrt(-w''(0)) = sqrt(15) h^-3/2")
    a2.errorbar(list(measured), [m for m, _ in measured.values()], [e for _, e in measured.values()], fmt="s",
                label=f"runs: v_rms / u_rms ({len(seeds)} displacements)")
    a2.set(xlabel="h", ylabel="omega", title="vibration frequency")
    a2.legend(fontsize=7)
    rows = [{"h": h, "time": t, "kinetic_energy": k} for h, r in runs.items()
            for t, k in zip(r["time"], r["kinetic_energy"])]
    save(fig, out / "fig6.4.png", rows)
    entries = []
    for h, r in runs.items():
        entries.append(book_entry(f"h = {h:g}: largest KE / excitation energy E - E_lattice (<= 1: stable)", 1.0,
                                  r["energy_release"], "book: stable, no growth of the kinetic energy"))
        entries.append(book_entry(f"h = {h:g}: energy drift max |E - E0| / E0", 10.0 ** -BOOK_DIGITS,
                                  r["energy_drift"], "book: ten digits"))
    ratio = measured[2.0][0] / measured[5.0][0]
    entries.append(book_entry("omega(h = 2) / omega(h = 5), runs", 2.5 ** 1.5, ratio,
                              f"book: omega ~ h^(-3/2); lattice dynamics (Einstein) {einstein[0] / einstein[3]:.4g}: "
                              f"omega_E^2 = 15 (h - 1) / h^4, so h^(-3/2) is the large-h limit"))
    return entries


def _lattice_figure(name: str, tag: str, title: str, out: Path, quick: bool) -> list[dict]:
    scene = load_scene(name)
    analysis = lattice_stability.harmonic_analysis(scene)
    r = lattice_stability.run(scene)
    seed = lattice_stability.run(scene.replace({"initial.displacement": 1e-6,
                                                "time.t_end": 150.0 if "square" in name else 60.0}))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    a1.semilogy(r["time"][1:], r["kinetic_energy"][1:], label="displacements +-0.05 (book)")
    a1.semilogy(seed["time"][1:], seed["kinetic_energy"][1:], "--", label="displacements +-1e-6")
    a1.axhline(r["excitation_energy"], color="k", ls=":", lw=1, label="excitation E - E_lattice")
    a1.set(xlabel="t", ylabel="kinetic energy", title=title)
    a1.legend(fontsize=7)
    paths = r["sites"][None] + r["displacements"]
    for i in range(paths.shape[1]):
        a2.plot(paths[:, i, 0], paths[:, i, 1], lw=0.5)
    a2.plot(r["sites"][:, 0], r["sites"][:, 1], "k.", ms=2)
    a2.set(aspect="equal", title=f"trajectories to t = {r['time'][-1]:g}")
    rows = [{"time": t, "kinetic_energy": k, "total_energy": e}
            for t, k, e in zip(r["time"], r["kinetic_energy"], r["total_energy"])]
    save(fig, out / f"{tag}.png", rows)
    predicted = 2.0 * analysis["growth_rate"]
    return [
        book_entry("largest KE / excitation energy E - E_lattice (> 1: the lattice releases energy)", 1.0,
                   r["energy_release"], "book: unstable"),
        book_entry("rms displacement from the sites at the end", float("nan"), r["rms_displacement"],
                   "book: the final configuration has lost the lattice symmetry"),
        book_entry("KE growth rate from +-1e-6 displacements / lattice dynamics 2 gamma", 1.0,
                   seed["growth_rate"] / predicted,
                   f"{analysis['unstable_modes']} of {analysis['modes']} modes unstable, 2 gamma = {predicted:.4g}"),
        book_entry("energy drift max |E - E0| / E0", 10.0 ** -BOOK_DIGITS, r["energy_drift"], "book: ten digits"),
    ]


def figure_6_5(out: Path, quick: bool) -> list[dict]:
    """Kinetic energy and trajectories of the 12 x 12 square lattice, h = 4 [book 6.11, Fig. 6.5]."""
    return _lattice_figure("book-6.11-lattice-square", "fig6.5", "square 12 x 12, h = 4", out, quick)


def figure_6_6(out: Path, quick: bool) -> list[dict]:
    """Kinetic energy and trajectories of the 144-particle triangular lattice, h = 2 [book 6.11, Fig. 6.6]."""
    return _lattice_figure("book-6.11-lattice-triangular", "fig6.6", "triangular 144, h = 2", out, quick)
