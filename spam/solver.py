"""The SPAM solver: scene -> initial state -> time loop -> result [book 4.3 program structure]."""

from __future__ import annotations

import numpy as np

from spam import eos
from spam.boundaries import AXES, KINDS, TEMPERATURE_RULES, VELOCITY_RULES
from spam.diagnostics import diagnostics, energy_budget, health
from spam.effects import effect_schemas
from spam.core.initial_fields import ROLLS, linear_temperature, roll_velocity
from spam.integrators import INTEGRATORS
from spam.interpolation import ParticleSampler
from spam.kernels import KERNELS
from spam.lattices import TRIANGULAR_SPACING, square, triangular
from spam import lyapunov
from spam.limits import check_limits, particle_count
from spam.model import model_from_scene
from spam.portable_random import PortableRandom
from spam.projectile import SCHEMA as PROJECTILE, attach
from spam.rates import Rates
from spam.core.result import Result, run_steps
from spam.core.scene.schema import Key, SceneError, Table, non_negative, positive, scene_meta

_WALL = {
    "open": Key(bool, False, "no images on this side of a mirror axis (a free surface, e.g. an atmosphere's top)"),
    "velocity": Key(str, "free_slip", "image velocity rule", choices=VELOCITY_RULES),
    "wall_velocity": Key(list, [], "velocity U of the wall (no_slip/dynamic/static rules)", item=float),
    "temperature": Key(str, "insulated", "image temperature rule", choices=TEMPERATURE_RULES),
    "T": Key(float, 0.0, "wall temperature (static/dynamic rules)"),
    "T_floor": Key(float, float("-inf"), "lowest temperature an image may carry: a dynamic mirror gives hot fluid "
                                         "at a cold wall images below zero, whose tension runs away; 0 prevents it"),
}

SCHEMA = {
    "scene": scene_meta("spam"),
    "domain": {
        "dimension": Key(int, 2, "number of space dimensions", choices=(1, 2, 3)),
        "lower": Key(list, doc="lower corner of the box", item=float),
        "upper": Key(list, doc="upper corner of the box", item=float),
    },
    "boundaries": {
        **{AXES[a]: Key(str, "open", f"boundary kind along {AXES[a]}", choices=KINDS) for a in range(3)},
        "shear_rate": Key(float, 0.0, "strain rate d v_x / d y of a sheared-periodic box (y = 'sheared')"),
        **{f"{AXES[a]}_{s}": dict(_WALL) for a in range(3) for s in ("lower", "upper")},
    },
    "material": {
        "mass": Key(float, 1.0, "particle mass", check=positive),
        "eos": Key(str, "ideal_gas", "equation of state", choices=eos.NAMES),
        "B0": Key(float, 1.0, "bulk modulus scale B0", check=positive),
        "rho0": Key(float, 1.0, "reference density rho0", check=positive),
        "n": Key(float, 3.0, "upper power of the power-difference law", check=positive),
        "m": Key(float, 2.0, "lower power of the power-difference law", check=positive),
        "gamma": Key(float, 0.0, "adiabatic index of the ideal gas (0: 1 + 2/D)", check=non_negative),
        "P0": Key(float, 1.0, "isothermal pressure at rho0", check=positive),
    },
    "initial": {
        "lattice": Key(str, "square", "arrangement", choices=("square", "triangular", "random", "file")),
        "shape": Key(str, "box", "body shape: the lattice as built, or each column squeezed into the tapered bar "
                                 "of book 9.5 spanning the domain (|y| < y_max(x)), particle masses scaled with the "
                                 "column's width so the density stays uniform", choices=("box", "tapered_bar")),
        "counts": Key(list, [], "lattice sites per axis (square, triangular)", item=int),
        "N": Key(int, 0, "number of random points", check=non_negative),
        "spacing": Key(float, 0.0, "lattice spacing (0: from density)", check=non_negative),
        "density": Key(float, 1.0, "number density that sets the spacing", check=positive),
        "origin": Key(list, [], "first lattice site (default: half a spacing inside the lower corner)", item=float),
        "region_lower": Key(list, [], "lower corner of the random region (default: the box)", item=float),
        "region_upper": Key(list, [], "upper corner of the random region (default: the box)", item=float),
        "displacement": Key(float, 0.0, "random displacement amplitude (uniform in +-a per axis)", check=non_negative),
        "velocity": Key(str, "zero", "initial velocities: zero, random, or the roll patterns of book 2.12",
                        choices=("zero", "random") + ROLLS[:2]),
        "velocity_amplitude": Key(float, 1.0, "random velocities uniform in +-amplitude", check=non_negative),
        "kinetic_energy": Key(float, 0.0, "rescale velocities to this kinetic energy (0: no rescaling)",
                              check=non_negative),
        "remove_drift": Key(bool, True, "subtract the centre-of-mass velocity"),
        "rng": Key(str, "numpy", "random numbers: numpy (seeded) or the book's portable generator",
                   choices=("numpy", "book")),
        "seed": Key(int, 1, "seed of the numpy generator"),
        "e": Key(float, 0.0, "specific internal energy (ideal gas)"),
        "temperature": Key(list, [], "[T_bottom, T_top]: temperature linear in y instead of a uniform e (ideal gas)",
                           item=float),
        "file": Key(str, "", "npz file with x (and v) for lattice = 'file'"),
        "kick": Key(list, [], "[particle, v_x, v_y(, v_z)]: give one particle this velocity (the seed of the "
                              "tensile-instability test, book 8.3)", item=float),
    },
    "resolution": {
        "kernel": Key(str, "lucy", "weight function", choices=tuple(KERNELS)),
        "h": Key(float, doc="support radius of the weight function", check=positive),
        "skin": Key(float, 0.1, "Verlet skin of the neighbour table and images, in units of h (0: rebuilt at every "
                                "evaluation; 0.1 measured fastest)", check=non_negative),
        "density": Key(str, "summation", "density by summation or by the continuity equation",
                       choices=("summation", "continuity")),
        "continuity_start": Key(str, "summed", "initial continuity density: the summed density, or the material's "
                                               "stress-free rho0 everywhere (a solid with stress-free free surfaces, "
                                               "book 9.13)", choices=("summed", "rho0")),
    },
    "time": {
        "dt": Key(float, doc="time step", check=positive),
        "steps": Key(int, 0, "number of steps (or give t_end)", check=non_negative),
        "t_end": Key(float, 0.0, "end time (steps = round(t_end/dt))", check=non_negative),
        "integrator": Key(str, "rk4", "time integrator", choices=tuple(INTEGRATORS)),
        "unchecked_dt": Key(bool, False, "run even when dt exceeds the acoustic, viscous or conductive stability "
                                         "limit (spam/limits.py)"),
    },
    "output": {
        "every": Key(int, 10, "diagnostics every this many steps", check=positive),
        "snapshots": Key(int, 0, "field snapshot every this many steps (0: first and last)", check=non_negative),
        "checkpoint_every": Key(int, 0, "full checkpoint (checkpoint.npz, to resume from) at the first observation "
                                        "after this many steps (0: by time only)", check=non_negative),
        "checkpoint_minutes": Key(float, 10.0, "full checkpoint at least this often in wall time", check=positive),
    },
    "projectile": PROJECTILE,
    "effects": Table(effect_schemas(), "physical terms, one table each"),
    "diagnostics": Table({"lyapunov": lyapunov.SCHEMA}, "measurements beyond the conserved quantities, each made "
                                                        "only when listed (lyapunov: book 6.8)"),
}


# ---- initial state ------------------------------------------------------------------------------------

def _random(scene):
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
    if ini.lattice in ("square", "triangular"):
        if len(ini.counts) != dim or min(ini.counts, default=0) <= 0:
            raise SceneError(f"key 'initial.counts' = {ini.counts!r}: expected {dim} positive integers")
        if ini.lattice == "triangular" and dim != 2:
            raise SceneError(f"key 'initial.lattice' = 'triangular': only in 2 dimensions (domain.dimension = {dim})")
        base = TRIANGULAR_SPACING / np.sqrt(ini.density) if ini.lattice == "triangular" else \
            ini.density ** (-1.0 / dim)
        d = ini.spacing or base
        if ini.origin and len(ini.origin) != dim:
            raise SceneError(f"key 'initial.origin' = {ini.origin!r}: expected {dim} numbers")
        if ini.lattice == "square":
            origin = np.asarray(ini.origin) if ini.origin else lower + 0.5 * d
            x = square(ini.counts, d, origin)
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
    uniform = _random(scene)
    x = initial_positions(scene, uniform)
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
            T = linear_temperature(x[:, 1], dom.lower[1], dom.upper[1], *ini.temperature)
            y[:n, rates.col_e] = T * model.cv
        else:
            y[:n, rates.col_e] = ini.e
        y[n:, rates.col_e] = Tw * model.cv
    if rates.col_rho >= 0:  # continuity density starts from the summed density, or stress-free
        y[:, rates.col_rho] = scene.material.rho0 if scene.resolution.continuity_start == "rho0" else \
            rates.evaluate(y, 0.0, summed_density=True)["rho"]
    return attach(scene, y, model, rates, model.mass)


# ---- cross-key checks -------------------------------------------------------------------------------

def check(scene):
    """Cross-key validation, before any computation."""
    dom, b, res, eff = scene.domain, scene.boundaries, scene.resolution, scene.effects
    dim = dom.dimension
    for key in ("lower", "upper"):
        if len(getattr(dom, key)) != dim:
            raise SceneError(f"key 'domain.{key}' = {getattr(dom, key)!r}: expected {dim} numbers")
    lower, upper = np.asarray(dom.lower), np.asarray(dom.upper)
    for a in range(dim):
        if upper[a] <= lower[a]:
            raise SceneError(f"key 'domain.upper' = {dom.upper!r}: each must exceed domain.lower = {dom.lower!r}")
        kind = getattr(b, AXES[a])
        if kind in ("periodic", "sheared") and res.h > 0.5 * (upper[a] - lower[a]):
            raise SceneError(f"key 'resolution.h' = {res.h!r}: must not exceed half the periodic box along "
                             f"{AXES[a]}, {float(0.5 * (upper[a] - lower[a]))!r}")
    for a in range(dim, 3):
        if getattr(b, AXES[a]) != "open":
            raise SceneError(f"key 'boundaries.{AXES[a]}' = {getattr(b, AXES[a])!r}: the scene has {dim} dimensions")
    kinds = [getattr(b, AXES[a]) for a in range(dim)]
    if "sheared" in kinds and (dim < 2 or kinds[1] != "sheared" or kinds[0] != "periodic"
                               or kinds.count("sheared") != 1):
        raise SceneError("key 'boundaries.y' = 'sheared': a sheared-periodic box needs x = 'periodic' and "
                         "y = 'sheared' (shear flow along x, gradient along y)")
    if "sheared" in kinds and ("mirror" in kinds or "fixed" in kinds):
        raise SceneError("boundaries: sheared-periodic and mirror or fixed boundaries cannot be combined")
    if "fixed" in kinds and scene.initial.lattice != "square":
        raise SceneError(f"key 'initial.lattice' = {scene.initial.lattice!r}: fixed wall particles continue a "
                         f"'square' lattice (boundaries {kinds!r})")
    if b.shear_rate and "sheared" not in kinds:
        raise SceneError(f"key 'boundaries.shear_rate' = {b.shear_rate!r}: needs boundaries.y = 'sheared'")
    gas = scene.material.eos == "ideal_gas"
    for a in range(dim):
        for side in ("lower", "upper"):
            wall = getattr(b, f"{AXES[a]}_{side}")
            if wall.temperature != "insulated" and not gas:
                raise SceneError(f"key 'boundaries.{AXES[a]}_{side}.temperature' = {wall.temperature!r}: needs a "
                                 f"temperature, which material.eos = {scene.material.eos!r} does not provide")
            if kinds[a] == "fixed" and (wall.temperature != "static" and gas or wall.velocity not in
                                        ("static", "no_slip")):
                raise SceneError(f"key 'boundaries.{AXES[a]}_{side}': fixed wall particles hold the wall's values, "
                                 f"so they need velocity = 'static' or 'no_slip' (got {wall.velocity!r}) and, for "
                                 f"an ideal gas, temperature = 'static' with T (got {wall.temperature!r})")
            if wall.wall_velocity and len(wall.wall_velocity) != dim:
                raise SceneError(f"key 'boundaries.{AXES[a]}_{side}.wall_velocity' = {wall.wall_velocity!r}: "
                                 f"expected {dim} numbers")
    if "heat_conduction" in eff:
        if not gas:
            raise SceneError(f"effect 'heat_conduction' needs a temperature field; material.eos = "
                             f"{scene.material.eos!r} provides none (use 'ideal_gas')")
        hc = eff.heat_conduction
        if (hc.D_T > 0) == (hc.kappa > 0):
            raise SceneError(f"key 'effects.heat_conduction': give exactly one of D_T or kappa > 0 "
                             f"(D_T = {hc.D_T!r}, kappa = {hc.kappa!r})")
    if "viscosity" in eff:
        vi = eff.viscosity
        if (vi.nu > 0) == (vi.eta > 0):
            raise SceneError(f"key 'effects.viscosity': give exactly one of nu or eta > 0 "
                             f"(nu = {vi.nu!r}, eta = {vi.eta!r})")
    if "gravity" in eff and len(eff.gravity.g) != dim:
        raise SceneError(f"key 'effects.gravity.g' = {eff.gravity.g!r}: expected {dim} numbers")
    if "core" in eff and eff.core.sigma > res.h:
        raise SceneError(f"key 'effects.core.sigma' = {eff.core.sigma!r}: must not exceed resolution.h = {res.h!r}")
    if scene.material.eos == "power_difference" and scene.material.n <= scene.material.m:
        raise SceneError(f"key 'material.n' = {scene.material.n!r}: must exceed material.m = {scene.material.m!r}")
    t = scene.time
    if (t.steps > 0) == (t.t_end > 0):
        raise SceneError(f"key 'time.steps' = {t.steps!r}, 'time.t_end' = {t.t_end!r}: give exactly one, > 0")
    lyapunov.check(scene, steps_of(scene))
    check_limits(scene, steps_of(scene))  # memory, time step and length, before any particle is placed
    ini = scene.initial
    if ini.temperature and (len(ini.temperature) != 2 or not gas or dim < 2):
        raise SceneError(f"key 'initial.temperature' = {ini.temperature!r}: expected [T_bottom, T_top] for an ideal "
                         f"gas in 2 or 3 dimensions")
    if ini.kick and (len(ini.kick) != dim + 1 or not 0 <= ini.kick[0] < particle_count(scene)
                     or ini.kick[0] != int(ini.kick[0])):
        raise SceneError(f"key 'initial.kick' = {ini.kick!r}: expected [particle index, then {dim} velocity "
                         f"components], the index a particle's")
    for name in ("jaumann", "plasticity"):
        if name in eff and "elasticity" not in eff:
            raise SceneError(f"effect '{name}' acts on the elastic stress deviator: list effect 'elasticity' too")
    if "torque_correction" in eff and (dim != 2 or not ({"viscosity", "elasticity"} & set(eff.keys()))):
        raise SceneError("effect 'torque_correction' acts on non-central (tensor-stress) pair forces in 2D: it needs "
                         "domain.dimension = 2 and effect 'viscosity' or 'elasticity'")
    for name in ("surface_tension", "curvature"):
        if name in eff and (dim != 2 or any(k in ("mirror", "fixed", "sheared") for k in kinds)):
            raise SceneError(f"effect '{name}' is two-dimensional and has no image rule: it needs domain.dimension "
                             f"= 2 and periodic or open boundaries (got {dim}D, boundaries {kinds!r})")
    if "elasticity" in eff and dim != 2:
        raise SceneError(f"effect 'elasticity' is two-dimensional (domain.dimension = {dim})")
    if "tensile_failure" in eff and eff.tensile_failure.plastic_strain > 0 and "plasticity" not in eff:
        raise SceneError(f"key 'effects.tensile_failure.plastic_strain' = {eff.tensile_failure.plastic_strain!r}: "
                         "needs effect 'plasticity' (no plastic strain without it)")
    if "tensile_failure" in eff and "pressure" not in eff:
        raise SceneError("effect 'tensile_failure' tests the mean stress -P: list effect 'pressure' too")
    if "artificial_stress" in eff and "pressure" not in eff:
        raise SceneError("effect 'artificial_stress' corrects the pressure force: list effect 'pressure' too")
    if "pressure" in eff and eff.pressure.correction != "none" and eff.pressure.form != "difference":
        raise SceneError(f"key 'effects.pressure.correction' = {eff.pressure.correction!r}: corrects the difference "
                         f"form; needs effects.pressure.form = 'difference' (got {eff.pressure.form!r})")
    if "pressure" in eff and eff.pressure.energy == "conservative" and (
            eff.pressure.form != "difference" or eff.pressure.correction != "none" or "sheared" in kinds):
        raise SceneError(f"key 'effects.pressure.energy' = 'conservative': the adjoint work of the uncorrected "
                         f"difference form in the lab frame; needs effects.pressure.form = 'difference', "
                         f"correction = 'none' and no sheared boundary (got form {eff.pressure.form!r}, correction "
                         f"{eff.pressure.correction!r}, boundaries {kinds!r})")
    if "particle_shifting" in eff and ("sheared" in kinds or "open" in kinds):
        raise SceneError(f"effect 'particle_shifting' pushes particles out through a free surface and is not "
                         f"defined in a sheared box: it needs periodic, mirror, fixed or reflecting boundaries "
                         f"(got {kinds!r})")
    if ini.shape == "tapered_bar" and dim != 2:
        raise SceneError(f"key 'initial.shape' = 'tapered_bar': the bar is two-dimensional (domain.dimension = {dim})")
    if ini.velocity in ROLLS and dim != 2:
        raise SceneError(f"key 'initial.velocity' = {ini.velocity!r}: roll patterns are two-dimensional")
    # the particles themselves: inside the domain wherever the boundary is not open
    x = initial_positions(scene, _random(scene))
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


# ---- the run ------------------------------------------------------------------------------------

def steps_of(scene) -> int:
    t = scene.time
    return t.steps or int(round(t.t_end / t.dt))


#: what the right-hand side carries from one step to the next besides the state y, kept in every checkpoint
CARRIED = ("failed", "reflection_energy")


def run(scene, out_dir=None, progress=True, state_factory=initial_state, solver_name="spam",
        resume: bool = False) -> Result:
    """Integrate the scene; `state_factory(scene) -> (y0, model, rates)` lets molecular dynamics (and starts from
    another solver's state) share the loop. `resume`: continue from the checkpoint in `out_dir`. The result
    carries `.state`, `.model` and `.rates` of the end."""
    y, model, rates = state_factory(scene)
    dt, n_steps = scene.time.dt, steps_of(scene)
    step = INTEGRATORS[scene.time.integrator]
    resolution = {"N": model.n_mobile, "h": model.h, "dt": dt, "steps": n_steps}
    if model.frozen:
        resolution["wall_particles"] = model.frozen
    if "resolution" in scene:
        resolution["kernel"] = scene.resolution.kernel
    result = Result(solver_name, scene, out_dir, resolution=resolution)
    clock = {"t": 0.0, "y": y}
    first = 0
    if resume:
        first, saved = result.restore(out_dir)
        clock["t"], clock["y"] = float(saved["time"]), saved["y"]
        for name in CARRIED:
            if name in saved:
                setattr(rates, name, saved[name] if saved[name].ndim else float(saved[name]))
    twin = None
    if "lyapunov" in scene.diagnostics:  # a second trajectory with its own right-hand side [book 6.8]
        _, twin_model, twin_rates = state_factory(scene)
        twin = lyapunov.Twin(scene.diagnostics.lyapunov, clock["y"].copy(), twin_model, twin_rates, step, dt)

    def checkpoint(n):
        carried = {name: getattr(rates, name) for name in CARRIED if hasattr(rates, name)}
        result.write_checkpoint(n, {"y": clock["y"], "time": clock["t"], **carried})

    def advance():  # time and state change together, so that an interrupt saves a consistent pair
        t_new = clock["t"] + dt
        y_new = rates.post_step(step(rates, clock["y"], clock["t"], dt), t_new)
        clock["t"], clock["y"] = t_new, y_new
        if twin is not None:
            twin.advance(clock["y"], clock["t"])

    def observe():
        fields = rates.evaluate(clock["y"], clock["t"], with_energies=True)
        clock["fields"] = fields
        extra = {"lyapunov_exponent": twin.running()} if twin is not None else {}
        return {"time": clock["t"], **diagnostics(model, fields), **extra}

    def state():
        return {"y": clock["y"].copy(), "time": clock["t"]}

    def save(n, tag, st):
        import meshio

        f = rates.evaluate(st["y"], st["time"])
        D = model.dim
        points = np.zeros((model.n, 3))
        points[:, :D] = f["x"]
        data = {"velocity": np.pad(f["v"], ((0, 0), (0, 3 - D))), "internal_energy": f["e"]}
        data.update({name: f[key] for name, key in (("density", "rho"), ("pressure", "P"), ("temperature", "T"))
                     if key in f})
        if "stress" in f:  # the full stress (solids, viscous fluids) and the plastic strain [book 9.7]
            data.update({f"stress_{'xyz'[a]}{'xyz'[b]}": f["stress"][:, a, b] for a in range(D) for b in range(a, D)})
        if "plastic_strain" in f:
            data["plastic_strain"] = f["plastic_strain"]
        mesh = meshio.Mesh(points, [("vertex", np.arange(model.n).reshape(-1, 1))], point_data=data)
        result.snapshot(n, st["time"], mesh=mesh, arrays={"x": f["x"], "v": f["v"], "y": st["y"]}, tag=tag)

    run_steps(result, n_steps, advance, observe, lambda: health(clock["fields"]), state, save,
              observe_every=scene.output.every, snapshot_every=scene.output.snapshots,
              clock=lambda: clock["t"], progress=progress, label=scene.name, checkpoint=checkpoint,
              checkpoint_every=scene.output.checkpoint_every,
              checkpoint_seconds=60.0 * scene.output.checkpoint_minutes, first_step=first)
    result.final = {k: v[-1] for k, v in result.series.items()}
    if twin is not None:
        result.final["lyapunov"] = twin.summary()
    evaluations = rates.calls["forces"]
    updates = evaluations * model.n_mobile  # the fluid's updates; fixed wall particles are overhead
    result.counters = {"passes": dict(rates.calls), "allocated": sorted(rates.allocated),
                       "particle_updates": updates,
                       "particle_updates_per_second": updates / max(result.wall_seconds, 1e-12)}
    result.state, result.model, result.rates = clock["y"], model, rates
    result.sampler = ParticleSampler(rates, clock["y"], clock["t"])
    result.write()
    return result


def table(result) -> list[dict]:
    s = result.series
    rows = []
    for key in ("total_energy", "kinetic_energy", "internal_energy", "momentum_x", "momentum_y", "angular_momentum",
                "P_xy", "rho_min", "rho_max", "neighbours"):
        if key in s:
            rows.append({"quantity": key, "initial": s[key][0], "final": s[key][-1]})
    scene = result.scene
    sheared = scene is not None and "boundaries" in scene and scene.boundaries.y == "sheared"
    if sheared and "P_xy" in s:  # driven: the energy gain is the work of the shear [book 5.9]
        b = scene.boundaries
        volume = float(np.prod(np.subtract(scene.domain.upper, scene.domain.lower)))
        work = -b.shear_rate * volume * np.trapezoid(s["P_xy"], s["time"])
        rows.append({"quantity": "shear work -eps_dot V int P_xy dt", "initial": 0.0, "final": work})
        rows.append({"quantity": "energy change", "initial": 0.0,
                     "final": s["total_energy"][-1] - s["total_energy"][0]})
    elif any(k.startswith("heat_") for k in s):  # walls exchange energy with the fluid [book 5.10]
        rows += [{"quantity": f"integral of {k}" if k.startswith(("heat_", "work_")) else k, "initial": 0.0,
                  "final": v} for k, v in energy_budget(s).items()]
    elif "total_energy" in s and s["total_energy"][0]:
        rows.append({"quantity": "relative energy drift", "initial": 0.0,
                     "final": (s["total_energy"][-1] - s["total_energy"][0]) / abs(s["total_energy"][0])})
    if "lyapunov" in result.final:
        ly = result.final["lyapunov"]
        rows.append({"quantity": "largest Lyapunov exponent +- standard error", "initial": "",
                     "final": f"{ly['exponent']:.4g} +- {ly['standard_error']:.2g}"})
    rows.append({"quantity": "particle-updates per second", "initial": "",
                 "final": result.counters.get("particle_updates_per_second", float("nan"))})
    return rows
