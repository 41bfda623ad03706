"""The book's figures that `spamcv reproduce` can make, all in this package (and ex5.8, the book's example 5.8,
which has no figure).

Each entry names a function `(out_dir: Path, quick: bool) -> list[dict]` that draws its PNGs with the CSV behind
each (`comparisons.figures.plot`) and returns the book comparisons as `report.book_entry` dicts; `make` runs one
and writes its summary.json.
"""

from __future__ import annotations

import importlib
from pathlib import Path

#: figure name -> ("module:function", one-line description); add a line per figure
FIGURES: dict[str, tuple[str, str]] = {
    "fig1.7": ("comparisons.figures.particles:figure_1_7", "energy of the 16-particle molecular dynamics, RK4 (book 1.9)"),
    "fig3.7": ("comparisons.figures.particles:figure_3_7", "adiabatic atmosphere density profiles, SPAM = MD (book 3.14)"),
    "fig3.8": ("comparisons.figures.particles:figure_3_8", "isothermal atmosphere density profile (book 3.15)"),
    "ex5.8": ("comparisons.figures.heat:figure_ex_5_8",
              "steady 1D heat conduction between walls: dynamic, static mirrors, fixed particles (book 5.8; no figure)"),
    "fig5.9": ("comparisons.figures.particles:figure_5_9", "shear stress and energy of the sheared Lucy fluid (book 5.9)"),
    "fig7.2": ("comparisons.figures.relaxation:figure_7_2",
               "embedded-atom column relaxed under gravity against the force-balance profile (book 7.6)"),
    "fig7.3": ("comparisons.figures.falling_water:figure_7_3",
               "falling water: embedded-atom columns collapsing at three sizes, their P > 0 parts (book 7.7, Fig. 7.4)"),
    "fig7.6": ("comparisons.figures.expansion:figure_7_6", "free expansion of a Lucy-fluid block, plain SPAM and XSPH (book 7.8, 8.4)"),
    "fig7.9": ("comparisons.figures.shockwave:figure_7_9",
               "stationary Lucy-fluid shockwave: temperatures, stresses, heat flux, conservation (book 7.9)"),
    "fig8.3": ("comparisons.figures.particles:figure_8_3", "tensile instability of a stretched lattice and its remedies (book 8.3)"),
    "fig9.1": ("comparisons.figures.fe:figure_9_1", "FE tension test of a tapered plane-strain bar (book 9.2)"),
    "fig9.7": ("comparisons.figures.fe:figure_9_7", "FE penetration of a plate by a rigid ball (book 9.10)"),
    "fig9.3": ("comparisons.figures.solids:figure_9_3", "standard MD tension of a phi_{4,8} crystal: brittle break (book 9.3)"),
    "fig9.5": ("comparisons.figures.solids:figure_9_5", "SPAM-like MD tension of the tapered bar: one neck (book 9.6)"),
    "fig9.6": ("comparisons.figures.solids:figure_9_6", "SPAM elastic-plastic tension: necking and separation (book 9.7)"),
    "fig9.8": ("comparisons.figures.solids:figure_9_8", "MD penetration at ball speeds 1, 2, 4, 8 (book 9.11)"),
    "fig9.9": ("comparisons.figures.solids:figure_9_9", "SPAM-like MD penetration at four speeds (book 9.12)"),
    "fig9.10": ("comparisons.figures.solids:figure_9_10",
                "SPAM penetration and its sensitivity to Y and sigma_tensile (book 9.13)"),
    "fig2.10": ("comparisons.figures.grid:figure_2_10", "Rayleigh-Benard grid solution, periodic and rigid sides (book 2.12)"),
    "fig5.10": ("comparisons.figures.rayleigh_benard:figure_5_10",
                "SPAM Rayleigh-Benard particles and velocities, static and dynamic mirrors (book 5.10)"),
    "fig5.11": ("comparisons.figures.rayleigh_benard:figure_5_11",
                "boundary constructions: fixed particles, static and dynamic mirrors (book 5.10)"),
    "fig5.12": ("comparisons.figures.rayleigh_benard:figure_5_12",
                "kinetic-energy histories of the grid and the two mirror treatments (book 5.10)"),
    "fig5.12-remedies": ("comparisons.figures.rayleigh_benard:figure_5_12_remedies",
                         "Fig. 5.12 with SPAM's convection remedies, recommended+shifting (book 5.10; README)"),
    "fig6.3": ("comparisons.figures.lyapunov:figure_6_3", "largest Lyapunov exponents: the 1.3 scatterer, the 1.9 MD (book 6.8)"),
    "fig6.4": ("comparisons.figures.stability:figure_6_4", "kinetic energy and frequency of the 1D Lucy chain, h = 2, 5 (book 6.11)"),
    "fig6.5": ("comparisons.figures.stability:figure_6_5", "instability of the square Lucy-fluid lattice, h = 4 (book 6.11)"),
    "fig6.6": ("comparisons.figures.stability:figure_6_6", "instability of the triangular Lucy-fluid lattice, h = 2 (book 6.11)"),
    "fig6.8": ("comparisons.figures.shear_flow:figure_6_8",
               "shear viscosity against N^(-1/2): MD with two thermostats and strain rates, the Lucy fluid (book 6.13)"),
    "fig6.1": ("comparisons.figures.grid:figure_6_1", "coexisting two-roll and four-roll Rayleigh-Benard states (book 6.2)"),
}

#: book figures drawn by another entry's runs: `spamcv reproduce fig7.4` makes fig7.3, which draws both
ALIASES: dict[str, str] = {"fig7.4": "fig7.3", "fig7.8": "fig7.9", "fig8.4": "fig7.6"}


def resolve(name: str) -> str:
    """The FIGURES entry that draws book figure `name`."""
    return ALIASES.get(name, name)


def figure_function(name: str):
    if name not in FIGURES:
        known = ", ".join(sorted(FIGURES)) or "(none yet)"
        raise KeyError(f"unknown figure {name!r}; known figures: {known}")
    module, func = FIGURES[name][0].split(":")
    return getattr(importlib.import_module(module), func)


def make(name: str, out: Path, quick: bool) -> list[dict]:
    """Make figure `name` in `out`: its PNGs and CSVs, and summary.json listing every quantity compared with the
    book as {name, book, ours, relative_difference} with the provenance."""
    from spam.core.jsonio import write_json
    from spam.core.result import provenance

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    entries = figure_function(name)(out, quick=quick)
    write_json(out / "summary.json", {"figure": name, "provenance": provenance(), "quantities": entries})
    return entries
