"""Read a scene file, apply `--set key=value` overrides, and validate it against its solver's schema."""

from __future__ import annotations

import copy
import importlib
import tomllib
from dataclasses import dataclass
from pathlib import Path

from spam.core.scene.schema import SceneError, Section, validate

#: solver name -> module that provides SCHEMA, check(scene) and run(scene, out_dir, progress)
SOLVERS = {
    "spam": "spam.solver",
    "md": "spam.md",
    "fd": "continuum.fd.solver",
    "fd1d": "continuum.fd.oned",
    "fe": "continuum.fe.solver",
}


@dataclass(frozen=True)
class Scene:
    """A validated scene: typed sections plus where it came from (file, text, overrides)."""

    solver: str
    values: Section
    path: str
    text: str
    overrides: tuple[str, ...]
    raw: dict

    def __getattr__(self, name):
        return getattr(self.values, name)

    def __contains__(self, name):
        return name in self.values

    @property
    def name(self) -> str:
        return self.values.scene.name

    def provenance(self) -> dict:
        return {"path": self.path, "overrides": list(self.overrides), "scene": self.raw}


def solver_module(name: str):
    """The module implementing solver `name` (imported on first use)."""
    if name not in SOLVERS:
        raise SceneError(f"key 'scene.solver' = {name!r}: expected one of {', '.join(map(repr, SOLVERS))}")
    return importlib.import_module(SOLVERS[name])


def parse_override(text: str) -> tuple[list[str], object]:
    """'a.b.c=value' -> (['a','b','c'], value); value is read as a TOML literal, else kept as a string."""
    if "=" not in text:
        raise SceneError(f"override {text!r}: expected key=value, for example resolution.h=3.0")
    key, value = text.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise SceneError(f"override {text!r}: the key must be a dotted name such as resolution.h")
    try:
        parsed = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        parsed = value.strip()
    return key.split("."), parsed


def apply_overrides(raw: dict, overrides) -> dict:
    """The raw scene with each 'a.b.c=value' applied; a table set to false is removed (an effect switched off),
    an inline table '{}' adds one."""
    out = copy.deepcopy(raw)
    for text in overrides:
        keys, value = parse_override(text)
        table = out
        for part in keys[:-1]:
            nxt = table.setdefault(part, {})
            if not isinstance(nxt, dict):
                raise SceneError(f"override {text!r}: '{part}' is a value, not a table")
            table = nxt
        if value is False and isinstance(table.get(keys[-1]), dict):  # 'effects.xsph=false' removes a table
            del table[keys[-1]]
        else:
            table[keys[-1]] = value
    return out


def load_scene(path, overrides=()) -> Scene:
    """Load, override, validate (schema, then the solver's cross-checks). Raises SceneError before any work."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"scene file {str(path)!r} does not exist")
    text = path.read_text(encoding="utf-8")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"scene file {str(path)!r} is not valid TOML: {exc}") from None
    raw = apply_overrides(raw, overrides)
    solver = raw.get("scene", {}).get("solver") if isinstance(raw.get("scene"), dict) else None
    if solver is None:
        raise SceneError(f"missing key 'scene.solver': one of {', '.join(map(repr, SOLVERS))}")
    module = solver_module(solver)
    values = validate(raw, module.SCHEMA)
    scene = Scene(solver=solver, values=values, path=str(path), text=text, overrides=tuple(overrides), raw=raw)
    module.check(scene)
    return scene
