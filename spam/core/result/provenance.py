"""What produced a result: code version, thread count, machine, time."""

from __future__ import annotations

import datetime
import os
import platform
import subprocess
from functools import lru_cache
from importlib import metadata

from spam.core.paths import REPO


@lru_cache(maxsize=1)
def code_version() -> str:
    """`git describe --always --dirty` of the checkout, else the installed distribution's version."""
    try:
        out = subprocess.run(
            ["git", "-C", str(REPO), "describe", "--always", "--dirty"],
            capture_output=True, text=True, timeout=10, check=True,
        )
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        try:
            return metadata.version("spamcv")
        except metadata.PackageNotFoundError:
            return "unknown"


def threads() -> int:
    import numba

    return int(numba.get_num_threads())


def provenance(scene=None, **extra) -> dict:
    """Provenance block for result.json and every CSV/JSON row."""
    info = {
        "code_version": code_version(),
        "threads": threads(),
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "started": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    if scene is not None:
        info["scene"] = scene.provenance()
    info.update(extra)
    return info
