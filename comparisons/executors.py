"""How a sweep runs its independent runs (`--executor`): one after another in this process (`serial`, the default
and the behaviour before there was a choice), in a pool of `--workers` processes (`processes`,
concurrent.futures), or on Dask (`dask`: a LocalCluster of `--workers` processes, or the scheduler at
`--scheduler ADDRESS`).

A run is a call `task(*args, echo=...)` of a module-level function whose arguments and result pickle;
`Executor.run` hands each result to the sweep's `done(index, result)`. Each run
still goes through the sweep's own store (the run store OUT/runs/<hash>/ of `compare`, rows.jsonl of `verify`),
so a sweep that was killed, or whose worker was, resumes its stopped runs and reuses its finished ones when run
again. The main process takes the results as they finish, says one line per finished run (with the lines the run
itself said), and the sweep puts each result in its place in the plan, so the rows come out in the serial order
whatever the order of finishing. The numba threads of each run are `threads` (a run's numbers depend on the
thread count only through the order of its parallel sums: the same --threads gives the same rows).
"""

from __future__ import annotations

import copy
import os
import time
from dataclasses import dataclass

from comparisons.options import OptionError

EXECUTORS = ("serial", "processes", "dask")


def machine_cores() -> int:
    """The cores this process may run on (its CPU affinity), what the workers' threads share."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class Executor:
    """Where the runs of a sweep run: `kind` (EXECUTORS), `workers` processes of `threads` numba threads each
    (0: leave numba's count as it is), or the Dask cluster at `scheduler`."""

    kind: str = "serial"
    workers: int = 1
    threads: int = 0
    scheduler: str | None = None

    @property
    def serial(self) -> bool:
        return self.kind == "serial"

    def run(self, task, args: list[tuple], done, names=None, keys=None, echo=print) -> None:
        """Run `task(*args[index], echo=...)` for every index and call `done(index, result)` in the main process
        as each run finishes. Serial: in order, in this process, `echo` said as it goes. Otherwise each run's lines
        are said when it finishes, then 'finished k of n: NAME (...)'. Runs with the same `keys` entry run once
        and give the same result (a copy) to each of their indices: two workers never write one run folder. An
        exception in `done`, Ctrl-C or SIGTERM stops the runs still going (each writes its checkpoint)."""
        if self.serial:
            for i, a in enumerate(args):
                done(i, task(*a, echo=echo))
            return
        names = names or [f"run {i + 1}" for i in range(len(args))]
        keys = keys or list(range(len(args)))
        first: dict = {}
        for i, k in enumerate(keys):
            first.setdefault(k, []).append(i)
        groups = list(first.values())
        if not groups:  # nothing left to run: no pool or cluster is started
            return
        started, finished = time.perf_counter(), 0
        results = self._unordered(task, [args[group[0]] for group in groups])
        try:
            for g, (result, lines) in results:
                for line in lines:
                    echo(line)
                for n, i in enumerate(groups[g]):
                    finished += 1
                    echo(f"finished {finished} of {len(args)}: {names[i]} ({time.perf_counter() - started:.1f} s "
                         f"into the sweep, {self.kind})")
                    done(i, result if n == 0 else copy.deepcopy(result))
        finally:
            results.close()  # now, not when the generator is collected: the pool or cluster stops here

    def _unordered(self, task, args):
        """(index, (result, lines)) as each run finishes, on the pool or cluster."""
        if self.kind == "processes":
            yield from _on_processes(self, task, args)
        elif self.kind == "dask":
            yield from _on_dask(self, task, args)
        else:
            raise ValueError(f"executor {self.kind!r}: expected one of {', '.join(EXECUTORS)}")


def _remote(threads: int, task, args):
    """A run in a worker: at `threads` numba threads (numba's count is per thread of a process, so it is set by the
    call), its lines kept to be said by the main process."""
    if threads:
        import numba

        numba.set_num_threads(threads)
    lines: list[str] = []
    try:
        return task(*args, echo=lines.append), lines
    except KeyboardInterrupt:  # stopped by its sweep, its checkpoint written: an error of the task, not the worker's
        raise RuntimeError("the run was stopped by its sweep") from None


def _stop_on_sigterm():
    """A worker process ignores Ctrl-C (the terminal sends it to every process of the group) and takes SIGTERM
    like Ctrl-C, as `spamcv` does: the main process sends it once, and the run writes its state and checkpoint."""
    import signal

    from spam.core.result.driver import sigterm_interrupts

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, sigterm_interrupts)


def _on_processes(ex: Executor, task, args):
    """On a pool of ex.workers spawned processes; a Ctrl-C or SIGTERM of the main process stops the runs (each
    writes its checkpoint) before it goes on up."""
    import multiprocessing
    import signal
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    # spawn, not fork: the main process has numba's thread pool running, which a forked child cannot use
    pool = ProcessPoolExecutor(max_workers=min(ex.workers, len(args)) or 1,
                               mp_context=multiprocessing.get_context("spawn"), initializer=_stop_on_sigterm)
    try:
        pending = {pool.submit(_remote, ex.threads, task, a): i for i, a in enumerate(args)}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                i = pending.pop(future)
                try:
                    yield i, future.result()
                except BrokenProcessPool:
                    raise RuntimeError("a worker process of the sweep died (killed, or out of memory); run the "
                                       "same command again: the finished runs are reused and the stopped ones "
                                       "resume from their checkpoints") from None
    except (KeyboardInterrupt, GeneratorExit):  # Ctrl-C here, or the sweep stopped while its runs go on
        for pid in list(getattr(pool, "_processes", None) or {}):  # the pool's worker processes, by pid
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _on_dask(ex: Executor, task, args):
    """On the cluster at ex.scheduler, else on a LocalCluster of ex.workers processes on this machine (loopback
    only, no dashboard). A worker that dies is replaced and its run given to another worker (Dask's
    allowed-failures), which resumes it from the run's checkpoint through the sweep's store. A Ctrl-C or SIGTERM of
    the main process stops the runs going on, each with its checkpoint (`_stop_dask_runs`), before it goes on up."""
    import logging

    from distributed import Client, LocalCluster, as_completed

    if ex.scheduler:
        cluster, client = None, Client(ex.scheduler)
    else:
        cluster = LocalCluster(n_workers=min(ex.workers, len(args)) or 1, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
    futures = []
    try:
        client.run(_clear_stop)  # a worker of a running cluster may have been stopped by an earlier sweep
        futures = [client.submit(_remote, ex.threads, task, a, pure=False) for a in args]
        index = {f.key: i for i, f in enumerate(futures)}
        for future in as_completed(futures):
            yield index[future.key], future.result()
    except (KeyboardInterrupt, GeneratorExit):
        _stop_dask_runs(client, futures)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def executor_of(kind: str | None, workers: int | None, threads: int, scheduler: str | None) -> Executor:
    """The executor of the options --executor, --workers, --threads and --scheduler, checked: --workers only with
    processes or dask, --scheduler only with dask (and then no --workers: the cluster has its own), and on this
    machine --workers x --threads at most its cores (with --threads 0 each run gets cores // workers threads, at
    most numba's). Oversubscription is an error rather than a warning: it changes no number but makes every run
    slower than the serial sweep would, so it is refused before the first run like every other bad option."""
    kind = kind or "serial"
    if kind not in EXECUTORS:
        raise OptionError(f"option --executor = {kind!r}: expected one of {', '.join(EXECUTORS)}")
    if kind == "serial":
        if workers is not None:
            raise OptionError(f"option --workers = {workers} applies to --executor processes or dask (serial runs "
                              f"one run at a time)")
        if scheduler is not None:
            raise OptionError(f"option --scheduler = {scheduler!r} applies to --executor dask only")
        return Executor()
    if scheduler is not None:
        if kind != "dask":
            raise OptionError(f"option --scheduler = {scheduler!r} applies to --executor dask only, not {kind}")
        if workers is not None:
            raise OptionError(f"option --workers = {workers} does not apply with --scheduler {scheduler!r}: that "
                              f"cluster has its own workers; give one or the other")
    if kind == "dask":
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise OptionError("option --executor dask needs the packages dask and distributed (`make setup` "
                              "installs them)") from None
    if scheduler is not None:
        return Executor(kind, 1, threads, scheduler)
    cores = machine_cores()
    if workers is None:
        workers = max(1, cores // max(threads, 1))
    if threads == 0:
        import numba

        if workers > cores:
            raise OptionError(f"option --workers = {workers} exceeds the {cores} cores of this machine; allowed: "
                              f"--workers 1 to {cores} (each run takes at least one core)")
        threads = max(1, min(cores // workers, int(numba.config.NUMBA_NUM_THREADS)))
    elif workers * threads > cores:
        raise OptionError(f"options --workers {workers} x --threads {threads} = {workers * threads} threads exceed "
                          f"the {cores} cores of this machine; allowed: --workers x --threads <= {cores}")
    return Executor(kind, workers, threads, None)


def _clear_stop():
    """Clear this worker's stop event (`spam.core.result.driver:request_stop`), so that its next runs run."""
    from spam.core.result.driver import STOP

    STOP.clear()


def _stop_dask_runs(client, futures, timeout: float = 120.0) -> None:
    """Stop the sweep's runs on the cluster: `request_stop` in every worker, so each run going on stops before its
    next step with its state and checkpoint (and one that starts after stops at its first), waiting up to
    `timeout` s for them to end."""
    from distributed import wait

    from spam.core.result.driver import request_stop

    client.run(request_stop)
    try:
        wait(futures, timeout=timeout)
    except TimeoutError:  # a run that did not stop in time resumes from its last periodic checkpoint
        pass
