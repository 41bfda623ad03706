"""One way to draw and save a book figure: `curves` for line plots, `save` for any figure (the PNG, and beside it
the CSV of the numbers behind it), `signed_axis` for a quantity whose sign matters;
`comparisons.figures.make` adds the figure's summary.json."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from comparisons.report import write_csv  # noqa: E402

DPI = 120


def save(fig, path, rows=None, tight: bool = True, dpi: int = DPI):
    """Write `fig` to `path` (PNG) and close it; with `rows` (dicts), write them to the CSV of the same name."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    if rows is not None:
        write_csv(path.with_suffix(".csv"), rows)


def curves(path, lines: dict, xlabel: str, ylabel: str, title: str = "", rows=None, marks=None, log=False,
           size=(6, 4), legend=None):
    """Lines {label: (x, y) or (x, y, style)} on one axis (log: True or "y" a logarithmic y axis, "xy" both),
    reference values {label: value} as dotted horizontal lines; saved with `save`."""
    fig, ax = plt.subplots(figsize=size)
    draw = {False: ax.plot, True: ax.semilogy, "y": ax.semilogy, "xy": ax.loglog}[log]
    for label, (x, y, *style) in lines.items():
        draw(x, y, *style, label=label)
    for label, value in (marks or {}).items():
        ax.axhline(value, color="k", ls=":", lw=1, label=label)
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(**(legend or {}))
    save(fig, path, rows)


def signed_axis(ax, values):
    """A symmetric-log y axis for signed `values`, linear within the smallest nonzero |value| of them, with the
    zero line: a sign change shows, as it does not on a log axis of |value|."""
    nonzero = np.abs(np.asarray(values, dtype=float))
    nonzero = nonzero[np.isfinite(nonzero) & (nonzero > 0)]
    ax.set_yscale("symlog", linthresh=nonzero.min() if nonzero.size else 1.0)
    ax.axhline(0.0, color="k", lw=0.6)
