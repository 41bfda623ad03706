"""Shared test helpers: reference numbers from data/reference, scene loading with overrides, killing a run at its
first checkpoint, a book figure's module fixtures; Python's own Ctrl-C handler for the whole session."""

import json
import signal
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "data" / "scenes"


@pytest.fixture(scope="session", autouse=True)
def python_interrupts():
    """The tests that send themselves SIGINT expect Python's KeyboardInterrupt, whatever disposition the session
    inherited: a shell's background job starts with SIGINT ignored, and an ignored interrupt is rightly dropped."""
    inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, inherited)


@pytest.fixture(scope="session")
def book():
    """Book reference numbers for the SPAM core (data/reference/book-spam-core.json)."""
    return json.loads((ROOT / "data" / "reference" / "book-spam-core.json").read_text())


def scene_path(name: str) -> Path:
    return SCENES / name


def interrupted_and_resumed(scene, out: Path, monkeypatch, at_call: int):
    """The SPAM run of `scene` into `out`, interrupted (KeyboardInterrupt) at the integrator's `at_call`-th call,
    then resumed from its checkpoint there: the resumed run's result."""
    from spam import solver
    from spam.integrators import INTEGRATORS

    name = scene.time.integrator
    step, calls = INTEGRATORS[name], {"n": 0}

    def stopping(rates, y, t, dt):
        calls["n"] += 1
        if calls["n"] == at_call:
            raise KeyboardInterrupt
        return step(rates, y, t, dt)

    monkeypatch.setitem(INTEGRATORS, name, stopping)
    with pytest.raises(KeyboardInterrupt):
        solver.run(scene, out_dir=out, progress=False)
    monkeypatch.setitem(INTEGRATORS, name, step)
    return solver.run(scene, out_dir=out, progress=False, resume=True)


def kill_at_first_checkpoint(proc, folder: Path, pattern: str, seconds: float = 300.0):
    """SIGKILL the process `proc` as soon as a file matching `pattern` (a glob below `folder`, its checkpoint)
    appears; fails if it ends first or nothing appears within `seconds`."""
    deadline = time.time() + seconds
    while not list(folder.glob(pattern)):
        assert proc.poll() is None and time.time() < deadline, "the run ended before its first checkpoint"
        time.sleep(0.05)
    proc.kill()
    proc.wait(timeout=60)


def figure_fixtures(name: str, check):
    """The module fixtures `quick` and `full` of a figure test: `spamcv reproduce NAME` made in a temporary folder
    in its quick and its full form, as {quantity: book entry}; `check(folder)` asserts the files it wrote."""
    from comparisons import figures

    def make(tmp_path_factory, quick: bool) -> dict:
        out = tmp_path_factory.mktemp(name)
        entries = {e["name"]: e for e in figures.make(name, out, quick=quick)}
        check(out)
        return entries

    return (pytest.fixture(scope="module", name="quick")(lambda tmp_path_factory: make(tmp_path_factory, True)),
            pytest.fixture(scope="module", name="full")(lambda tmp_path_factory: make(tmp_path_factory, False)))
