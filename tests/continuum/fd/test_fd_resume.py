"""Checkpoints of the grid solver: a run interrupted in the middle of a step and resumed, in process or with
`spamcv run --resume`, ends in the state of the run never stopped, bit for bit, with the same series, the same
energy budget (counted from the first start's energy) and the same steady-state verdict."""

import os
import subprocess
import sys

import numpy as np
import pytest

from comparisons.solvers import load_scene
from continuum.fd import solver as fd
from spam.core.result import read_result
from tests.conftest import ROOT

CHANGES = {"resolution.nx": 20, "resolution.ny": 10, "time.t_end": 3000.0, "time.steady_window": 100.0,
           "time.steady_tolerance": 1e-2, "output.observe_interval": 5.0}  # steady at t = 1574, step 620


def _interrupted(scene, out, monkeypatch, at_call):
    """The run of `scene` into `out`, stopped by Ctrl-C inside its `at_call`-th RK4 step."""
    step, calls = fd.rk4_step, {"n": 0}

    def stopping(*args):
        calls["n"] += 1
        if calls["n"] == at_call:
            raise KeyboardInterrupt
        return step(*args)

    monkeypatch.setattr(fd, "rk4_step", stopping)
    with pytest.raises(KeyboardInterrupt):
        fd.run(scene, out_dir=out, progress=False)
    monkeypatch.setattr(fd, "rk4_step", step)
    assert read_result(out)["status"] == "interrupted" and (out / "checkpoint.npz").is_file()


def test_an_interrupted_grid_run_resumes_bit_for_bit(tmp_path, monkeypatch):
    scene = load_scene("book-2.12-rayleigh-benard-periodic", CHANGES)
    whole = fd.run(scene, progress=False)
    _interrupted(scene, tmp_path, monkeypatch, at_call=150)
    resumed = fd.run(scene, out_dir=tmp_path, progress=False, resume=True)
    assert resumed.provenance["resumed"]["step"] == 149
    assert np.array_equal(resumed.state, whole.state)
    for name in ("time", "kinetic_energy", "nusselt_bottom", "energy_budget_residual"):
        assert list(resumed.series[name]) == list(whole.series[name]), name
    assert resumed.final["steady_at"] == whole.final["steady_at"] and whole.final["steady"]
    assert not (tmp_path / "checkpoint.npz").exists()  # finished: no checkpoint left


def test_spamcv_run_resumes_a_grid_run(tmp_path, monkeypatch):
    """`spamcv run --resume DIR` continues the grid's checkpoint (it used to refuse solver fd)."""
    scene = load_scene("book-2.12-rayleigh-benard-periodic", CHANGES)
    whole = fd.run(scene, progress=False)
    _interrupted(scene, tmp_path / "cut", monkeypatch, at_call=40)
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1")
    done = subprocess.run([sys.executable, "-m", "comparisons.cli", "run", "--resume", str(tmp_path / "cut"),
                           "--quiet"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    r = read_result(tmp_path / "cut")
    assert r["status"] in ("finished", "steady") and r["provenance"]["resumed"]["step"] == 39
    assert r["series"]["kinetic_energy"] == list(whole.series["kinetic_energy"])
