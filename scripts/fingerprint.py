"""Fingerprints of every bundled SPAM scene's state after a few steps (and of the Rayleigh-Benard scenes under
every named remedy), to check that a refactor changed no result: run it at two commits and compare the output.

    python scripts/fingerprint.py > before.json   # at one commit
    python scripts/fingerprint.py > after.json    # at another; `diff before.json after.json` is empty if every
                                                   # state and field is bit-identical
"""

from __future__ import annotations

import hashlib
import json
import sys
import warnings

import numpy as np

from comparisons.solvers import load_scene
from spam import solver
from spam.core.paths import SCENES
from spam.core.scene.schema import SceneError
from spam.remedies import REMEDIES, remedy_overrides

STEPS = ["time.steps=3", "time.t_end=0.0", "output.every=1", "time.unchecked_dt=true"]


def digest(array: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()[:16]


def fingerprints() -> dict:
    out = {}
    for path in sorted(SCENES.glob("*.toml")):
        base = load_scene(path)
        if base.scene.solver != "spam":
            continue
        remedies = ["book"] + ([r for r in REMEDIES if r != "book"] if "rayleigh-benard-spam" in path.name else [])
        for remedy in remedies:
            try:
                scene = load_scene(path, STEPS + remedy_overrides(remedy, base.effects.keys()))
            except SceneError as exc:  # a scheme the scene refuses (a glass start with fixed wall particles)
                out[f"{path.stem}:{remedy}"] = {"refused": str(exc)}
                continue
            run = solver.run(scene, progress=False)
            fields = run.rates.evaluate(run.state, 0.3, with_energies=True)
            out[f"{path.stem}:{remedy}"] = {"state": digest(run.state), **{
                key: digest(value) for key, value in sorted(fields.items())
                if isinstance(value, np.ndarray) and value.size}}
    return out


if __name__ == "__main__":
    warnings.filterwarnings("ignore")
    json.dump(fingerprints(), sys.stdout, indent=1, sort_keys=True)
    print()
