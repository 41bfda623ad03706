"""The executors of a sweep (comparisons/executors.py, `--executor serial|processes|dask`): the same rows in the
same order as the serial sweep, a sweep whose worker is killed resumes its run from the run store, and the option
errors. Tiny sweeps (N = 450 for 20 to 60 book time units against the 50 x 25 grid, the quick shear wave), at
most 2 workers of 1 numba thread each."""

import json
import os
import signal
import threading
import time
from dataclasses import dataclass

import numba
import numpy as np
import pytest

from comparisons import executors, rayleigh_benard as rb
from comparisons.cli import main
from comparisons.executors import Executor, executor_of
from comparisons.options import OptionError
from comparisons.verify.sweep import verify

#: columns that measure the machine, not the run (the shared machine's load differs from sweep to sweep)
TIMING = ("wall_seconds", "particle_updates_per_second", "predicted_seconds")
PARALLEL = [Executor("processes", 2, 1), Executor("dask", 2, 1)]


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """The 50 x 25 grid reference (about 10 s), shared by every sweep of the module through its cache."""
    return rb.grid_reference("rigid", 50, cache=tmp_path_factory.mktemp("grid"), progress=False)


@pytest.fixture()
def one_thread(monkeypatch):
    """The serial sweep at the workers' single numba thread (a run's sums depend on its thread count); the main
    process draws no plots and measures no throughput (neither is compared here, and both cost seconds)."""
    from comparisons.figures import comparison_plots
    from comparisons.rayleigh_benard import sweep

    monkeypatch.setattr(comparison_plots, "comparison_plots", lambda *a, **k: None)
    monkeypatch.setattr(sweep, "measure_throughput", lambda *a, **k: 1e6)
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


def _sweep(cases, options, grid, out, executor=None, echo=lambda *_: None):
    rb.write_cache(grid, out / "cache")
    return rb.compare(cases, options, grid.nx, out, progress=False, echo=echo, executor=executor)


def _measures(rows):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def _same_report(a, b):
    np.testing.assert_equal(_measures(a["rows"]), _measures(b["rows"]))
    assert a["run_dirs"] == b["run_dirs"] and a["histories"] == b["histories"] and a["fits"] == b["fits"]


def test_processes_and_dask_give_the_serial_rows(tmp_path, grid, one_thread):
    """Two runs (static and dynamic mirror) serially, on 2 processes and on a 2-worker Dask LocalCluster: the same
    rows in the same (serial) order, KE histories, run folders and fits; only the timing columns differ. Each
    parallel sweep says one line per finished run."""
    cases, options = rb.cases_of([(450, 3.0)], ("static", "dynamic")), rb.Options(t_book=20.0)
    serial = _sweep(cases, options, grid, tmp_path / "serial")
    assert [r["walls"] for r in serial["rows"]] == ["grid", "static", "dynamic"]
    for executor in PARALLEL:
        said = []
        report = _sweep(cases, options, grid, tmp_path / executor.kind, executor, said.append)
        _same_report(serial, report)
        finished = [line for line in said if line.startswith("finished ")]
        assert len(finished) == 2 and finished[-1].startswith("finished 2 of 2: ") and executor.kind in finished[-1]
        stored = json.loads((tmp_path / executor.kind / "comparison.json").read_text())
        assert [r["scene"] for r in stored["rows"]] == [r["scene"] for r in serial["rows"]]


def test_verify_on_processes_gives_the_serial_rows(tmp_path, one_thread, monkeypatch):
    """The shear wave at n = 16 and 24 (the two coarsest quick sizes, fixed h/dx) serially and on 2 processes: the
    same rows, in the plan's order, and the same orders; run again, the processes sweep takes every row from
    rows.jsonl and starts no worker."""
    from dataclasses import replace

    from comparisons.verify import flows

    monkeypatch.setitem(flows.FLOWS, "shear-wave", replace(flows.FLOWS["shear-wave"], quick=(16, 24)))
    monkeypatch.setattr(executors, "_on_processes", _no_pool_after_the_first(executors._on_processes))

    def sweep(out, executor=None):
        return verify(("shear-wave",), ("book",), ("fixed",), quick=True, out=out, echo=lambda *_: None,
                      progress=False, executor=executor)

    serial, parallel = sweep(tmp_path / "serial"), sweep(tmp_path / "processes", PARALLEL[0])
    np.testing.assert_equal(_measures(serial["rows"]), _measures(parallel["rows"]))
    assert [r["n"] for r in parallel["rows"]] == sorted(r["n"] for r in parallel["rows"])
    np.testing.assert_equal([{k: v for k, v in o.items() if k != "wall_seconds"} for o in serial["orders"]],
                            [{k: v for k, v in o.items() if k != "wall_seconds"} for o in parallel["orders"]])
    logged = (tmp_path / "processes" / "rows.jsonl").read_text()
    again = sweep(tmp_path / "processes", PARALLEL[0])
    assert (tmp_path / "processes" / "rows.jsonl").read_text() == logged
    np.testing.assert_equal(again["rows"], parallel["rows"])


def test_solid_comparison_on_processes_gives_the_serial_rows(tmp_path):
    """`compare penetration` (FE and SPAM at element size and spacing 2, 20 time units) serially and with
    `--executor processes --workers 2 --threads 1`: the same rows in the same order (FE first) and curves; the
    processes sweep says one line per finished run."""
    import subprocess
    import sys

    from tests.conftest import ROOT

    def compare(out, *more):
        argv = ["compare", "penetration", "--dx", "2", "--fe-element", "2", "--t-end", "20", "--quiet",
                "--threads", "1", "--out", str(out), *more]
        done = subprocess.run([sys.executable, "-m", "comparisons.cli", *argv], cwd=ROOT, capture_output=True,
                              text=True, timeout=600, env=dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1"))
        assert done.returncode == 0, done.stdout + done.stderr
        return done.stdout, json.loads((out / "comparison.json").read_text())

    _, serial = compare(tmp_path / "serial")
    said, parallel = compare(tmp_path / "processes", "--executor", "processes", "--workers", "2")
    timing = ("wall_s", "updates_per_second")
    rows = [[{k: v for k, v in r.items() if k not in timing} for r in report["rows"]] for report in (serial, parallel)]
    assert rows[0] == rows[1]
    assert [r["method"] for r in parallel["rows"]] == ["fe", "spam"]
    assert parallel["curves"] == serial["curves"] and parallel["fits"] == serial["fits"]
    assert said.count("finished ") == 2 and "finished 2 of 2: " in said


@dataclass(frozen=True)
class CheckpointedCase(rb.Case):
    """A case whose run writes a checkpoint every 10 steps, without a Verlet skin (so that a resumed run ends bit
    for bit where the uninterrupted one does, see test_rayleigh_benard); importable by the workers."""

    def scene(self, options):
        return super().scene(options).replace({"output.checkpoint_every": 10, "resolution.skin": 0.0})


def _kill_worker_at_first_checkpoint(runs, killed, seconds=120.0):
    """SIGKILL the process that runs the run in `runs` once its checkpoint is written (its pid is in the run's
    result.json); the pid goes into `killed`."""
    deadline = time.time() + seconds
    while time.time() < deadline:
        for checkpoint in runs.glob("*/checkpoint.npz"):
            try:
                pid = json.loads((checkpoint.parent / "result.json").read_text())["provenance"]["pid"]
            except (OSError, ValueError, KeyError):
                continue
            if pid != os.getpid():
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
        time.sleep(0.02)


@pytest.mark.parametrize("kind", ["processes", "dask"])
def test_a_sweep_whose_worker_is_killed_resumes(tmp_path, grid, one_thread, kind):
    """The worker running a sweep's run is SIGKILLed after the run's first checkpoint (every 10 steps of 90). On
    processes the sweep stops with one line that says to run it again, and run again it resumes the run from the
    checkpoint; on Dask the cluster gives the run to a new worker, which resumes it, and the sweep ends by
    itself. Either way the row and the run's series are those of the uninterrupted serial sweep."""
    from spam.core.result import read_result

    cases, options = [CheckpointedCase(450, 3.0)], rb.Options(t_book=60.0)
    whole = _sweep(cases, options, grid, tmp_path / "whole")
    out, killed, said = tmp_path / kind, [], []
    watcher = threading.Thread(target=_kill_worker_at_first_checkpoint, args=(out / "runs", killed), daemon=True)
    watcher.start()
    executor = Executor(kind, 2, 1)
    if kind == "processes":
        with pytest.raises(RuntimeError, match="a worker process of the sweep died.*run the same command again"):
            _sweep(cases, options, grid, out, executor)
        watcher.join()
        resumed = _sweep(cases, options, grid, out, executor, said.append)
    else:
        resumed = _sweep(cases, options, grid, out, executor, said.append)
        watcher.join()
    assert killed, "no worker was killed"
    assert any("resuming the stopped run" in line for line in said), said
    folders = [o / r["run_dirs"][cases[0].label] for o, r in ((tmp_path / "whole", whole), (out, resumed))]
    runs = [read_result(f) for f in folders]
    # from the checkpoint the kill found: the first (step 10) unless the run wrote the next one in the meantime
    step = runs[1]["provenance"]["resumed"]["step"]
    assert step % 10 == 0 and 10 <= step < 90 and runs[1]["status"] == "finished"
    assert runs[0]["series"] == runs[1]["series"]
    np.testing.assert_equal(_measures(whole["rows"]), _measures(resumed["rows"]))


@pytest.mark.parametrize("kind", ["processes", "dask"])
def test_a_stopped_sweep_stops_its_runs_with_their_checkpoints(tmp_path, grid, kind):
    """SIGTERM (or Ctrl-C) to `spamcv compare --executor processes|dask` while its run goes on: the main process
    stops the worker's run (SIGTERM to a pool's process; `request_stop` in a Dask worker, whose runs go on outside
    its main thread), which writes its state and checkpoint (status interrupted), and exits 130 with the run in
    OUT.failed; run again, the comparison resumes that run from its checkpoint."""
    import subprocess
    import sys

    from spam.core.result import read_result
    from tests.conftest import ROOT

    out = tmp_path / "out"
    rb.write_cache(grid, out / "cache")
    # 1500 steps, some seconds: the signal, a second after the run starts, must find it running
    argv = [sys.executable, "-m", "comparisons.cli", "compare", "rayleigh-benard", "--quick", "--N", "1250",
            "--t-end", "600", "--grid", str(grid.nx), "--threads", "1", "--quiet", "--executor", kind,
            "--workers", "1", "--overwrite", "--out", str(out)]
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1")
    proc = subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    deadline = time.time() + 120
    while not list(tmp_path.glob(".out.partial-*/runs/*/result.json")):
        assert proc.poll() is None and time.time() < deadline, proc.stdout.read() if proc.poll() is not None else ""
        time.sleep(0.05)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    said = proc.communicate(timeout=120)[0]
    assert proc.returncode == 130, said
    (run,) = (tmp_path / "out.failed" / "runs").iterdir()
    assert read_result(run)["status"] == "interrupted" and (run / "checkpoint.npz").is_file(), said
    again = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=300, env=env)
    assert again.returncode == 0, again.stdout + again.stderr
    assert "resuming the stopped run" in again.stdout and "finished 1 of 1: " in again.stdout


def _no_pool_after_the_first(real):
    """`_on_processes` that may start one pool only."""
    started = []

    def once(*args):
        assert not started, "a second pool was started"
        started.append(1)
        yield from real(*args)
    return once


def test_runs_of_one_folder_run_once(tmp_path):
    """Two entries of a sweep with the same key (the same run folder) run once on a parallel executor and both
    get its result; the serial executor runs each entry (the second then comes from the store)."""
    calls, got, serial = [], {}, {}
    Executor("processes", 2, 1).run(_twice, [(1,), (1,), (2,)], got.__setitem__, keys=["a", "a", "b"],
                                    echo=calls.append)
    assert got == {0: 2, 1: 2, 2: 4}
    assert sum(line.startswith("finished ") for line in calls) == 3
    Executor().run(_twice, [(1,), (1,)], serial.__setitem__, keys=["a", "a"], echo=calls.append)
    assert serial == {0: 2, 1: 2}


def _twice(x, echo=print):
    return 2 * x


@pytest.mark.parametrize("argv, message", [
    (["--workers", "0"], "argument --workers: 0: expected an integer > 0"),
    (["--executor", "foo"], "argument --executor: invalid choice: 'foo'"),
    (["--scheduler", "tcp://127.0.0.1:8786"], "option --scheduler = 'tcp://127.0.0.1:8786' applies to --executor dask"),
    (["--executor", "processes", "--scheduler", "tcp://127.0.0.1:8786"], "applies to --executor dask only"),
    (["--workers", "2"], "option --workers = 2 applies to --executor processes or dask"),
    (["--executor", "dask", "--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"], "has its own workers"),
    (["--executor", "processes", "--rescore"], "option --executor runs the runs of a sweep; --rescore runs none"),
])
def test_option_errors(tmp_path, capsys, argv, message):
    """Each bad executor option stops before any computation with one line and exit code 2."""
    try:
        code = main(["compare", "rayleigh-benard", "--quick", "--out", str(tmp_path / "out"), *argv])
    except SystemExit as stop:  # argparse exits with 2
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err, err
    assert not (tmp_path / "out").exists()


def test_option_errors_of_other_commands(tmp_path, capsys):
    """verify and compare tension check the executor options the same way (one line each, exit code 2, before any
    run); `spamcv run`, one run and no sweep, has no --executor."""
    assert main(["verify", "--quick", "--workers", "2", "--out", str(tmp_path / "v")]) == 2
    assert "option --workers = 2 applies to --executor processes or dask" in capsys.readouterr().err
    assert main(["compare", "tension", "--quick", "--scheduler", "tcp://127.0.0.1:8786", "--out",
                 str(tmp_path / "t")]) == 2
    assert "option --scheduler = 'tcp://127.0.0.1:8786' applies to --executor dask only" in capsys.readouterr().err
    assert main(["compare", "penetration", "--executor", "dask", "--rescore", "--out", str(tmp_path / "p")]) == 2
    assert "--rescore runs none" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        main(["run", "book-5.9-periodic-shear-flow", "--executor", "processes", "--out", str(tmp_path / "r")])
    assert stop.value.code == 2 and "unrecognized arguments: --executor processes" in capsys.readouterr().err
    assert not any((tmp_path / name).exists() for name in "vtpr")


def test_workers_times_threads_at_most_the_cores(monkeypatch):
    """On 2 cores: 2 workers x 2 threads is refused naming both options and what is allowed; --threads 0 shares
    the cores among the workers; more workers than cores is refused; the default is one worker per core."""
    monkeypatch.setattr(executors, "machine_cores", lambda: 2)
    monkeypatch.setattr(numba.config, "NUMBA_NUM_THREADS", 2)
    with pytest.raises(OptionError, match=r"options --workers 2 x --threads 2 = 4 threads exceed the 2 cores .*"
                                          r"allowed: --workers x --threads <= 2"):
        executor_of("processes", 2, 2, None)
    with pytest.raises(OptionError, match="option --workers = 3 exceeds the 2 cores"):
        executor_of("dask", 3, 0, None)
    assert executor_of("processes", 2, 0, None) == Executor("processes", 2, 1)
    assert executor_of("processes", 1, 0, None) == Executor("processes", 1, 2)
    assert executor_of("dask", None, 1, None) == Executor("dask", 2, 1)
    assert executor_of(None, None, 0, None) == Executor()
    assert executor_of("dask", None, 0, "tcp://127.0.0.1:8786") == Executor("dask", 1, 0, "tcp://127.0.0.1:8786")
