"""The typed model a SPAM run is built from: the scene's physics turned into plain values once."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from spam import eos
from spam.boundaries import AXES, Boundaries, Wall
from spam.effects import needed_fields
from spam.kernels import KERNELS, kernel as kernel_value, normalisation


@dataclass
class Model:
    """Everything the right-hand side needs, as plain values (no scene dicts below this line)."""

    dim: int
    kernel: int
    h: float
    norm: float
    mass: np.ndarray
    eos_kind: int
    eos_params: np.ndarray
    boundaries: Boundaries
    continuity: bool = False
    effects: tuple = ()
    needs: frozenset = frozenset()
    eta: float = 0.0
    nu: float = 0.0
    lambda_: float | None = None
    kappa: float = 0.0
    D_T: float = 0.0
    gravity: np.ndarray | None = None
    tau: float = 0.0
    damping_start: float = 0.0
    core_eps: float = 0.0
    core_sigma: float = 1.0
    av_form: str = ""
    av_linear: float = 0.0
    av_quadratic: float = 0.0
    damping_stream: bool = False
    elastic_eta: float = 0.0  # shear modulus of the elastic deviator (0: no elasticity effect)
    jaumann: bool = False
    yield_stress: float = 0.0
    yield_rule: int = 1
    tensile_stress: float = 0.0
    failure_strain: float = 0.0  # plastic strain at which a particle fails (0: no such rule)
    failure_density: float = 1.0
    art_epsilon: float = 0.0
    art_n: float = 4.0
    art_w: float = 1.0  # w(dp), the weight at the initial spacing
    surface_c: float = 0.0  # density-gradient surface potential coefficient [book 8.2]
    curvature_c: float = 0.0  # invariant-curvature potential coefficient [book 5.7]
    windows: object = None  # spam.core.loads.BodyForceWindows of book 9.4, acting at reference_x
    reference_x: np.ndarray | None = None  # initial x of every particle (the windows are fixed in the material)
    pressure_difference: bool = False  # the difference form of the pressure force (spam/pair_forms.py)
    hydrostatic_images: bool = False  # mirror images carry the twin's pressure continued hydrostatically
    pressure_correction: bool = False  # kernel-gradient correction of the difference form (gradient_correction.py)
    pressure_conservative: bool = False  # the difference form's work as the force's adjoint (pair_forms.py)
    viscosity_pair: bool = False  # viscosity as the direct pair sum (spam/pair_forms.py)
    skin: float = 0.0  # Verlet skin of the neighbour table, in smoothing lengths (spam/verlet.py)
    conduction_pair: bool = False  # heat conduction as the direct pair difference
    shifting: object = None  # spam.shifting.Shifting: the transport velocity against particle noise
    frozen: int = 0  # fixed wall particles, the last `frozen` rows of the state [book 5.10]
    extra: dict = field(default_factory=dict)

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


def initial_spacing(scene) -> float:
    """Nearest-neighbour distance of the scene's initial lattice."""
    from spam.lattices import TRIANGULAR_SPACING

    ini = scene.initial
    if ini.spacing:
        return ini.spacing
    if ini.lattice == "triangular":
        return TRIANGULAR_SPACING / np.sqrt(ini.density)
    return ini.density ** (-1.0 / scene.domain.dimension)


def windows_of(scene):
    """The book 9.4 windows over the domain's x extent (the specimen's original length)."""
    from spam.core.loads import BodyForceWindows

    w, d = scene.effects.body_force_windows, scene.domain
    return BodyForceWindows(d.upper[0] - d.lower[0], 0.5 * (d.upper[0] + d.lower[0]), w.peak, w.t_max, w.reading)


def model_from_scene(scene, n_particles: int, frozen: int = 0) -> Model:
    dim = scene.domain.dimension
    res, mat, eff = scene.resolution, scene.material, scene.effects
    kind, params = eos.eos_parameters(mat.eos, dim, B0=mat.B0, rho0=mat.rho0, n=mat.n, m=mat.m,
                                      gamma=mat.gamma, P0=mat.P0)
    listed = tuple(eff.keys())
    av = eff.get("artificial_viscosity")
    shift = eff.get("particle_shifting")
    convected = () if not (shift and shift.convective_correction) else \
        ("grad_v", "grad_T", "temperature") if mat.eos == "ideal_gas" else ("grad_v",)
    pair_forms = tuple(name for name in ("viscosity", "heat_conduction") if name in eff and eff[name].form == "pair")
    m = Model(
        dim=dim, kernel=KERNELS[res.kernel], h=res.h, skin=res.skin, norm=normalisation(KERNELS[res.kernel], dim, res.h),
        mass=np.full(n_particles, mat.mass), eos_kind=kind, eos_params=params,
        boundaries=boundaries_from_scene(scene), continuity=res.density == "continuity", effects=listed,
        needs=frozenset(needed_fields(listed, av.form if av else None,
                                      eff.damping.frame if "damping" in eff else "lab", convected,
                                      pair_forms)), frozen=frozen,
        viscosity_pair="viscosity" in pair_forms, conduction_pair="heat_conduction" in pair_forms,
    )
    if "pressure" in eff:
        m.pressure_difference = eff.pressure.form == "difference"
        m.hydrostatic_images = eff.pressure.images == "hydrostatic"
        m.pressure_correction = eff.pressure.correction == "kernel"
        m.pressure_conservative = eff.pressure.energy == "conservative"
    if "viscosity" in eff:
        m.eta, m.nu = eff.viscosity.eta, eff.viscosity.nu
        lam = eff.viscosity.lambda_
        m.lambda_ = None if lam != lam else lam
    if "heat_conduction" in eff:
        m.kappa, m.D_T = eff.heat_conduction.kappa, eff.heat_conduction.D_T
    if "gravity" in eff:
        m.gravity = np.asarray(eff.gravity.g, dtype=float)
    if "damping" in eff:
        m.tau, m.damping_start, m.damping_stream = eff.damping.tau, eff.damping.start, eff.damping.frame == "stream"
    if "elasticity" in eff:
        from spam.core.solids.plasticity import RULES

        m.elastic_eta, m.jaumann = eff.elasticity.shear_modulus, "jaumann" in eff
        if "plasticity" in eff:
            m.yield_stress, m.yield_rule = eff.plasticity.yield_stress, RULES[eff.plasticity.rule]
    if "tensile_failure" in eff:
        m.tensile_stress = eff.tensile_failure.stress
        m.failure_strain = eff.tensile_failure.plastic_strain
        m.failure_density = eff.tensile_failure.density or mat.rho0
    if "body_force_windows" in eff:
        m.windows = windows_of(scene)
    if "surface_tension" in eff:
        m.surface_c = eff.surface_tension.coefficient
    if "curvature" in eff:
        m.curvature_c = eff.curvature.coefficient
    if "core" in eff:
        m.core_eps, m.core_sigma = eff.core.epsilon, eff.core.sigma
    if av:
        m.av_form, m.av_linear, m.av_quadratic = av.form, av.linear, av.quadratic
    if shift:
        from spam.shifting import Shifting

        spacing = initial_spacing(scene)
        m.shifting = Shifting(shift, m.h, float(kernel_value(m.kernel, m.norm, m.h, spacing)[0]))
    if "artificial_stress" in eff:
        art = eff.artificial_stress
        spacing = art.spacing or initial_spacing(scene)
        m.art_epsilon, m.art_n = art.epsilon, art.n
        m.art_w = float(kernel_value(m.kernel, m.norm, m.h, spacing)[0])
    return m
