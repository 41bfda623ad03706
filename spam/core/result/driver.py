"""The shared time loop: progress bar, diagnostics, snapshots, blow-up detection, a series flushed to disk at
least every minute, checkpoints to resume from, and Ctrl-C (or SIGTERM, which the command line turns into it)
that saves the state reached."""

from __future__ import annotations

import time as _time
from typing import Callable

from spam.core.result.result import Result, SimulationError


def run_steps(
    result: Result,
    n_steps: int,
    advance: Callable[[], None],
    observe: Callable[[], dict],
    health: Callable[[], str | None],
    state: Callable[[], dict],
    save: Callable[[int, str | None, dict], None],
    observe_every: int = 1,
    snapshot_every: int = 0,
    clock: Callable[[], float] | None = None,
    progress: bool = True,
    label: str = "",
    stop: Callable[[], str | None] | None = None,
    flush_seconds: float = 60.0,
    checkpoint: Callable[[int], None] | None = None,
    checkpoint_every: int = 0,
    checkpoint_seconds: float = 600.0,
    first_step: int = 0,
) -> Result:
    """Advance `n_steps`, recording `observe()` every `observe_every` steps and calling
    `save(step, tag, state())` every `snapshot_every` steps (0: first and last only).

    `health()` returns None or a description of what went wrong (checked at every observation, after
    `observe()`, so it judges the state just reached); then the
    last healthy `state()` is saved with tag 'last_good', the result is written with status 'blown-up' and
    SimulationError says where and when.
    Ctrl-C saves the state of the last finished step (tag 'interrupted') and writes everything so far (status
    'interrupted') before re-raising. `stop()`, asked after every observation, may end the run early by returning
    its final status (for example 'steady'). result.json (with the series) is rewritten at least every
    `flush_seconds` of wall time. `checkpoint(step)` is called at the first observation after every
    `checkpoint_every` steps (0: never by count) or `checkpoint_seconds` of wall time, and on an interrupt.
    `first_step` > 0 continues a run restored from a checkpoint at that step (the result already holds its series).
    """
    from tqdm import tqdm

    clock = clock or (lambda: float("nan"))
    start, earlier = _time.perf_counter(), result.wall_seconds
    bar = tqdm(total=n_steps, initial=first_step, desc=label or result.solver, disable=not progress,
               mininterval=1.0, leave=False)
    if not first_step:
        result.record({"step": 0, **observe()})
    good = (first_step, state())
    if not first_step:
        save(0, None, good[1])
    result.status = "running"
    result.write()  # 'running', with this process's pid: a run killed from here on reads 'killed'
    step = done = checkpointed = first_step
    flushed = checkpointed_at = start
    try:
        for step in range(first_step + 1, n_steps + 1):
            try:
                advance()
                problem = None
            except SimulationError as exc:  # a solver that detects trouble inside a step
                problem = str(exc)
            done = step
            bar.update(1)
            is_obs = step % observe_every == 0 or step == n_steps
            if is_obs or problem:
                row = None
                if not problem:  # observe first, so that health() judges this state, not the last one observed
                    try:
                        row = observe()
                    except SimulationError as exc:
                        problem = str(exc)
                problem = problem or health()
                if problem:
                    result.status = "blown-up"
                    result.final = {"error": problem, "step": step, "time": clock()}
                    result.wall_seconds = earlier + _time.perf_counter() - start
                    save(good[0], "last_good", good[1])
                    raise SimulationError(
                        f"{result.solver}: {problem} at step {step}, t = {clock():.6g}; "
                        f"last good state kept on disk (tag 'last_good')"
                    )
                result.record({"step": step, **row})
                good = (step, state())
                now = _time.perf_counter()
                if checkpoint is not None and (checkpoint_every and step - checkpointed >= checkpoint_every
                                               or now - checkpointed_at > checkpoint_seconds):
                    result.wall_seconds = earlier + now - start
                    checkpoint(step)
                    checkpointed, checkpointed_at = step, now
                if now - flushed > flush_seconds:
                    result.write()
                    flushed = now
                early = stop() if stop is not None else None
                if early:
                    save(step, None, good[1])
                    result.status = early
                    return result
            if snapshot_every and step % snapshot_every == 0 and step != n_steps:
                save(step, None, state())
        save(n_steps, None, state())
        result.status = "finished"
        result.discard_checkpoint()
    except KeyboardInterrupt:
        result.status = "interrupted"
        result.final.setdefault("interrupted_at_step", done)
        save(done, "interrupted", state())
        if checkpoint is not None:
            result.wall_seconds = earlier + _time.perf_counter() - start
            checkpoint(done)
        raise
    finally:
        bar.close()
        result.wall_seconds = earlier + _time.perf_counter() - start
        result.write()
    return result
