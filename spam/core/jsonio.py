"""The one JSON writer of every result, summary and comparison: strict JSON (NaN and infinities as null), numpy
values as plain numbers, written atomically (a temporary file beside the target, then a rename)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np


def plain(x):
    """`x` with numpy values as Python ones and non-finite floats as None."""
    if type(x) is float:  # the bulk of every time series: checked first
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, Path):
        return str(x)
    return x


def dumps(obj, indent: int | None = 1) -> str:
    """Strict JSON text of `obj` (no bare NaN)."""
    return json.dumps(plain(obj), indent=indent, allow_nan=False)


def write_json(path, obj) -> Path:
    """Write `obj` to `path` as strict JSON, atomically; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(dumps(obj), encoding="utf-8")
    tmp.replace(path)
    return path


def nan_for_null(rows: list[dict]) -> list[dict]:
    """Table rows read back from JSON, with the nulls of non-finite numbers as NaN again."""
    return [{k: float("nan") if v is None else v for k, v in row.items()} for row in rows]
