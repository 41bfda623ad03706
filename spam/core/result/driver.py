"""The shared time loop: progress bar, diagnostics, snapshots, blow-up detection, a series flushed to disk at
least every minute, checkpoints to resume from, and Ctrl-C (or SIGTERM, which the command line turns into it)
that saves the state reached.

A solver hands the loop a `Stepper` (what one step, one observation, one snapshot and one checkpoint are) and a
`Schedule` (how many steps, and how often each happens)."""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time as _time
from dataclasses import dataclass
from typing import Callable

from spam.core.result.result import Result, SimulationError, stopped_message


@dataclass(frozen=True)
class Stepper:
    """The solver's side of the loop.

    `advance()` makes one step; `observe()` returns the diagnostics row of the state just reached; `health()`
    returns None or what went wrong with it; `state()` returns a copy of the state, which `save(step, tag, state)`
    writes as a snapshot; `clock()` is the simulated time; `stop()`, asked after every observation, may end the run
    early by returning its final status (for example 'steady'); `checkpoint(step)` writes a checkpoint."""

    advance: Callable[[], None]
    observe: Callable[[], dict]
    health: Callable[[], str | None]
    state: Callable[[], dict]
    save: Callable[[int, str | None, dict], None]
    clock: Callable[[], float] = lambda: float("nan")
    stop: Callable[[], str | None] | None = None
    checkpoint: Callable[[int], None] | None = None


@dataclass(frozen=True)
class Schedule:
    """How many steps, and how often: an observation every `observe_every` steps, a snapshot every
    `snapshot_every` (0: first and last only), a checkpoint at the first observation after `checkpoint_every`
    steps (0: never by count) or `checkpoint_seconds` of wall time, result.json rewritten at least every
    `flush_seconds`. `first_step` > 0 continues a run restored from a checkpoint at that step."""

    n_steps: int
    observe_every: int = 1
    snapshot_every: int = 0
    checkpoint_every: int = 0
    checkpoint_seconds: float = 600.0
    flush_seconds: float = 60.0
    first_step: int = 0
    progress: bool = True
    label: str = ""


#: set by `request_stop`: every time loop of this process stops before its next step, as at Ctrl-C
STOP = threading.Event()


def request_stop() -> None:
    """Stop every run of this process before its next step as Ctrl-C does (state, series and checkpoint written,
    status interrupted), from any thread: how a sweep stops the runs of workers whose threads no signal reaches
    (a Dask worker runs its tasks outside its main thread)."""
    STOP.set()


class _Clock:
    """Wall time of this run (plus what a resumed run had used), and when the last flush and checkpoint were."""

    def __init__(self, result: Result, step: int):
        self.start, self.earlier = _time.perf_counter(), result.wall_seconds
        self.flushed = self.checkpointed_at = self.start
        self.checkpointed = step

    def total(self) -> float:
        return self.earlier + _time.perf_counter() - self.start


def run_steps(result: Result, stepper: Stepper, schedule: Schedule) -> Result:
    """Advance the schedule's steps, observing, saving and checkpointing as it says.

    At every observation `health()` judges the state just reached; on a problem the last healthy state is saved
    with tag 'last_good', the result is written with status 'blown-up' and SimulationError says where and when.
    Ctrl-C (or `request_stop`) saves the state of the last finished step (tag 'interrupted') and a checkpoint, and
    writes everything so far (status 'interrupted') before re-raising."""
    from tqdm import tqdm

    first, n_steps = schedule.first_step, schedule.n_steps
    bar = tqdm(total=n_steps, initial=first, desc=schedule.label or result.solver, disable=not schedule.progress,
               mininterval=1.0, leave=False)
    if not first:
        result.record({"step": 0, **stepper.observe()})
    good = (first, stepper.state())
    if not first:
        stepper.save(0, None, good[1])
    result.status = "running"
    result.write()  # 'running', with this process's pid: a run killed from here on reads 'killed'
    clock = _Clock(result, first)
    done = first
    try:
        for step in range(first + 1, n_steps + 1):
            if STOP.is_set():
                raise KeyboardInterrupt
            problem = _advance(stepper)
            done = step
            bar.update(1)
            if step % schedule.observe_every == 0 or step == n_steps or problem:
                good = _observation(result, stepper, schedule, clock, step, good, problem)
                early = stepper.stop() if stepper.stop is not None else None
                if early:  # a finished run too (steady, say): it needs no checkpoint
                    stepper.save(step, None, good[1])
                    result.status = early
                    result.discard_checkpoint()
                    return result
            if schedule.snapshot_every and step % schedule.snapshot_every == 0 and step != n_steps:
                stepper.save(step, None, stepper.state())
        stepper.save(n_steps, None, stepper.state())
        result.status = "finished"
        result.discard_checkpoint()
    except KeyboardInterrupt:
        result.status = "interrupted"
        result.final.setdefault("interrupted_at_step", done)
        stepper.save(done, "interrupted", stepper.state())
        if stepper.checkpoint is not None:
            result.wall_seconds = clock.total()
            stepper.checkpoint(done)
        raise
    finally:
        bar.close()
        result.wall_seconds = clock.total()
        result.write()
    return result


def _advance(stepper: Stepper) -> str | None:
    """One step; the problem a solver detects inside it, or None."""
    try:
        stepper.advance()
    except SimulationError as exc:
        return str(exc)
    return None


def _observation(result, stepper, schedule, clock, step, good, problem):
    """Observe the state just reached (first, so that health() judges it, not the last one observed), stop on a
    problem keeping the last good state, record the row, checkpoint and flush when due. Returns the new last good
    (step, state)."""
    row = None
    if not problem:
        try:
            row = stepper.observe()
        except SimulationError as exc:
            problem = str(exc)
    problem = problem or stepper.health()
    if problem:
        result.status = "blown-up"
        result.final = {"error": problem, "step": step, "time": stepper.clock()}
        result.wall_seconds = clock.total()
        stepper.save(good[0], "last_good", good[1])
        raise SimulationError(stopped_message(result.solver, result.final), result.final)
    result.record({"step": step, **row})
    good = (step, stepper.state())
    now = _time.perf_counter()
    due = schedule.checkpoint_every and step - clock.checkpointed >= schedule.checkpoint_every
    if stepper.checkpoint is not None and (due or now - clock.checkpointed_at > schedule.checkpoint_seconds):
        result.wall_seconds = clock.total()
        stepper.checkpoint(step)
        clock.checkpointed, clock.checkpointed_at = step, now
    if now - clock.flushed > schedule.flush_seconds:
        result.write()
        clock.flushed = now
    return good


def sigterm_interrupts(signum, frame):
    """The SIGTERM handler of every command: a scheduler's or `kill`'s stop taken like Ctrl-C, so the time loop
    saves the state it reached, its series and its checkpoint."""
    raise KeyboardInterrupt


@contextlib.contextmanager
def deferred_interrupts():
    """Ctrl-C and SIGTERM held back until the block ends, then delivered to the handlers they had (Ctrl-C and the
    commands' SIGTERM raise KeyboardInterrupt): for a solver step made of many updates in place (a
    finite-element macro step), so that an interrupt saves a consistent state. Outside the main thread, where no
    handler can be set, the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    before = {sig: signal.signal(sig, lambda signum, frame: caught.append(signum))
              for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in before.items():
            signal.signal(sig, handler)
    for sig in dict.fromkeys(caught):
        if callable(before[sig]):
            before[sig](sig, None)
        elif before[sig] == signal.SIG_DFL:
            os.kill(os.getpid(), sig)
