"""Small in-memory scenes for tests: a dict in, a validated Scene out (through the same loader as files)."""

import tempfile
from pathlib import Path

from comparisons.solvers import load_scene


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)


def to_toml(d: dict, prefix: str = "") -> str:
    lines, tables = [], []
    for k, v in d.items():
        if isinstance(v, dict):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {_toml_value(v)}")
    out = ""
    if prefix and (lines or not tables):
        out += f"[{prefix}]\n"
    out += "".join(line + "\n" for line in lines)
    for k, v in tables:
        out += to_toml(v, f"{prefix}.{k}" if prefix else k)
    return out


def scene_from(d: dict, overrides=()):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.toml"
        path.write_text(to_toml(d))
        return load_scene(path, overrides)


def fluid(n=10, L=None, eos="ideal_gas", h=3.0, dt=0.02, steps=100, effects=None, boundaries=None, **initial):
    """A periodic n x n lattice fluid, slightly disordered, with random velocities."""
    L = float(L or n)
    return {
        "scene": {"name": "test-fluid", "solver": "spam"},
        "domain": {"dimension": 2, "lower": [0.0, 0.0], "upper": [L, L]},
        "boundaries": boundaries or {"x": "periodic", "y": "periodic"},
        "material": {"eos": eos},
        "initial": {"lattice": "square", "counts": [n, n], "spacing": L / n, "displacement": 0.1,
                    "velocity": "random", "velocity_amplitude": 0.3, "e": 1.0, "seed": 5, **initial},
        "resolution": {"kernel": "lucy", "h": h},
        "time": {"dt": dt, "steps": steps},
        "output": {"every": max(steps // 10, 1)},
        "effects": effects if effects is not None else {"pressure": {}},
    }
