"""Atomic output folders: a run or a comparison writes into a temporary folder beside `--out` and the folder takes
its place only when the work is done, so a failed run never touches an earlier result and no stale file of an
earlier run survives beside a new one."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path


def _link(source, target):
    """A hard link where the file system allows one, else a copy."""
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)


def link_copy(source, target):
    """The folder `source` copied to `target` as hard links (copies where the file system allows none): cheap, for
    files that are only read from then on."""
    shutil.copytree(source, target, copy_function=_link)


def _holds_files(path: Path) -> bool:
    return path.is_dir() and any(path.iterdir())


class Staged:
    """`with Staged(out) as tmp:` work in `tmp`, a new folder beside `out`. On success `tmp` replaces `out` (the
    earlier files removed). On failure (an exception, Ctrl-C) the work so far goes to `out` if it held nothing, else
    to `out.failed`, and the earlier result stays as it was. Sub-folders named in `keep` (caches keyed by code
    version, run stores) are carried over from `out` into `tmp` by hard links, without touching `out`."""

    def __init__(self, out, keep: tuple[str, ...] = (), tmp: Path | None = None):
        self.out = Path(out)
        self.keep = keep
        self.resumed = tmp is not None  # the partial folder of a killed run, continued
        self.tmp = Path(tmp) if self.resumed else self.out.with_name(f".{self.out.name}.partial-{os.getpid()}")

    def __enter__(self) -> Path:
        if self.resumed:
            return self.tmp
        shutil.rmtree(self.tmp, ignore_errors=True)
        self.tmp.mkdir(parents=True)
        for name in self.keep:
            if (self.out / name).is_dir():
                link_copy(self.out / name, self.tmp / name)
        return self.tmp

    def __exit__(self, kind, exc, tb):
        if kind is not None and self.resumed:  # stopped again: the partial folder stays, to be resumed again
            return False
        if kind is None or not _holds_files(self.out):
            self._replace(self.out)
        else:
            failed = self.out.with_name(self.out.name + ".failed")
            self._replace(failed)
            print(f"spamcv: the earlier result in {self.out} is kept; this run's files are in {failed}",
                  file=sys.stderr)
        return False

    def left_over(self, name: str) -> list[Path]:
        """The `name` sub-folders that stopped work into `out` left beside it: in `out.failed`, and in the partial
        folders of processes that are gone (killed)."""
        from spam.core.result.result import alive

        partial = f".{self.out.name}.partial-"
        places = [self.out.with_name(self.out.name + ".failed")]
        for folder in self.out.parent.glob(partial + "*"):
            pid = folder.name[len(partial):]
            if folder != self.tmp and pid.isdigit() and not alive(int(pid)):
                places.append(folder)
        return [p / name for p in places if (p / name).is_dir()]

    def _replace(self, target: Path):
        """Move the staged folder onto `target`, removing what was there."""
        old = target.with_name(f".{target.name}.old-{os.getpid()}")
        if target.exists():
            target.rename(old)
        self.tmp.rename(target)
        shutil.rmtree(old, ignore_errors=True)


def resumable(out) -> Path:
    """The folder a run given `--out out` can be resumed from: `out` itself when it holds a checkpoint (an
    interrupted run moved into place), else the newest partial folder beside it whose process is gone."""
    from spam.core.result.result import CHECKPOINT, read_result

    out = Path(out)
    candidates = [out] if (out / CHECKPOINT).is_file() else []
    candidates += sorted(out.parent.glob(f".{out.name}.partial-*"), key=lambda p: p.stat().st_mtime, reverse=True)
    for folder in candidates:
        if (folder / CHECKPOINT).is_file() and (folder / "result.json").is_file() \
                and read_result(folder)["status"] not in ("running", "finished"):
            return folder
    raise FileNotFoundError(f"no checkpoint of a stopped run in {str(out)!r} or beside it (a run writes one every "
                            f"output.checkpoint_every steps or output.checkpoint_minutes)")
