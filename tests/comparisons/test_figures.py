"""The one way a book figure is saved: the PNG, the CSV of the numbers behind it, and summary.json."""

import csv
import json

import numpy as np

from comparisons import figures
from comparisons.figures.plot import curves


def test_curves_write_the_png_and_the_csv_behind_it(tmp_path):
    t = np.linspace(0.0, 1.0, 5)
    curves(tmp_path / "fig.png", {"a": (t, t ** 2), "b": (t, t, "--")}, "t", "q", "title",
           rows=[{"t": a, "q": b} for a, b in zip(t, t ** 2)], marks={"book": 0.5}, log=False)
    assert (tmp_path / "fig.png").stat().st_size > 0
    with (tmp_path / "fig.csv").open() as fh:
        assert [float(r["q"]) for r in csv.DictReader(fh)] == list(t ** 2)


def test_make_writes_the_summary(tmp_path, monkeypatch):
    entry = {"name": "x", "book": 1.0, "ours": 1.0, "relative_difference": 0.0}
    monkeypatch.setitem(figures.FIGURES, "test", ("tests.comparisons.test_figures:_figure", "a test figure"))
    assert figures.make("test", tmp_path / "out", quick=True) == [entry]
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["figure"] == "test" and summary["quantities"] == [entry] and summary["provenance"]["code_version"]


def _figure(out, quick):
    return [{"name": "x", "book": 1.0, "ours": 1.0, "relative_difference": 0.0}]


def test_book_figures_drawn_by_another_entry_reproduce_through_it(tmp_path, monkeypatch, capsys):
    """`spamcv reproduce fig7.4` (drawn with Fig. 7.3 from the same runs) makes fig7.3; --list names the aliases."""
    from comparisons.cli import main

    assert all(target in figures.FIGURES for target in figures.ALIASES.values())
    made = []
    monkeypatch.setattr(figures, "make", lambda name, out, quick: made.append(name) or [])
    assert main(["reproduce", "fig7.4", "--out", str(tmp_path / "f"), "--threads", "1"]) == 0
    assert made == ["fig7.3"]
    assert main(["reproduce", "--list"]) == 0
    assert "fig8.4       drawn by fig7.6" in capsys.readouterr().out
