"""The initial state of a SPAM run: positions, velocities, energies and fixed wall particles, packed into the
state the right-hand side integrates [book 4.3 program structure], and the checks of the [initial] keys."""

from __future__ import annotations

import numpy as np

from spam.boundaries import AXES
from spam.core.initial_fields import ROLLS, linear_temperature, roll_velocity
from spam.core.scene.schema import SceneError
from spam.lattices import TRIANGULAR_SPACING, square, triangular
from spam.limits import particle_count
from spam.model import model_from_scene
from spam.portable_random import PortableRandom
from spam.projectile import attach
from spam.rates import Rates

#: the random displacement, in lattice spacings, a glass is relaxed from (spam/relaxation.py)
GLASS_DISORDER = 0.4


def random_source(scene):
    """uniform(shape): seeded numbers in [0, 1), numpy's or the book's portable generator."""
    ini = scene.initial
    if ini.rng == "book":
        gen = PortableRandom()
        return lambda shape: gen.uniform(int(np.prod(shape))).reshape(shape)
    rng = np.random.default_rng(ini.seed)
    return lambda shape: rng.random(shape)


def initial_positions(scene, uniform) -> np.ndarray:
    ini, dom = scene.initial, scene.domain
    dim = dom.dimension
    lower = np.asarray(dom.lower, dtype=float)
    if ini.lattice in ("square", "triangular", "glass"):
        if len(ini.counts) != dim or min(ini.counts, default=0) <= 0:
            raise SceneError(f"key 'initial.counts' = {ini.counts!r}: expected {dim} positive integers")
        if ini.lattice == "triangular" and dim != 2:
            raise SceneError(f"key 'initial.lattice' = 'triangular': only in 2 dimensions (domain.dimension = {dim})")
        base = TRIANGULAR_SPACING / np.sqrt(ini.density) if ini.lattice == "triangular" else \
            ini.density ** (-1.0 / dim)
        d = ini.spacing or base
        if ini.origin and len(ini.origin) != dim:
            raise SceneError(f"key 'initial.origin' = {ini.origin!r}: expected {dim} numbers")
        if ini.lattice in ("square", "glass"):
            origin = np.asarray(ini.origin) if ini.origin else lower + 0.5 * d
            x = square(ini.counts, d, origin)
            if ini.lattice == "glass":  # the disorder the relaxation starts from (spam/relaxation.py)
                x = x + GLASS_DISORDER * d * (2.0 * uniform(x.shape) - 1.0)
        else:
            origin = np.asarray(ini.origin) if ini.origin else lower + np.array([0.25 * d, 0.25 * d * np.sqrt(3)])
            x = triangular(ini.counts, d, origin)
    elif ini.lattice == "random":
        if ini.N <= 0:
            raise SceneError(f"key 'initial.N' = {ini.N!r}: expected a positive number of random points")
        lo = np.asarray(ini.region_lower or dom.lower, dtype=float)
        hi = np.asarray(ini.region_upper or dom.upper, dtype=float)
        x = lo + (hi - lo) * uniform((ini.N, dim))
    else:
        try:
            data = np.load(ini.file)
            x = np.asarray(data["x"], dtype=float)
        except (OSError, KeyError) as exc:
            raise SceneError(f"key 'initial.file' = {ini.file!r}: cannot read x from it ({exc})") from None
    if ini.displacement:
        x = x + ini.displacement * (2.0 * uniform(x.shape) - 1.0)
    if ini.shape == "tapered_bar":
        from spam.core.loads import taper

        x = taper(x, lower, np.asarray(dom.upper, dtype=float))
    return x


def initial_velocities(scene, x, uniform) -> np.ndarray:
    """Zero, uniform random in +-amplitude (drift removed), or a roll pattern at the particle positions."""
    ini = scene.initial
    n, dim = x.shape
    v = np.zeros((n, dim))
    if ini.velocity == "random":
        v = ini.velocity_amplitude * (2.0 * uniform((n, dim)) - 1.0)
        if ini.remove_drift and n > 1:
            v -= v.mean(axis=0)
    elif ini.velocity in ROLLS:
        dom = scene.domain
        v[:, 0], v[:, 1] = roll_velocity(x[:, 0], x[:, 1], dom.lower, dom.upper, ini.velocity,
                                         ini.velocity_amplitude, periodic=scene.boundaries.x == "periodic")
    if ini.kick:
        v[int(ini.kick[0])] = ini.kick[1:]
    if ini.kinetic_energy:
        ke = 0.5 * scene.material.mass * (v * v).sum()
        if ke == 0:
            raise SceneError("key 'initial.kinetic_energy' needs non-zero initial velocities (initial.velocity)")
        v *= np.sqrt(ini.kinetic_energy / ke)
    if ini.stream_velocity:
        if len(ini.stream_velocity) != dim:
            raise SceneError(f"key 'initial.stream_velocity' = {ini.stream_velocity!r}: expected {dim} numbers")
        v = v + np.asarray(ini.stream_velocity, dtype=float)
    return v


def fixed_wall_particles(scene, x):
    """Layers of wall particles beyond each 'fixed' wall, continuing the square lattice 2 h deep, with the wall's
    velocity U and temperature T [book 5.10, Fig. 5.11: "fixed particles" carrying the boundary values].
    Returns (positions, velocities, temperatures); axes are extended in order, so corners fill too."""
    b, dim = scene.boundaries, scene.domain.dimension
    d = scene.initial.spacing or scene.initial.density ** (-1.0 / dim)
    layers = int(np.ceil(2.0 * scene.resolution.h / d - 1e-9))
    pos, vel, temp = np.zeros((0, dim)), np.zeros((0, dim)), np.zeros(0)
    for a in range(dim):
        if getattr(b, AXES[a]) != "fixed":
            continue
        cloud = np.concatenate([x, pos])
        for side, edge, step in (("lower", cloud[:, a].min(), -d), ("upper", cloud[:, a].max(), d)):
            wall = getattr(b, f"{AXES[a]}_{side}")
            row = cloud[np.isclose(cloud[:, a], edge)]
            new = np.concatenate([row + (k + 1) * step * np.eye(dim)[a] for k in range(layers)])
            U = np.asarray(wall.wall_velocity or [0.0] * dim, dtype=float)
            pos, vel = np.concatenate([pos, new]), np.concatenate([vel, np.tile(U, (new.shape[0], 1))])
            temp = np.concatenate([temp, np.full(new.shape[0], wall.T)])
    return pos, vel, temp


def initial_state(scene):
    """(y0, model, rates): packed state (fixed wall particles last), the typed model and its right-hand side."""
    uniform = random_source(scene)
    x = initial_positions(scene, uniform)
    if scene.initial.lattice == "glass":
        from spam.relaxation import relax

        x = relax(scene, x, scene.initial.relax_iterations)
    n, dim = x.shape
    v = initial_velocities(scene, x, uniform)
    if scene.initial.lattice == "file":
        data = np.load(scene.initial.file)
        if "v" in data:
            v = np.asarray(data["v"], dtype=float)
    xw, vw, Tw = fixed_wall_particles(scene, x)
    model = model_from_scene(scene, n + xw.shape[0], frozen=xw.shape[0])
    model.reference_x = np.concatenate([x, xw])[:, 0].copy()
    if scene.initial.shape == "tapered_bar":  # a squeezed lattice cell keeps the area (and mass) of its column
        from spam.core.loads import taper_factor

        dom = scene.domain
        model.mass[:n] *= taper_factor(x[:, 0], np.asarray(dom.lower), np.asarray(dom.upper))
    rates = Rates(model)
    y = np.zeros((model.n, rates.ncomp))
    y[:, :dim], y[:, dim:2 * dim] = np.concatenate([x, xw]), np.concatenate([v, vw])
    if rates.col_e >= 0:
        ini, dom = scene.initial, scene.domain
        if ini.temperature:
            last = dom.dimension - 1  # y in 2D, x in 1D [book 5.8]
            T = linear_temperature(x[:, last], dom.lower[last], dom.upper[last], *ini.temperature)
            y[:n, rates.col_e] = T * model.cv
        else:
            y[:n, rates.col_e] = ini.e
        y[n:, rates.col_e] = Tw * model.cv
    if rates.col_rho >= 0:  # continuity density starts from the summed density, or stress-free
        y[:, rates.col_rho] = scene.material.rho0 if scene.resolution.continuity_start == "rho0" else \
            rates.evaluate(y, 0.0, summed_density=True)["rho"]
    return attach(scene, y, model, rates, model.mass)


def check_initial(scene):
    """The [initial] keys against the rest of the scene, and the particles inside the domain wherever the
    boundary is not open."""
    dom, b = scene.domain, scene.boundaries
    dim = dom.dimension
    kinds = [getattr(b, AXES[a]) for a in range(dim)]
    lower, upper = np.asarray(dom.lower), np.asarray(dom.upper)
    gas = scene.material.eos == "ideal_gas"
    ini = scene.initial
    if ini.temperature and (len(ini.temperature) != 2 or not gas):
        raise SceneError(f"key 'initial.temperature' = {ini.temperature!r}: expected [T_bottom, T_top] (along the "
                         f"last axis) for an ideal gas")
    if ini.kick and (len(ini.kick) != dim + 1 or not 0 <= ini.kick[0] < particle_count(scene)
                     or ini.kick[0] != int(ini.kick[0])):
        raise SceneError(f"key 'initial.kick' = {ini.kick!r}: expected [particle index, then {dim} velocity "
                         f"components], the index a particle's")
    if ini.lattice == "glass" and any(k in ("open", "sheared") for k in kinds):
        raise SceneError(f"key 'initial.lattice' = 'glass': the relaxation spreads the particles against images or "
                         f"periodic copies; boundaries {kinds!r} have an open side or a sheared box (allowed: "
                         f"periodic, mirror, reflecting)")
    if ini.shape == "tapered_bar" and dim != 2:
        raise SceneError(f"key 'initial.shape' = 'tapered_bar': the bar is two-dimensional (domain.dimension = {dim})")
    if ini.velocity in ROLLS and dim != 2:
        raise SceneError(f"key 'initial.velocity' = {ini.velocity!r}: roll patterns are two-dimensional")
    # the particles themselves: inside the domain wherever the boundary is not open
    x = initial_positions(scene, random_source(scene))
    if x.shape[1] != dim:
        raise SceneError(f"key 'initial.file' = {scene.initial.file!r}: positions have {x.shape[1]} "
                         f"coordinates, the domain {dim}")
    for a in range(dim):
        if kinds[a] == "open":
            continue
        lo_open = getattr(b, f"{AXES[a]}_lower").open and kinds[a] == "mirror"
        hi_open = getattr(b, f"{AXES[a]}_upper").open and kinds[a] == "mirror"
        outside = ((x[:, a] < lower[a]) & ~lo_open) | ((x[:, a] > upper[a]) & ~hi_open)
        if outside.any():
            i = int(np.flatnonzero(outside)[0])
            raise SceneError(f"initial state: particle {i} at {AXES[a]} = {float(x[i, a])!r} lies outside the domain "
                             f"[{float(lower[a])!r}, {float(upper[a])!r}] (check initial.counts, spacing, origin)")
