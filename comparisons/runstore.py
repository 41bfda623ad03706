"""The run store of a comparison: each run in a folder named by the hash of what determines it (its fully resolved
scene, what it starts from besides the scene, the code version), so that a comparison run again reuses the runs
that ended, resumes the stopped ones from their checkpoints and runs only the rest."""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import numpy as np

from comparisons.outputs import link_copy
from spam.core.jsonio import dumps
from spam.core.result import Result, SimulationError, code_version, read_result
from spam.core.result.result import CHECKPOINT, stopped_message

#: statuses of a run that did not end; the others (finished, blown-up, an early stop such as steady) are final
STOPPED = ("running", "interrupted", "killed")


def run_key(scene, start: str = "") -> str:
    """The hash of a run: the scene's validated values (every override and remedy applied, defaults filled), what
    the run starts from besides the scene (`start`, e.g. the grid state it is given) and the code version."""
    text = dumps({"scene": scene.values.raw(), "start": start, "code_version": code_version()}, indent=None)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class RunStore:
    """Runs in `folder`/<run_key>/; a run not there is also looked for in `earlier` (the run stores that stopped
    comparisons left behind) and taken over from there."""

    def __init__(self, folder, earlier=(), echo=print):
        self.folder, self.earlier, self.echo = Path(folder), [Path(p) for p in earlier], echo

    def place(self, scene, start: str = "") -> Path:
        """The run's folder in this store."""
        return self.folder / run_key(scene, start)

    def _found(self, scene, start: str):
        """(folder, status) of the stored run of `scene`: ended or resumable, here first, else earlier; None."""
        key = run_key(scene, start)
        for folder in [self.folder / key] + [e / key for e in self.earlier]:
            if (folder / "result.json").is_file():
                status = read_result(folder)["status"]
                if status not in STOPPED or (folder / CHECKPOINT).is_file():
                    return folder, status
        return None

    def plan(self, scene, start: str = "") -> tuple[str, float]:
        """What running `scene` will take: ('reused', 0), ('resumed from step k of n', remaining fraction) or
        ('new', 1)."""
        found = self._found(scene, start)
        if found is None:
            return "new", 1.0
        folder, status = found
        if status not in STOPPED:
            return "reused", 0.0
        with np.load(folder / CHECKPOINT) as saved:
            step = int(saved["step"])
        steps = read_result(folder)["resolution"]["steps"]
        return f"resumed from step {step} of {steps}", 1.0 - step / steps

    def run(self, scene, module, progress=True, start: str = "", **given) -> Result:
        """The result of `scene` with solver `module` (`module.run(scene, out_dir, progress, **given)`): the stored
        one if it ended (read back by `module.stored` where the module has it), continued from its checkpoint if it
        stopped, else a new run. A stored run that blew up raises its SimulationError again."""
        place, found = self.place(scene, start), self._found(scene, start)
        if found is None:
            shutil.rmtree(place, ignore_errors=True)  # a stopped run without a checkpoint starts over
            return module.run(scene, out_dir=place, progress=progress, **given)
        folder, status = found
        if status in STOPPED:
            own_copy(folder, place)
            self.echo(f"{scene.name}: resuming the stopped run {place.name} of the run store from its checkpoint")
            return module.run(scene, out_dir=place, progress=progress, resume=True, **given)
        if folder != place:  # taken over from an earlier store, in place of a stopped run that cannot resume
            shutil.rmtree(place, ignore_errors=True)
            link_copy(folder, place)
        self.echo(f"{scene.name}: reusing the {status} run {place.name} of the run store")
        if status == "blown-up":
            stored = Result.read(place, scene)
            raise SimulationError(stopped_message(stored.solver, stored.final), stored.final)
        return module.stored(scene, place, **given) if hasattr(module, "stored") else Result.read(place, scene)


def own_copy(source: Path, target: Path):
    """`target` becomes a copy of `source` with files of its own (not hard links), so that continuing the run in
    it leaves every other copy, the earlier comparison's among them, as it was."""
    staged = target.with_name(f".{target.name}.copy")
    shutil.rmtree(staged, ignore_errors=True)
    shutil.copytree(source, staged)
    shutil.rmtree(target, ignore_errors=True)
    staged.rename(target)
