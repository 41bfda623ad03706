"""Declarative scene schemas: every key has a type, a default, a check and a one-line doc.

A schema is a nested dict whose leaves are `Key`s. `validate` walks a raw TOML table against it and
returns a `Section` tree (attribute access, typed values) or raises `SceneError` naming the key, the bad
value and what is allowed. Parsing and validation happen here, once; solvers never see raw dicts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

REQUIRED = object()


class SceneError(ValueError):
    """A scene value that is not allowed: the message names the key, the value and what is allowed."""


@dataclass(frozen=True)
class Key:
    """One scene key: its type, default, allowed values or check, and what it means."""

    type: type | tuple = float
    default: Any = REQUIRED
    doc: str = ""
    choices: tuple | None = None
    check: Callable[[Any], str | None] | None = None
    length: int | None = None  # for lists: required length (None = any)
    item: type | None = None  # for lists: item type

    def describe(self) -> str:
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        name = _type_name(self.type)
        if self.type is list:
            name = f"a list of {self.length or 'any number of'} {_type_name(self.item or float)} values"
        return name


@dataclass(frozen=True)
class Table:
    """A sub-table whose keys are free names, each validated against the same schema (for example effects)."""

    schemas: dict[str, dict] = field(default_factory=dict)  # name -> schema of that entry
    doc: str = ""


def _type_name(t) -> str:
    if isinstance(t, tuple):
        return " or ".join(_type_name(x) for x in t)
    return {float: "a number", int: "an integer", str: "a string", bool: "true or false", list: "a list"}.get(
        t, getattr(t, "__name__", str(t))
    )


# ---- reusable checks -------------------------------------------------------------------------------

def positive(v) -> str | None:
    return None if _all(v, lambda x: x > 0) else "a value > 0"


def non_negative(v) -> str | None:
    return None if _all(v, lambda x: x >= 0) else "a value >= 0"


def in_range(lo: float, hi: float) -> Callable[[Any], str | None]:
    def check(v):
        return None if _all(v, lambda x: lo <= x <= hi) else f"a value in [{lo}, {hi}]"

    return check


def _all(v, pred) -> bool:
    values = v if isinstance(v, list) else [v]
    return all(isinstance(x, (int, float)) and math.isfinite(x) and pred(x) for x in values)


def scene_meta(*solvers: str) -> dict:
    """The [scene] table every scene starts with: name, solver, book section, description."""
    return {
        "name": Key(str, doc="scene name"),
        "solver": Key(str, doc="solver that runs this scene", choices=tuple(solvers)),
        "book_section": Key(str, "", "book section the scene reproduces"),
        "description": Key(str, "", "one-line description"),
    }


def checkpoint_minutes() -> Key:
    """The `output.checkpoint_minutes` key of every solver that writes checkpoints (SPAM, MD, the grid, the finite
    elements): how often in wall time, besides the checkpoint every stop writes."""
    return Key(float, 10.0, "full checkpoint (checkpoint.npz, to resume from with `spamcv run --resume`) at least "
                            "this often in wall time; Ctrl-C and SIGTERM write one too", check=positive)


# ---- validated values ----------------------------------------------------------------------------------

class Section:
    """A validated scene table: attribute access to typed values, `in` for presence, `raw()` back to dicts."""

    def __init__(self, path: str, values: dict):
        object.__setattr__(self, "_path", path)
        object.__setattr__(self, "_values", values)

    def __getattr__(self, name):
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"scene has no key '{_join(self._path, name)}'") from None

    def __setattr__(self, name, value):
        raise AttributeError("scene sections are read-only")

    def __contains__(self, name) -> bool:
        return name in self._values

    def __getitem__(self, name):
        return self._values[name]

    def keys(self):
        return self._values.keys()

    def items(self):
        return self._values.items()

    def get(self, name, default=None):
        return self._values.get(name, default)

    def raw(self) -> dict:
        return {k: (v.raw() if isinstance(v, Section) else v) for k, v in self._values.items()}

    def __repr__(self) -> str:
        return f"Section({self._path or '<scene>'}: {self.raw()!r})"


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def validate(raw: dict, schema: dict, path: str = "") -> Section:
    """Check `raw` against `schema`, fill defaults, and return a read-only `Section` tree."""
    if not isinstance(raw, dict):
        raise SceneError(f"key '{path}' = {raw!r}: expected a table")
    unknown = sorted(set(raw) - set(schema))
    if unknown:
        allowed = ", ".join(sorted(schema)) or "(none)"
        raise SceneError(f"unknown key '{_join(path, unknown[0])}'; allowed here: {allowed}")
    out = {}
    for name, spec in schema.items():
        key = _join(path, name)
        if isinstance(spec, dict):
            out[name] = validate(raw.get(name, {}), spec, key)
        elif isinstance(spec, Table):
            entries = raw.get(name, {})
            if not isinstance(entries, dict):
                raise SceneError(f"key '{key}' = {entries!r}: expected a table of entries")
            bad = sorted(set(entries) - set(spec.schemas))
            if bad:
                raise SceneError(
                    f"unknown entry '{_join(key, bad[0])}'; allowed: {', '.join(sorted(spec.schemas))}"
                )
            out[name] = Section(
                key, {e: validate(entries[e] or {}, spec.schemas[e], _join(key, e)) for e in entries}
            )
        elif name in raw:
            out[name] = _check_value(key, raw[name], spec)
        elif spec.default is REQUIRED:
            raise SceneError(f"missing key '{key}': {spec.doc or spec.describe()} ({spec.describe()})")
        else:
            out[name] = spec.default
    return Section(path, out)


def _check_value(key: str, value, spec: Key):
    expected = spec.type if isinstance(spec.type, tuple) else (spec.type,)
    if float in expected and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    ok = isinstance(value, expected) and not (isinstance(value, bool) and bool not in expected)
    if not ok:
        raise SceneError(f"key '{key}' = {value!r} ({type(value).__name__}): expected {spec.describe()}")
    if isinstance(value, list):
        if spec.length is not None and len(value) != spec.length:
            raise SceneError(f"key '{key}' = {value!r}: expected {spec.describe()}")
        if spec.item is not None:
            items = []
            for x in value:
                if spec.item is float and isinstance(x, int) and not isinstance(x, bool):
                    x = float(x)
                if not isinstance(x, spec.item) or isinstance(x, bool):
                    raise SceneError(f"key '{key}' = {value!r}: expected {spec.describe()}")
                items.append(x)
            value = items
    if isinstance(value, float) and not math.isfinite(value):
        raise SceneError(f"key '{key}' = {value!r}: expected a finite number")
    if spec.choices is not None and value not in spec.choices:
        raise SceneError(f"key '{key}' = {value!r}: expected {spec.describe()}")
    if spec.check is not None:
        wanted = spec.check(value)
        if wanted:
            raise SceneError(f"key '{key}' = {value!r}: expected {wanted}")
    return value


def document(schema: dict, path: str = "") -> list[str]:
    """One line per key: name, type, default, meaning (for `spamcv scene --keys`)."""
    lines = []
    for name, spec in schema.items():
        key = _join(path, name)
        if isinstance(spec, dict):
            lines += document(spec, key)
        elif isinstance(spec, Table):
            for entry, sub in spec.schemas.items():
                lines += document(sub, _join(key, entry))
        else:
            default = "required" if spec.default is REQUIRED else f"default {spec.default!r}"
            lines.append(f"{key}: {spec.describe()}, {default}. {spec.doc}")
    return lines
