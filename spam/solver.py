"""The SPAM solver: scene -> initial state -> time loop -> result [book 4.3 program structure].

This module holds the scene schema, the cross-key checks (the box's and walls' in spam/boundaries.py, each
effect's in its unit in spam/effects/, the initial state's in spam/setup.py), the run and its table; the
initial state is built by spam/setup.py."""

from __future__ import annotations

import numpy as np

from spam import eos, lyapunov, viscosity
from spam.boundaries import AXES, KINDS, TEMPERATURE_RULES, VELOCITY_RULES, check_boundaries
from spam.core.initial_fields import ROLLS
from spam.core.result import Result, Schedule, Stepper, run_steps
from spam.core.scene.schema import Key, SceneError, Table, checkpoint_minutes, non_negative, positive, scene_meta
from spam.diagnostics import diagnostics, energy_budget, health
from spam.effects import check_effects, effect_schemas
from spam.effects.base import TERM_WEIGHTS
from spam.integrators import INTEGRATORS
from spam.interpolation import ParticleSampler
from spam.kernels import KERNELS
from spam.limits import check_limits
from spam.projectile import SCHEMA as PROJECTILE
from spam.setup import check_initial, initial_positions, initial_state, initial_velocities, random_source

__all__ = ["SCHEMA", "check", "initial_positions", "initial_state", "initial_velocities", "random_source", "run",
           "steps_of", "table"]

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
        "lattice": Key(str, "square", "arrangement: a lattice, random points, a file, or a glass (the square "
                                      "lattice displaced at random by up to 0.4 of its spacing, then relaxed until "
                                      "evenly spread; spam/relaxation.py)",
                       choices=("square", "triangular", "random", "file", "glass")),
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
        "temperature": Key(list, [], "[T_bottom, T_top]: temperature linear along the last axis (y; x in 1D) "
                                     "instead of a uniform e (ideal gas)", item=float),
        "file": Key(str, "", "npz file with x (and v) for lattice = 'file'"),
        "relax_iterations": Key(int, 100, "iterations of the relaxation of a glass (spam/relaxation.py)",
                                check=positive),
        "stream_velocity": Key(list, [], "a uniform velocity added to every particle last (the inflow of book "
                                         "7.9)", item=float),
        "kick": Key(list, [], "[particle, v_x, v_y(, v_z)]: give one particle this velocity (the seed of the "
                              "tensile-instability test, book 8.3)", item=float),
    },
    "resolution": {
        "kernel": Key(str, "lucy", "weight function", choices=tuple(KERNELS)),
        "h": Key(float, doc="support radius of the weight function", check=positive),
        "skin": Key(float, 0.1, "Verlet skin of the neighbour table and images, in units of h (0: rebuilt at every "
                                "evaluation; 0.1 measured fastest)", check=non_negative),
        "cell_order": Key(bool, False, "renumber the particles in the order of the neighbour table's cells at each "
                                       "rebuild, for memory locality (spam/cell_order.py): the same results to the "
                                       "bit, faster where a flow has mixed its particles at N >= 1e5 (README, "
                                       "\"Speed\"); only where the skin is > 0"),
        "density": Key(str, "summation", "density by summation [book 3.6], the same normalised by the summed volumes "
                                         "(Shepard; spam/passes.py:density), or by the continuity equation",
                       choices=("summation", "normalised", "continuity")),
        **{f"{term}_kernel": Key(str, "", f"weight function of the {what}, if not `kernel` (isolates that term's "
                                            "part in a weight function's error)", choices=("", *KERNELS))
           for term, what in TERM_WEIGHTS.items()},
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
        "checkpoint_minutes": checkpoint_minutes(),
    },
    "projectile": PROJECTILE,
    "effects": Table(effect_schemas(), "physical terms, one table each"),
    "diagnostics": Table({"lyapunov": lyapunov.SCHEMA, "viscosity": viscosity.SCHEMA},
                         "measurements beyond the conserved quantities, each made only when listed (lyapunov: "
                         "book 6.8; viscosity: book 6.13)"),
}


# ---- cross-key checks -------------------------------------------------------------------------------

def check(scene):
    """Cross-key validation, before any computation: the box and its walls, the material, each listed effect,
    the time and its limits, the initial state."""
    check_boundaries(scene)
    if scene.material.eos == "power_difference" and scene.material.n <= scene.material.m:
        raise SceneError(f"key 'material.n' = {scene.material.n!r}: must exceed material.m = {scene.material.m!r}")
    check_effects(scene)
    t = scene.time
    if (t.steps > 0) == (t.t_end > 0):
        raise SceneError(f"key 'time.steps' = {t.steps!r}, 'time.t_end' = {t.t_end!r}: give exactly one, > 0")
    lyapunov.check(scene, steps_of(scene))
    viscosity.check(scene, steps_of(scene))
    check_limits(scene, steps_of(scene))  # memory, time step and length, before any particle is placed
    check_initial(scene)


# ---- the run ------------------------------------------------------------------------------------

def steps_of(scene) -> int:
    t = scene.time
    return t.steps or int(round(t.t_end / t.dt))


#: what the right-hand side carries from one step to the next besides the state y, kept in every checkpoint and
#: snapshot: the particles failed at the last evaluation, the mirrors' reflection energy, and a projectile's
#: reference neighbour counts (spam/projectile.py; taken at the first observation, so a resumed run needs them);
#: an effect unit with running totals adds its own through `carried()` and `carry(saved)` (the 7.7 walls)
CARRIED = ("failed", "reflection_energy", "count0")


def run(scene, out_dir=None, progress=True, state_factory=initial_state, solver_name="spam",
        resume: bool = False) -> Result:
    """Integrate the scene; `state_factory(scene) -> (y0, model, rates)` lets molecular dynamics (and starts from
    another solver's state) share the loop. `resume`: continue from the checkpoint in `out_dir`. The result
    carries `.state`, `.model` and `.rates` of the end (`stored` reads a finished run back the same way)."""
    y, model, rates = state_factory(scene)
    dt, n_steps = scene.time.dt, steps_of(scene)
    step = INTEGRATORS[scene.time.integrator]
    result = Result(solver_name, scene, out_dir, resolution=_resolution(scene, model, dt, n_steps))
    clock = {"t": 0.0, "y": y}
    first, saved = restore(result, model, rates, clock, out_dir) if resume else (0, {})
    twin = _twin(scene, state_factory, clock["y"], step, dt, saved)

    def checkpoint(n):
        twin_kept = {} if twin is None else {**twin.carried(), **kept(twin.model, twin.rates)}
        result.write_checkpoint(n, {"y": clock["y"], "time": clock["t"], **kept(model, rates),
                                    **{f"{TWIN}{k}": v for k, v in twin_kept.items()}})

    def advance():  # time, state and twin change together, so that an interrupt saves a consistent set
        t_new = clock["t"] + dt
        y_new = rates.post_step(step(rates, clock["y"], clock["t"], dt), t_new)
        if twin is not None:
            twin.advance(y_new, t_new)
        clock["t"], clock["y"] = t_new, y_new

    def observe():
        fields = rates.evaluate(clock["y"], clock["t"], with_energies=True)
        clock["fields"] = fields
        extra = {"lyapunov_exponent": twin.running()} if twin is not None else {}
        return {"time": clock["t"], **diagnostics(model, fields), **extra}

    def state():
        return {"y": clock["y"].copy(), "time": clock["t"]}

    def save(n, tag, st):
        mesh, arrays = particle_mesh(rates, model, st["y"], st["time"])
        result.snapshot(n, st["time"], mesh=mesh, arrays={**arrays, **carried(model, rates)}, tag=tag)

    out = scene.output
    run_steps(result, Stepper(advance, observe, lambda: health(clock["fields"]), state, save,
                              clock=lambda: clock["t"], checkpoint=checkpoint),
              Schedule(n_steps, out.every, out.snapshots, out.checkpoint_every, 60.0 * out.checkpoint_minutes,
                       first_step=first, progress=progress, label=scene.name))
    result.final = {k: v[-1] for k, v in result.series.items()}
    if twin is not None:
        result.final["lyapunov"] = twin.summary()
    if "viscosity" in scene.diagnostics:
        result.final["viscosity"] = viscosity.measure(result.series, scene.boundaries.shear_rate,
                                                      scene.diagnostics.viscosity)
    result.counters = counters(rates, model, result.wall_seconds)
    result.state, result.model, result.rates = clock["y"], model, rates
    result.sampler = ParticleSampler(rates, clock["y"], clock["t"])
    result.write()
    return result


def _resolution(scene, model, dt: float, steps: int) -> dict:
    """What a result records of its resolution: N, h, dt and the steps, the fixed wall particles, the kernel."""
    out = {"N": model.n_mobile, "h": model.h, "dt": dt, "steps": steps}
    if model.frozen:
        out["wall_particles"] = model.frozen
    if "resolution" in scene:
        out["kernel"] = scene.resolution.kernel
    return out


#: the prefix of the Lyapunov twin's arrays in a checkpoint
TWIN = "twin."


def _twin(scene, state_factory, y, step, dt, saved: dict):
    """The Lyapunov twin of a scene that lists `[diagnostics.lyapunov]` (a second trajectory with its own
    right-hand side [book 6.8]), continued from the checkpoint's arrays `saved` when they hold one; else None."""
    if "lyapunov" not in scene.diagnostics:
        return None
    _, model, rates = state_factory(scene)
    twin = lyapunov.Twin(scene.diagnostics.lyapunov, y.copy(), model, rates, step, dt)
    own = {k[len(TWIN):]: v for k, v in saved.items() if k.startswith(TWIN)}
    if own:
        twin.carry(own)
        resume_kept(model, rates, own)
    return twin


def restore(result, model, rates, clock, out_dir) -> tuple[int, dict]:
    """Continue from the checkpoint in out_dir: the state, the time and what the right-hand side carries between
    steps; returns the step to continue after and the checkpoint's arrays."""
    first, saved = result.restore(out_dir)
    clock["t"], clock["y"] = float(saved["time"]), saved["y"]
    resume_kept(model, rates, saved)
    return first, saved


def kept(model, rates) -> dict:
    """What a checkpoint keeps of a right-hand side: what it carries between steps (`carried`) and, where it
    keeps a neighbour table, that table's last build (not every rates class keeps one: molecular dynamics)."""
    skin = rates.skin_checkpoint() if hasattr(rates, "skin_checkpoint") else {}
    return {**carried(model, rates), **skin}


def resume_kept(model, rates, saved: dict):
    """Give a right-hand side back what `kept` saved."""
    carry(model, rates, saved)
    if hasattr(rates, "resume_skin"):
        rates.resume_skin(saved)


def carried(model, rates) -> dict:
    """What `rates` and the effect units carry between steps (CARRIED, and `<effect>.<key>` of their `carried()`),
    as the arrays a checkpoint or snapshot keeps."""
    own = {f"{e.name}.{k}": v for e in model.effects if hasattr(e, "carried") for k, v in e.carried().items()}
    return {**{name: getattr(rates, name) for name in CARRIED if getattr(rates, name, None) is not None}, **own}


def carry(model, rates, saved: dict):
    """Give `rates` and the effect units what they carried between steps (CARRIED, `carried()`), from the arrays
    of a checkpoint or snapshot."""
    for name in CARRIED:
        if name in saved:
            setattr(rates, name, saved[name] if saved[name].ndim else float(saved[name]))
    for effect in model.effects:
        own = {k.split(".", 1)[1]: v for k, v in saved.items() if k.startswith(f"{effect.name}.")}
        if own and hasattr(effect, "carry"):
            effect.carry(own)


def stored(scene, folder, state_factory=initial_state) -> Result:
    """The finished run of `scene` in `folder` read back, with the `.state`, `.model`, `.rates` and sampler of its
    end as `run` leaves them: the last snapshot's state, the right-hand side rebuilt with what it carried."""
    result = Result.read(folder, scene)
    _, model, rates = state_factory(scene)
    end = result.snapshot_arrays(-1)
    carry(model, rates, end)
    result.state, result.model, result.rates = end["y"], model, rates
    result.sampler = ParticleSampler(rates, end["y"], float(end["time"]))
    return result


def particle_mesh(rates, model, y, t):
    """The particles at state y as a meshio vertex mesh with their fields (velocity, energy, density, pressure,
    temperature, stress, plastic strain), and the arrays of the snapshot's npz."""
    import meshio

    f = rates.evaluate(y, t)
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
    return mesh, {"x": f["x"], "v": f["v"], "y": y}


def counters(rates, model, wall_seconds: float) -> dict:
    """The passes run, the fields allocated, and the throughput: the fluid's particle-updates (fixed wall
    particles are overhead) per second."""
    updates = rates.calls["evaluations"] * model.n_mobile
    return {"passes": dict(rates.calls), "allocated": sorted(rates.allocated), "particle_updates": updates,
            "particle_updates_per_second": updates / max(wall_seconds, 1e-12)}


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
