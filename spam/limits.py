"""What a SPAM scene will cost and whether its time step is stable, from the scene alone (no state allocated):
particle number, memory, particle-updates, and the acoustic, viscous and conductive time-step limits of the
explicit scheme."""

from __future__ import annotations

import math

import numpy as np

from spam import eos
from spam.core.guards import require_eta, require_memory, require_stable_dt
from spam.core.scene.schema import SceneError
from spam.integrators import EVALUATIONS

#: bytes per particle besides its neighbour list, and per neighbour-table slot (int32 entry and the pair
#: temporaries); together 560 bytes at the 26 neighbours of h = 3 spacings, where `spamcv bench --only spam`
#: measures 494-573 (README, Memory)
BYTES_PER_PARTICLE, BYTES_PER_NEIGHBOUR = 300.0, 10.0
#: each listed effect beyond the pressure keeps a few more fields per particle (gradients, stress, rates)
BYTES_PER_EFFECT = 64.0
#: RK4 is stable for sound at dt c / h below about 0.3 here (book-5.9 at dt = 0.5 keeps its energy history to 2 %,
#: at dt = 1 it loses 16 %); the limits keep a margin below that
ACOUSTIC, DIFFUSIVE = 0.25, 0.125


def particle_count(scene) -> int:
    """The number of particles the scene's initial state will have (wall particles not counted)."""
    ini = scene.initial
    if ini.lattice in ("square", "triangular", "glass"):
        return int(np.prod(ini.counts, dtype=float)) if ini.counts else 0
    if ini.lattice == "random":
        return ini.N
    try:
        with np.load(ini.file) as data:
            return int(data["x"].shape[0])
    except (OSError, KeyError) as exc:
        raise SceneError(f"key 'initial.file' = {ini.file!r}: cannot read x from it ({exc})") from None


def number_density(scene) -> float:
    """Particles per unit volume at the start: the lattice's, or N over the region they fill."""
    ini, dom = scene.initial, scene.domain
    dim = dom.dimension
    if ini.lattice in ("square", "triangular", "glass"):
        if ini.spacing:
            return (2.0 / math.sqrt(3.0) if ini.lattice == "triangular" else 1.0) / ini.spacing ** dim
        return ini.density
    lower = np.asarray(ini.region_lower or dom.lower if ini.lattice == "random" else dom.lower, dtype=float)
    upper = np.asarray(ini.region_upper or dom.upper if ini.lattice == "random" else dom.upper, dtype=float)
    return particle_count(scene) / float(np.prod(upper - lower))


def neighbours(scene) -> float:
    """Expected neighbours within h: the number density times the volume of the kernel's support."""
    h, dim = scene.resolution.h, scene.domain.dimension
    support = {1: 2.0 * h, 2: math.pi * h * h, 3: 4.0 / 3.0 * math.pi * h ** 3}[dim]
    return number_density(scene) * support


def memory_bytes(scene) -> float:
    """Estimated memory of the state, its fields and the neighbour table."""
    extra = max(0, len(scene.effects.keys()) - 1) * BYTES_PER_EFFECT
    return particle_count(scene) * (BYTES_PER_PARTICLE + extra + BYTES_PER_NEIGHBOUR * neighbours(scene))


def density(scene) -> float:
    """Mass density at the start, with the self term of summation on a disordered start (1 + w(0) ~ 1.18)."""
    return scene.material.mass * number_density(scene) * (1.2 if scene.initial.lattice == "random" else 1.0)


def signal_speed(scene) -> float:
    """Largest sound speed plus particle speed at the start: the equation of state's sound speed (with the shear
    wave of an elastic solid), random, roll, kick, shear and projectile velocities."""
    mat, ini, dim = scene.material, scene.initial, scene.domain.dimension
    kind, params = eos.eos_parameters(mat.eos, dim, mat.B0, mat.rho0, mat.n, mat.m, mat.gamma, mat.P0)
    rho = density(scene)
    e = ini.e
    if kind == eos.IDEAL_GAS and ini.temperature:
        e = max(ini.temperature) / (params[4] - 1.0)
    c2 = eos.sound_speed.py_func(kind, params, rho, e) ** 2
    if "elasticity" in scene.effects:
        c2 += (2.0 - 2.0 / dim) * scene.effects.elasticity.shear_modulus / rho
    v = 0.0
    if ini.velocity == "random":
        v = ini.velocity_amplitude * math.sqrt(dim)
    elif ini.velocity != "zero":
        v = ini.velocity_amplitude
    if ini.kinetic_energy:
        v = 3.0 * math.sqrt(2.0 * ini.kinetic_energy / (mat.mass * max(particle_count(scene), 1)))
    if ini.kick:
        v = max(v, math.hypot(*ini.kick[1:]))
    v += abs(scene.boundaries.shear_rate) * scene.resolution.h
    if scene.projectile.present:
        v = max(v, math.hypot(*scene.projectile.velocity))
    return math.sqrt(c2) + v


def dt_limits(scene) -> dict[str, tuple[float, str]]:
    """The explicit scheme's time-step limits: acoustic h / (c + |v|), viscous h^2 / nu, conductive h^2 / D_T."""
    h, eff, rho = scene.resolution.h, scene.effects, density(scene)
    out = {}
    speed = signal_speed(scene)
    if speed > 0:
        out["acoustic"] = (ACOUSTIC * h / speed, f"{ACOUSTIC} h / (c + |v|), h = {h:g}, c + |v| = {speed:.4g}")
    if "viscosity" in eff:
        nu = eff.viscosity.nu or eff.viscosity.eta / rho
        out["viscous"] = (DIFFUSIVE * h * h / nu, f"{DIFFUSIVE} h^2 / nu, h = {h:g}, nu = {nu:.4g}")
    if "heat_conduction" in eff:
        hc = eff.heat_conduction
        gamma = scene.material.gamma or 1.0 + 2.0 / scene.domain.dimension
        D = hc.D_T or hc.kappa * (gamma - 1.0) / rho
        out["conductive"] = (DIFFUSIVE * h * h / D, f"{DIFFUSIVE} h^2 / D_T, h = {h:g}, D_T = {D:.4g}")
    return out


def check_limits(scene, steps: int) -> None:
    """Refuse, before anything is allocated, a scene that would not fit in memory, an unstable time step (unless
    time.unchecked_dt) and a run of absurd length."""
    N = particle_count(scene)
    require_memory(memory_bytes(scene), f"the state of {N} particles ({neighbours(scene):.3g} neighbours each)")
    require_stable_dt(scene.time.dt, dt_limits(scene), scene.time.unchecked_dt)
    require_eta(float(N) * steps * EVALUATIONS[scene.time.integrator], f"{steps} steps of {N} particles")
