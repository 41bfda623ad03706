"""Command-line options checked before any computation: each bad value stops with one line naming the option, the
value and what is allowed (exit code 2), through argparse types or `OptionError`."""

from __future__ import annotations

import argparse
import os
import re
import tempfile
from pathlib import Path

#: exit codes of spamcv, in --help and in main()
EXIT_CODES = {0: "finished", 2: "invalid input (an option or a scene key)", 3: "a run blew up (its last good state "
              "is kept)", 130: "interrupted (Ctrl-C or SIGTERM; the state so far is written)"}


class OptionError(ValueError):
    """An option value that is not allowed: the message names the option, the value and what is allowed."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: `spamcv compare: argument --N: -5: expected an integer > 0`, exit code 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: {message}\n")


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected an integer > 0") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text}: expected an integer > 0")
    return value


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number > 0") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text}: expected a finite number > 0")
    return value


def _cores() -> int:
    """The threads numba may use in this process (NUMBA_NUM_THREADS, by default the machine's cores)."""
    import numba

    return int(numba.config.NUMBA_NUM_THREADS)


def threads(text: str) -> int:
    """--threads of a run: 0 (all the cores numba may use) up to that number."""
    value = int(text) if re.fullmatch(r"[+-]?\d+", text.strip()) else None
    cores = _cores()
    if value is None or not 0 <= value <= cores:
        allowed = "0 (all) or 1" + (f" to {cores}" if cores > 1 else "")
        raise argparse.ArgumentTypeError(f"{text}: expected {allowed}, the cores numba may use here")
    return value


def bench_threads(text: str) -> int:
    """--threads of the benchmarks: 1 up to the machine's cores."""
    value = int(text) if re.fullmatch(r"[+-]?\d+", text.strip()) else None
    cores = os.cpu_count() or 1
    if value is None or not 1 <= value <= cores:
        raise argparse.ArgumentTypeError(f"{text}: expected 1 to {cores}, the cores of this machine")
    return value


def memory_size(text: str) -> int:
    """--max-memory: bytes, or a number with K, M, G or T (powers of 1024)."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d*)?)\s*([KMGT]?)B?\s*", text, re.IGNORECASE)
    if not m or float(m.group(1)) <= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a size > 0 such as 4G, 500M or 1000000")
    return int(float(m.group(1)) * 1024 ** " KMGT".index(m.group(2).upper() or " "))


def _writable(folder: Path) -> bool:
    """Whether a file can be made in `folder` (tried, since os.access says yes to root on read-only file systems)."""
    try:
        fd, name = tempfile.mkstemp(dir=folder, prefix=".spamcv-probe-")
    except OSError:
        return False
    os.close(fd)
    os.unlink(name)
    return True


def _existing_parent(path: Path) -> Path:
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    return parent


def writable_place(option: str, path: Path) -> None:
    """`path` can be made: it is not below a file, and its nearest existing folder takes new files."""
    parent = _existing_parent(path)
    if not parent.is_dir():
        raise OptionError(f"option {option} = {str(path)!r}: {str(parent)!r} is a file, not a folder")
    if not _writable(parent):
        raise OptionError(f"option {option} = {str(path)!r}: cannot write in {str(parent)!r} (read-only)")


def output_folder(path, overwrite: bool, option: str = "--out") -> Path:
    """An output folder that may be written: not a file, in a writable place, and either new, empty or allowed to
    be replaced (`--overwrite`)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OptionError(f"option {option} = {str(path)!r}: is a file; expected a folder")
    writable_place(option, path)
    if path.is_dir() and any(path.iterdir()) and not overwrite:
        raise OptionError(f"option {option} = {str(path)!r}: holds an earlier result; give --overwrite to replace "
                          f"it, or another folder")
    return path


def json_file(path) -> Path | None:
    """--json: a file path (not a folder) in a writable place."""
    if path is None:
        return None
    path = Path(path)
    if path.is_dir() or str(path).endswith(os.sep):
        raise OptionError(f"option --json = {str(path)!r}: is a folder; expected a file name such as rows.json")
    writable_place("--json", path)
    return path


def not_applicable(args, problem: str, applies: dict[str, tuple[str, ...]]) -> None:
    """Options given (not None) that `problem` does not use are errors: `applies` maps an option (--T-floor, its
    dest T_floor) to the problems that use it."""
    for flag, problems in applies.items():
        if getattr(args, flag.lstrip("-").replace("-", "_"), None) is not None and problem not in problems:
            raise OptionError(f"option {flag} does not apply to {problem}; it applies to {', '.join(problems)}")
