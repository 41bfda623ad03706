"""Small in-memory scenes for tests, as dicts for `load_scene` (validated by the same loader as files)."""


def fluid(n=10, L=None, eos="ideal_gas", h=3.0, dt=0.02, steps=100, effects=None, boundaries=None, resolution=None,
          **initial):
    """A periodic n x n lattice fluid, slightly disordered, with random velocities (`resolution` keys beside
    Lucy's kernel and h)."""
    L = float(L or n)
    return {
        "scene": {"name": "test-fluid", "solver": "spam"},
        "domain": {"dimension": 2, "lower": [0.0, 0.0], "upper": [L, L]},
        "boundaries": boundaries or {"x": "periodic", "y": "periodic"},
        "material": {"eos": eos},
        "initial": {"lattice": "square", "counts": [n, n], "spacing": L / n, "displacement": 0.1,
                    "velocity": "random", "velocity_amplitude": 0.3, "e": 1.0, "seed": 5, **initial},
        "resolution": {"kernel": "lucy", "h": h, **(resolution or {})},
        "time": {"dt": dt, "steps": steps},
        "output": {"every": max(steps // 10, 1)},
        "effects": effects if effects is not None else {"pressure": {}},
    }
