"""Largest Lyapunov exponents [book 6.8, Fig. 6.3; book 1.9]: `spamcv reproduce fig6.3`.

The running exponent of the book-1.3 scatterer, with the twin held at the book's separation (10 000 times the
initial 1.4e-5) and at 1e-7, and the exponent of the 16-particle MD of book 1.9, each with its block standard
error (spam/lyapunov.py).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons.figures.plot import curves
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import md
from spam.core.paths import REFERENCE

BOOK = json.loads((REFERENCE / "book-6.json").read_text())
BOOK_SEPARATION = 1e4 * np.hypot(1e-5, 1e-5)


def _exponent(name: str, changes: dict, out: Path):
    r = md.run(load_scene(name, changes), out_dir=out / f"{name}-{changes['diagnostics.lyapunov.separation']:.0e}",
               progress=True)
    return np.array(r.series["time"]), np.array(r.series["lyapunov_exponent"]), r.final["lyapunov"]


def figure_6_3(out: Path, quick: bool) -> list[dict]:
    """Running largest exponent of the scatterer to t = 200 (quick: 20, dt = 0.002) [book 6.8, Fig. 6.3] and the
    1.9 MD exponent to t = 12."""
    fast = {"time.t_end": 20.0, "time.dt": 0.002} if quick else {"time.t_end": 200.0}
    lines, rows, entries = {}, [], []
    for sep in (BOOK_SEPARATION, 1e-7):
        t, running, ly = _exponent("book-1.3-scatterer", {**fast, "diagnostics.lyapunov.separation": sep}, out)
        label = f"separation {sep:.2g}"
        lines[label] = (t, running)
        rows += [{"separation": sep, "time": a, "running_exponent": b} for a, b in zip(t, running)]
        entries.append(book_entry(f"scatterer (book 1.3), {label}: lambda_1 to t = {t[-1]:g}",
                                  BOOK["lyapunov_6_8"]["largest_exponent"], ly["exponent"],
                                  f"+- {ly['standard_error']:.2g} (standard error of {ly['blocks']} blocks); "
                                  f"book: 'appears to be nearing 2.5'"))
    curves(out / "fig6.3-running-exponent.png", lines, "t", "running lambda_1",
           "Book 6.8: one particle among fixed scatterers", rows=rows,
           marks={"book: nearing 2.5": BOOK["lyapunov_6_8"]["largest_exponent"]})
    _, _, ly = _exponent("book-1.9-molecular-dynamics",
                         {"diagnostics.lyapunov": {}, "diagnostics.lyapunov.separation": 1e-7,
                          "diagnostics.lyapunov.transient": 1.0}, out)
    entries.append(book_entry("16-particle MD (book 1.9): lambda_1 to t = 12", BOOK["lyapunov_1_9"]["largest_exponent"],
                              ly["exponent"],
                              f"+- {ly['standard_error']:.2g}; book: 'about 3'"))
    return entries
