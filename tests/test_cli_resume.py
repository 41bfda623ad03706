"""Checkpoints and resume: a small SPAM run killed with SIGKILL and resumed with `spamcv run --resume` ends in the
same state, bit for bit, as the same run uninterrupted at the same thread count."""

import json
import os
import subprocess
import sys

import numpy as np

from spam.core.result import read_result
from tests.conftest import ROOT, kill_at_first_checkpoint

SMALL = ["verify-shear-wave", "--set", "initial.counts=[12, 12]", "--set", "domain.upper=[12.0, 12.0]",
         "--set", "initial.velocity='random'", "--set", "initial.velocity_amplitude=0.1",
         "--set", "initial.displacement=0.1", "--set", "time.t_end=800.0", "--set", "output.every=10",
         "--set", "output.checkpoint_every=100", "--quiet"]
ENV = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1")


def _cli(*argv, wait=True):
    proc = subprocess.Popen([sys.executable, "-m", "comparisons.cli", *argv], cwd=ROOT, env=ENV,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if wait:
        assert proc.wait(timeout=600) == 0, proc.stderr.read()
    return proc


def _final_state(out):
    r = json.loads((out / "result.json").read_text())
    assert r["status"] == "finished"
    return np.load(out / r["snapshots"][-1]["npz"])["y"], r


def test_a_killed_run_resumes_bit_for_bit(tmp_path):
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    kill_at_first_checkpoint(_cli("run", *SMALL, "--out", str(cut), wait=False), tmp_path,
                             ".cut.partial-*/checkpoint.npz")
    (partial,) = tmp_path.glob(".cut.partial-*")
    assert read_result(partial)["status"] == "killed"
    _cli("run", "--resume", str(cut))
    _cli("run", *SMALL, "--out", str(whole))
    y_cut, r_cut = _final_state(cut)
    y_whole, r_whole = _final_state(whole)
    assert np.array_equal(y_cut, y_whole)
    assert r_cut["series"]["time"] == r_whole["series"]["time"]
    assert r_cut["series"]["total_energy"] == r_whole["series"]["total_energy"]
    assert r_cut["provenance"]["resumed"]["step"] >= 100
    assert not list(tmp_path.glob(".cut.partial-*"))  # the resumed folder took its place
    assert not (cut / "checkpoint.npz").exists()  # and, finished, needs no checkpoint
