"""What produced a result: code version, command line, library versions, thread count, machine, process, time."""

from __future__ import annotations

import datetime
import hashlib
import os
import platform
import subprocess
import sys
from functools import lru_cache
from importlib import metadata

from spam.core.paths import REPO


def _git(*args) -> bytes:
    return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, timeout=30, check=True).stdout


@lru_cache(maxsize=1)
def code_version() -> str:
    """`git describe --always --dirty` of the checkout, else the installed distribution's version. A dirty
    checkout's version ends in a hash of its uncommitted changes (tracked and untracked files), so two different
    sets of edits never share a version, nor the run store's keys and caches that carry it."""
    try:
        version = _git("describe", "--always", "--dirty").decode().strip()
        if version.endswith("-dirty"):
            digest = hashlib.sha1(_git("diff", "HEAD", "--binary"))
            for name in sorted(_git("ls-files", "--others", "--exclude-standard", "-z").split(b"\0")):
                if name and (REPO / name.decode()).is_file():
                    digest.update(name + b"\0" + (REPO / name.decode()).read_bytes())
            version += f"-{digest.hexdigest()[:12]}"
        return version
    except (OSError, subprocess.SubprocessError):
        try:
            return metadata.version("spamcv")
        except metadata.PackageNotFoundError:
            return "unknown"


#: the command line of this process, as the command-line tool was given it (`record_command`); else sys.argv
_COMMAND: list[str] = []


def record_command(argv) -> None:
    """Remember the command line the tool was started with (its own argv, which tests pass without sys.argv)."""
    _COMMAND[:] = ["spamcv", *argv]


@lru_cache(maxsize=1)
def library_versions() -> dict:
    """Versions of the numerical libraries a result depends on."""
    out = {}
    for name in ("numpy", "numba", "scipy"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def threads() -> int:
    import numba

    return int(numba.get_num_threads())


def provenance(scene=None, **extra) -> dict:
    """Provenance block for result.json and every CSV/JSON row."""
    info = {
        "code_version": code_version(),
        "command": list(_COMMAND or sys.argv),
        "libraries": library_versions(),
        "threads": threads(),
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "host": platform.node(),
        "pid": os.getpid(),
        "started": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    if scene is not None:
        info["scene"] = scene.provenance()
    info.update(extra)
    return info
