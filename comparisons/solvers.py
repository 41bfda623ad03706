"""The solver registry of the command-line layer: the names a scene's `scene.solver` may take, and their modules.

Each module provides SCHEMA, check(scene) and run(scene, out_dir, progress), and may provide table(result). The
core loader (`spam.core.scene`) knows no solver; `load_scene` here reads the name and hands the module in.
"""

from __future__ import annotations

import importlib

from spam.core.scene import SceneError, read_scene

#: solver name -> module that provides SCHEMA, check(scene) and run(scene, out_dir, progress)
SOLVERS = {
    "spam": "spam.solver",
    "md": "spam.md",
    "fd": "continuum.fd.solver",
    "fd1d": "continuum.fd.oned",
    "fe": "continuum.fe.solver",
}


def solver_module(name: str):
    """The module implementing solver `name` (imported on first use)."""
    if name not in SOLVERS:
        raise SceneError(f"key 'scene.solver' = {name!r}: expected one of {', '.join(map(repr, SOLVERS))}")
    return importlib.import_module(SOLVERS[name])


def load_scene(source, overrides=()):
    """A scene (path, name in data/scenes/ or dict, with overrides) validated by the solver it names."""
    draft = read_scene(source, overrides)
    return draft.validate(solver_module(draft.solver))
