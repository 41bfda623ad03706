"""Checkpoints of the finite elements: a run interrupted by a real Ctrl-C in the middle of a macro step waits for
the macro step's end, writes a consistent checkpoint, and resumed (in process and with `spamcv run --resume`)
ends in the state of the run never stopped, bit for bit."""

import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from comparisons.solvers import load_scene
from continuum.fe import solver as fe
from continuum.fe.model import Body
from spam.core.result import read_result
from tests.conftest import ROOT

SCENES = {"tension": ("book-9.2-fe-tension", {"resolution.nx": 24, "resolution.ny": 6, "time.t_end": 16000.0,
                                              "output.observations": 40, "output.render": False}),
          "penetration": ("book-9.10-fe-penetration", {"time.t_end": 20.0, "output.observations": 20,
                                                       "output.render": False})}


def _interrupted(scene, out, monkeypatch, at_substep):
    """The run of `scene` into `out`, sent SIGINT inside its `at_substep`-th central-difference step."""
    advance, calls = Body.advance, {"n": 0}

    def signalling(self, dt=None):
        calls["n"] += 1
        if calls["n"] == at_substep:
            os.kill(os.getpid(), signal.SIGINT)
        return advance(self, dt)

    monkeypatch.setattr(Body, "advance", signalling)
    with pytest.raises(KeyboardInterrupt):
        fe.run(scene, out_dir=out, progress=False)
    monkeypatch.setattr(Body, "advance", advance)
    assert read_result(out)["status"] == "interrupted" and (out / "checkpoint.npz").is_file()


@pytest.mark.parametrize("case", sorted(SCENES))
def test_an_interrupted_fe_run_resumes_bit_for_bit(case, tmp_path, monkeypatch):
    name, changes = SCENES[case]
    scene = load_scene(name, changes)
    whole = fe.run(scene, progress=False)
    _interrupted(scene, tmp_path, monkeypatch, at_substep=whole.counters["steps"] // 2)
    resumed = fe.run(scene, out_dir=tmp_path, progress=False, resume=True)
    assert 0 < resumed.provenance["resumed"]["step"] < scene.output.observations
    for key in ("time", "kinetic_energy", "energy_error", "external_work"):
        assert list(resumed.series[key]) == list(whole.series[key]), key
    assert resumed.final == whole.final and resumed.counters["steps"] == whole.counters["steps"]


def test_spamcv_run_resumes_an_fe_run(tmp_path, monkeypatch):
    name, changes = SCENES["tension"]
    scene = load_scene(name, changes)
    whole = fe.run(scene, progress=False)
    _interrupted(scene, tmp_path / "cut", monkeypatch, at_substep=whole.counters["steps"] // 3)
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1")
    done = subprocess.run([sys.executable, "-m", "comparisons.cli", "run", "--resume", str(tmp_path / "cut"),
                           "--quiet"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    r = read_result(tmp_path / "cut")
    assert r["status"] == "finished" and r["series"]["energy_error"] == list(whole.series["energy_error"])
