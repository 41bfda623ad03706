"""The typed model a SPAM run is built from: the scene's physics turned into plain values once."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from spam import eos
from spam.boundaries import AXES, Boundaries, Wall
from spam.effects import Setup, active_effects
from spam.kernels import KERNELS, normalisation


@dataclass
class Model:
    """Everything the right-hand side needs, as plain values (no scene dicts below this line): the particles'
    weight function, masses, equation of state and boundaries, and the units of the listed effects."""

    dim: int
    kernel: int
    h: float
    norm: float
    mass: np.ndarray
    eos_kind: int
    eos_params: np.ndarray
    boundaries: Boundaries
    continuity: bool = False
    density_weight: tuple = ()  # (kernel, norm) of the density sum (resolution.density_kernel)
    transport_weight: tuple = (-1, 0.0)  # (kernel, norm) of the pair transport, kernel -1: the pressure's
    normalised: bool = False  # the Shepard-normalised density sum (resolution.density = "normalised")
    effects: tuple = ()  # spam.effects units of the listed effects, in spam.effects:EFFECTS order
    needs: frozenset = frozenset()  # intermediate fields the effects need (spam/effects/base.py)
    skin: float = 0.0  # Verlet skin of the neighbour table, in smoothing lengths (spam/verlet.py)
    cell_order: bool = False  # evaluate with the particles in cell order (spam/cell_order.py)
    frozen: int = 0  # fixed wall particles, the last `frozen` rows of the state [book 5.10]
    reference_x: np.ndarray | None = None  # initial x of every particle (the windows are fixed in the material)
    extra: dict = field(default_factory=dict)

    @property
    def density_geometry(self) -> tuple:
        """(kernel, norm, h) of the density sum."""
        return (*(self.density_weight or (self.kernel, self.norm)), self.h)

    @property
    def n(self) -> int:
        return self.mass.size

    @property
    def n_mobile(self) -> int:
        return self.mass.size - self.frozen

    @property
    def evolves_energy(self) -> bool:
        return not eos.is_barotropic(self.eos_kind)

    @property
    def gamma(self) -> float:
        return float(self.eos_params[4])

    @property
    def cv(self) -> float:
        """Heat capacity per unit mass, k = m = 1: T = (gamma - 1) e."""
        return 1.0 / (self.gamma - 1.0)

    def effect(self, name: str):
        """The unit of listed effect `name`, or None."""
        return next((e for e in self.effects if e.name == name), None)

    @property
    def gravity(self) -> np.ndarray | None:
        """The gravitational acceleration, or None without the gravity effect."""
        g = self.effect("gravity")
        return None if g is None else g.g


def boundaries_from_scene(scene) -> Boundaries:
    d = scene.domain
    dim = d.dimension
    lower = np.asarray(d.lower, dtype=float)
    upper = np.asarray(d.upper, dtype=float)
    b = scene.boundaries
    kinds = tuple(getattr(b, AXES[a]) for a in range(dim))
    walls = []
    for a, kind in enumerate(kinds):
        if kind != "mirror":
            continue
        for side, pos in (("lower", lower[a]), ("upper", upper[a])):
            spec = getattr(b, f"{AXES[a]}_{side}")
            if spec.open:
                continue
            walls.append(Wall(axis=a, position=float(pos), velocity=spec.velocity,
                              wall_velocity=tuple(spec.wall_velocity), temperature=spec.temperature, T=spec.T,
                              T_floor=spec.T_floor))
    return Boundaries(kinds=kinds, lower=lower, upper=upper, walls=tuple(walls), shear_rate=b.shear_rate)


def model_from_scene(scene, n_particles: int, frozen: int = 0) -> Model:
    dim = scene.domain.dimension
    res, mat = scene.resolution, scene.material
    kind, params = eos.eos_parameters(mat.eos, dim, B0=mat.B0, rho0=mat.rho0, n=mat.n, m=mat.m,
                                      gamma=mat.gamma, P0=mat.P0)
    kernel, h = KERNELS[res.kernel], res.h
    norm = normalisation(kernel, dim, h)
    setup = Setup(scene, kernel, norm, h)
    effects = active_effects(scene, setup)
    return Model(dim=dim, kernel=kernel, h=h, norm=norm, skin=res.skin, cell_order=res.cell_order, mass=np.full(n_particles, mat.mass),
                 eos_kind=kind, eos_params=params, boundaries=boundaries_from_scene(scene),
                 continuity=res.density == "continuity", normalised=res.density == "normalised",
                 density_weight=setup.term_weight("density"),
                 transport_weight=setup.term_weight("transport") if res.transport_kernel else (-1, 0.0),
                 effects=effects,
                 needs=frozenset().union(*(e.needs for e in effects)), frozen=frozen)
