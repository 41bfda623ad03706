"""Every book figure's quick form runs as a user runs it, `spamcv reproduce NAME --quick`, and writes its PNG, the
CSV behind it and a summary.json row with a number for each quantity (issue 13). Figures with their own tests
(tests/comparisons/test_*_figure.py, test_figures.py, tests/test_cli.py) are not repeated here.

The quick forms of up to 35 s run in CI, two processes at a time on one thread each; the five of one to two
minutes (the MD and SPAM solids of chapter 9) run with `make test-slow`. Two figures whose quick form had no test
had stopped working after a refactoring (fig5.10 looked its runs up by an old label, fig9.3 read the windows from
where they no longer are): this is the test that would have said so."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: quick forms of up to 35 s on one thread of this machine; a tuple runs in order in one process slot (fig5.12
#: draws the comparison run that fig5.10 leaves beside its folder)
CI_JOBS = ("fig2.10", "fig3.7", "fig3.8", "fig5.9", ("fig5.10", "fig5.12"), "fig5.12-remedies", "fig5.11", "fig6.1",
           "fig6.3", "fig6.4", "fig6.5", "fig6.6", "fig8.3", "fig9.1", "fig9.6", "fig9.7")
CI_FIGURES = tuple(n for job in CI_JOBS for n in ((job,) if isinstance(job, str) else job))
#: quick forms of 50-125 s
SLOW_FIGURES = ("fig9.3", "fig9.5", "fig9.8", "fig9.9", "fig9.10")

#: quantities a quick form does not reach, with the reason (measured: the quick forms end before these events)
_NO_VOID = "the quick bar is not pulled as far as its first void"
_NO_BREAK = "the quick crystal, loaded four times faster, is still whole at its end (t = 160, load 135, gap 0.54)"
NOT_REACHED = {
    "fig9.1": {"strain at first void (erosion)": _NO_VOID, "first void: distance from the bar centre": _NO_VOID},
    "fig9.3": {"time of the first break (gap > 2 spacings), book load schedule": _NO_BREAK,
               "total load per half at the break": _NO_BREAK, "sigma_xx = load / width at the break": _NO_BREAK,
               "overall strain at the break (book: eps_xx near the centre)": _NO_BREAK},
}


def _reproduce(jobs, folder: Path) -> dict:
    """Run `spamcv reproduce NAME --quick` for the names of each job, two jobs at a time, one thread each:
    name -> (exit code, the end of its output)."""
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", "MPLBACKEND": "Agg"}

    def one(job):
        runs = {}
        for name in (job,) if isinstance(job, str) else job:
            done = subprocess.run([sys.executable, "-m", "comparisons.cli", "reproduce", name, "--quick", "--out",
                                   str(folder / name)], cwd=ROOT, env=env, capture_output=True, text=True)
            runs[name] = (done.returncode, done.stdout[-2000:] + done.stderr[-4000:])
        return runs

    with ThreadPoolExecutor(max_workers=2) as pool:
        return {name: run for runs in pool.map(one, jobs) for name, run in runs.items()}


@pytest.fixture(scope="module")
def quick_figures(tmp_path_factory):
    folder = tmp_path_factory.mktemp("figures")
    return folder, _reproduce(CI_JOBS, folder)


@pytest.fixture(scope="module")
def slow_figures(tmp_path_factory):
    folder = tmp_path_factory.mktemp("figures_slow")
    return folder, _reproduce(SLOW_FIGURES, folder)


def _check(name: str, folder: Path, runs: dict):
    code, output = runs[name]
    assert code == 0, f"spamcv reproduce {name} --quick exited with {code}:\n{output}"
    out = folder / name
    assert list(out.glob("*.png")), f"{name}: no PNG in {out}"
    assert list(out.glob("*.csv")), f"{name}: no CSV in {out}"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["figure"] == name and summary["provenance"]["code_version"]
    quantities = summary["quantities"]
    assert quantities, f"{name}: summary.json lists no quantity"
    allowed = NOT_REACHED.get(name, {})
    for q in quantities:
        assert {"name", "book", "ours", "relative_difference"} <= set(q), q
        if q["name"] not in allowed:
            assert isinstance(q["ours"], (int, float)) and math.isfinite(q["ours"]), f"{name}: {q}"


@pytest.mark.parametrize("name", CI_FIGURES)
def test_quick_form_writes_its_figure_csv_and_summary(name, quick_figures):
    _check(name, *quick_figures)


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW_FIGURES)
def test_slow_quick_form_writes_its_figure_csv_and_summary(name, slow_figures):
    _check(name, *slow_figures)


def test_every_figure_is_tested_somewhere():
    """A figure added to the list gets a quick-form test here or a test of its own."""
    from comparisons.figures import FIGURES

    own = {"ex5.8", "fig1.7", "fig6.8", "fig7.2", "fig7.3", "fig7.6", "fig7.9"}
    assert set(FIGURES) == own | set(CI_FIGURES) | set(SLOW_FIGURES)
