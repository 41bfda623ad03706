"""Read a scene (a file, a name in data/scenes/ or a dict), apply overrides, validate it against its solver's schema.

The loader knows no solver: the caller hands in the module that provides SCHEMA and check(scene). The registry from
solver names to modules belongs to the command-line layer (`comparisons.solvers`).
"""

from __future__ import annotations

import copy
import json
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from spam.core.paths import SCENES
from spam.core.scene.schema import SceneError, Section, validate


@dataclass(frozen=True)
class Scene:
    """A validated scene: typed sections plus where it came from (file, text, overrides) and its solver module."""

    solver: str
    values: Section
    path: str
    text: str
    overrides: tuple[str, ...]
    raw: dict
    module: object = field(repr=False, compare=False)

    def __getattr__(self, name):
        return getattr(self.values, name)

    def __contains__(self, name):
        return name in self.values

    @property
    def name(self) -> str:
        return self.values.scene.name

    def provenance(self) -> dict:
        return {"path": self.path, "overrides": list(self.overrides), "scene": self.raw}

    def replace(self, changes: Mapping | None = None, /, **more) -> Scene:
        """A new validated scene with dotted keys set to typed values: `scene.replace({"time.t_end": 2.0})` or
        `scene.replace(**{"time.t_end": 2.0})`; False removes a table (an effect switched off), {} adds one."""
        changes = {**(changes or {}), **more}
        return Draft(apply_overrides(self.raw, changes), self.path, self.text,
                     self.overrides + _recorded(changes)).validate(self.module)


@dataclass(frozen=True)
class Draft:
    """A scene read and overridden but not yet validated: the raw tables and where they came from."""

    raw: dict
    path: str
    text: str
    overrides: tuple[str, ...]

    @property
    def solver(self) -> str:
        """The solver the scene names (`scene.solver`)."""
        meta = self.raw.get("scene")
        if not isinstance(meta, dict) or "solver" not in meta:
            raise SceneError(f"missing key 'scene.solver' in {self.path}")
        return meta["solver"]

    def validate(self, module) -> Scene:
        """Validate against `module.SCHEMA`, then the module's cross-key checks. Raises SceneError before any work."""
        values = validate(self.raw, module.SCHEMA)
        scene = Scene(self.solver, values, self.path, self.text, self.overrides, self.raw, module)
        module.check(scene)
        return scene


def parse_override(text: str) -> tuple[list[str], object]:
    """'a.b.c=value' -> (['a','b','c'], value); value is read as a TOML literal, else kept as a string."""
    if "=" not in text:
        raise SceneError(f"override {text!r}: expected key=value, for example resolution.h=3.0")
    key, value = text.split("=", 1)
    try:
        parsed = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        parsed = value.strip()
    return _dotted(key.strip(), text), parsed


def _dotted(key: str, text: str) -> list[str]:
    if not key or any(not part for part in key.split(".")):
        raise SceneError(f"override {text!r}: the key must be a dotted name such as resolution.h")
    return key.split(".")


def apply_overrides(raw: dict, overrides) -> dict:
    """The raw scene with each override applied: 'a.b.c=value' strings (values read as TOML) or a mapping of dotted
    keys to typed values. A table set to false is removed (an effect switched off), an inline table '{}' adds one."""
    if isinstance(overrides, Mapping):
        pairs = [(_dotted(key, f"{key}={value!r}"), value) for key, value in overrides.items()]
    else:
        pairs = [parse_override(text) for text in overrides]
    out = copy.deepcopy(raw)
    for keys, value in pairs:
        table = out
        for part in keys[:-1]:
            nxt = table.setdefault(part, {})
            if not isinstance(nxt, dict):
                raise SceneError(f"override {'.'.join(keys)!r}: '{part}' is a value, not a table")
            table = nxt
        if value is False and isinstance(table.get(keys[-1]), dict):  # 'effects.xsph=false' removes a table
            del table[keys[-1]]
        else:
            table[keys[-1]] = copy.deepcopy(value)
    return out


def scene_file(source) -> Path:
    """The file of a scene given as a path or as a bare name in data/scenes/ ('book-5.9-periodic-shear-flow')."""
    path = Path(source)
    if path.is_file():
        return path
    named = SCENES / (path.name if path.name.endswith(".toml") else f"{path.name}.toml")
    if path.parent == Path(".") and named.is_file():
        return named
    raise SceneError(f"scene file {str(source)!r} does not exist (nor a scene of that name in data/scenes/)")


def read_scene(source, overrides=()) -> Draft:
    """Read a scene file, a scene name or a dict of tables, and apply the overrides."""
    if isinstance(source, Mapping):
        return Draft(apply_overrides(dict(source), overrides), "<dict>", "", _recorded(overrides))
    path = scene_file(source)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(f"scene file {str(path)!r} is not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"scene file {str(path)!r} is not valid TOML: {exc}") from None
    return Draft(apply_overrides(raw, overrides), str(path), text, _recorded(overrides))


def _recorded(overrides) -> tuple[str, ...]:
    if isinstance(overrides, Mapping):
        return tuple(f"{key}={json.dumps(value)}" for key, value in overrides.items())
    return tuple(overrides)


def load_scene(source, overrides=(), *, solver) -> Scene:
    """Read `source` (path, name in data/scenes/ or dict), apply `overrides` ('key=value' strings or a mapping of
    dotted keys to values) and validate against `solver`, the module with SCHEMA and check(scene)."""
    return read_scene(source, overrides).validate(solver)
