"""Guards before work: a scene whose state would not fit in memory, whose time step is past the scheme's stability
limits, or whose run would take absurdly long is refused at validation, with one line naming what to change."""

from __future__ import annotations

import os

from spam.core.scene.schema import SceneError

#: the memory a run may use (bytes); None: the machine's available memory. Set by `spamcv --max-memory`.
_LIMIT: dict[str, int | None] = {"memory": None}
#: particle-updates per second no run here reaches (ten times the best measured, `spamcv bench --only spam`), so
#: the ETA below is a lower bound
OPTIMISTIC_UPDATES_PER_SECOND = 1e7
#: runs predicted to take longer than this even at that speed are refused
ETA_LIMIT_SECONDS = 7 * 86400.0


def set_memory_limit(limit: int | None) -> None:
    _LIMIT["memory"] = limit


def available_memory() -> int:
    """MemAvailable of /proc/meminfo (bytes), else free physical pages times the page size."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def _size(n: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if n < 1024 or unit == "TB":
            return f"{n:.3g} {unit}"
        n /= 1024


def require_memory(needed: float, what: str) -> None:
    """SceneError when `needed` bytes exceed --max-memory, or without it the machine's available memory."""
    limit = _LIMIT["memory"]
    source = "--max-memory" if limit is not None else "the available memory of this machine"
    limit = available_memory() if limit is None else limit
    if needed > limit:
        raise SceneError(f"{what} needs about {_size(needed)}, more than {source} ({_size(limit)})")


def require_eta(updates: float, what: str, per_second: float = OPTIMISTIC_UPDATES_PER_SECOND) -> None:
    """SceneError when `updates` particle-updates take longer than ETA_LIMIT_SECONDS at `per_second` (by default
    the optimistic speed, so that the estimate is a lower bound)."""
    seconds = updates / per_second
    if seconds > ETA_LIMIT_SECONDS:
        raise SceneError(f"{what}: {updates:.3g} particle-updates would take at least {seconds / 86400:.3g} days "
                         f"(at {per_second:.3g} per second), more than the {ETA_LIMIT_SECONDS / 86400:g} days "
                         f"allowed; check time.dt, time.t_end and the particle number")


def require_stable_dt(dt: float, limits: dict[str, tuple[float, str]], unchecked: bool) -> None:
    """SceneError naming time.dt when it exceeds the smallest of `limits` (name -> (limit, formula)), unless the
    scene opts out (time.unchecked_dt)."""
    if unchecked or not limits:
        return
    name, (limit, formula) = min(limits.items(), key=lambda kv: kv[1][0])
    if dt > limit:
        raise SceneError(f"key 'time.dt' = {dt!r}: exceeds the {name} stability limit {limit:.4g} ({formula}); "
                         f"lower it, or set time.unchecked_dt = true to run anyway")
