"""The grid reference: the 2.12 finite-difference solver on the book's 100 x 50 box run to its steady state, at a
resolution whose own error is known from its convergence study (data/reference/book-5.10-fd-converged.json),
cached by code version."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from comparisons.rayleigh_benard.scaling import M0, SCENES
from spam.core.result.provenance import REPO, code_version

#: the grid's convergence study, stored (not run by a comparison)
STUDY = Path("data") / "reference" / "book-5.10-fd-converged.json"


@dataclass
class GridReference:
    """The steady finite-difference solution on the book's box: nodes, fields, history, cost."""

    sides: str
    nx: int
    ny: int
    model: object
    state: np.ndarray
    time: np.ndarray
    kinetic: np.ndarray
    final: dict
    wall_seconds: float
    converged: dict = field(default_factory=dict)
    changes: dict = field(default_factory=dict)  # scene keys changed from the book's grid scene (diagnose only)

    def nodes(self):
        return self.model.grid.node_coordinates()

    def fields(self):
        """(vx, vy, T) at the nodes."""
        rho, vx, vy, e, _ = self.model.split(self.state)
        return vx, vy, e

    def on_grid(self, points) -> dict:
        """The grid's bilinear {velocity_x, velocity_y, temperature} at points (book units) [used to start
        particles from the grid state]."""
        from continuum.fd.solver import node_sampler

        return node_sampler(self.model, self.state)(points)

    @property
    def ke_per_mass(self) -> float:
        return self.final["kinetic_energy"] / self.final["mass"]

    @property
    def ke_book(self) -> float:
        """The steady kinetic energy in book units."""
        return self.ke_per_mass * M0

    @property
    def ke_history_book(self) -> np.ndarray:
        """The kinetic-energy history in book units."""
        return self.kinetic / self.final["mass"] * M0

    @property
    def ke_limit(self) -> float:
        """The Richardson limit of the grid's kinetic energy (book units) from its convergence study, NaN if
        none is recorded."""
        return self.converged.get("kinetic_energy", {}).get("extrapolated", float("nan"))


def converged_reference(sides: str) -> dict:
    """The convergence study's entry for the 5.10 grid (per-level rows and Richardson limits), if recorded."""
    path = REPO / STUDY
    if not path.is_file():
        return {}
    return json.loads(path.read_text())["cases"].get(f"5.10-{sides}", {})


def cache_file(cache: Path, sides: str, nx: int, ny: int, changes: dict | None = None) -> Path:
    """Where the grid reference of this code version (and these scene `changes`) is cached."""
    tag = f"-{hashlib.sha1(json.dumps(changes, sort_keys=True).encode()).hexdigest()[:12]}" if changes else ""
    return Path(cache) / f"grid-{sides}{tag}-{nx}x{ny}-{code_version()}.npz"


def write_cache(grid: GridReference, cache: Path):
    """Keep `grid` in the cache folder, for the next comparison of the same code."""
    stored = cache_file(cache, grid.sides, grid.nx, grid.ny, grid.changes)
    stored.parent.mkdir(parents=True, exist_ok=True)
    np.savez(stored, state=grid.state, time=grid.time, kinetic=grid.kinetic, final=json.dumps(grid.final),
             wall_seconds=grid.wall_seconds)


def grid_reference(sides: str = "rigid", nx: int = 100, cache: Path | None = None, progress: bool = True,
                   changes: dict | None = None):
    """Run (or load from `cache`) the grid solver from the book's initial rolls to its steady state; `changes`
    ({dotted scene key: value}) alter the book's grid scene, for the sensitivity study of `comparisons.diagnose`."""
    from continuum.fd import solver
    from comparisons.solvers import load_scene

    ny = nx // 2
    changes = dict(changes or {})
    scene = load_scene(SCENES / f"book-5.10-grid-{sides}.toml", {"resolution.nx": nx, "resolution.ny": ny, **changes})
    model, _, _ = solver.build(scene)
    stored = None if cache is None else cache_file(cache, sides, nx, ny, changes)
    if stored is not None and stored.is_file():
        data = np.load(stored, allow_pickle=False)
        final = json.loads(str(data["final"]))
        return GridReference(sides, nx, ny, model, data["state"], data["time"], data["kinetic"], final,
                             float(data["wall_seconds"]), converged_reference(sides), changes)
    result = solver.run(scene, out_dir=None, progress=progress)
    final = {k: float(v) for k, v in result.final.items() if isinstance(v, (int, float, bool))}
    final["mass"] = float(result.series["mass"][-1])
    ref = GridReference(sides, nx, ny, model, result.state, *result.curve("kinetic_energy"), final,
                        result.wall_seconds, converged_reference(sides), changes)
    if cache is not None:
        write_cache(ref, cache)
    return ref
