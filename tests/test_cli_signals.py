"""Stops that lose nothing: SIGTERM is taken like Ctrl-C (state and series saved, status 'interrupted', exit 130),
the series reaches the disk at least every flush interval, and a 'running' result whose process died reads
'killed'."""

import json
import os
import signal
import subprocess
import sys
import time

from spam.core.result import Result, Schedule, Stepper, read_result, run_steps
from tests.conftest import ROOT, SCENES

LONG_MD = [str(SCENES / "book-1.9-molecular-dynamics.toml"), "--set", "time.t_end=100000", "--set", "output.every=50",
           "--quiet"]


def _start(out):
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "comparisons.cli", "run", *LONG_MD, "--out", str(out)],
                            cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not list(out.parent.glob(f".{out.name}.partial-*/result.json")):  # the run has started stepping
        assert proc.poll() is None and time.time() < deadline, proc.stderr.read() if proc.poll() is not None else ""
        time.sleep(0.2)
    time.sleep(1.0)
    return proc


def test_sigterm_saves_the_state_and_exits_130(tmp_path):
    out = tmp_path / "r"
    proc = _start(out)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 130
    r = json.loads((out / "result.json").read_text())
    assert r["status"] == "interrupted" and r["final"]["interrupted_at_step"] > 0
    assert len(r["series"]["time"]) >= 2
    assert any(s["npz"].endswith("state_interrupted.npz") for s in r["snapshots"])
    assert (out / "fields" / "state_interrupted.npz").exists()


def test_a_killed_run_reads_killed(tmp_path):
    out = tmp_path / "r"
    proc = _start(out)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    (partial,) = out.parent.glob(f".{out.name}.partial-*")
    assert json.loads((partial / "result.json").read_text())["status"] == "running"
    assert read_result(partial)["status"] == "killed"


def test_the_series_is_flushed_while_running(tmp_path):
    result = Result("test", out_dir=tmp_path)
    clock = {"step": 0}
    on_disk = []

    def advance():
        clock["step"] += 1
        on_disk.append(len(json.loads((tmp_path / "result.json").read_text())["series"].get("time", [])))

    run_steps(result, Stepper(advance, lambda: {"time": float(clock["step"])}, lambda: None, lambda: {},
                              lambda *a: None), Schedule(5, progress=False, flush_seconds=0.0))
    assert on_disk == [1, 2, 3, 4, 5]  # each observation on disk before the next step
