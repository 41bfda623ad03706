"""Scene -> result for the Eulerian finite-difference Rayleigh-Benard solver (book 2.12; SPEC B.6).

`spamcv run data/scenes/book-2.12-rayleigh-benard-periodic.toml` goes through `run`. The scene reads like the problem:
domain, wall temperatures, side walls, transport (effects), initial rolls, resolution, time stepping.
"""

from __future__ import annotations

import numpy as np

from continuum.fd import initial
from continuum.fd.grid import Grid
from continuum.fd.model import BUDGET, BUDGET_TERMS, C_P, C_V, Model
from continuum.fd.rk4 import rk4_step
from continuum.fd.steady import SteadyStateDetector
from spam.core.guards import require_memory, require_stable_dt
from spam.core.result import Result, Schedule, Stepper, run_steps
from spam.core.scene.schema import Key, SceneError, Table, checkpoint_minutes, in_range, non_negative, positive, \
    scene_meta

_WALL = {
    "velocity": Key(str, "no_slip", "velocity condition on the wall", choices=("no_slip",)),
    "temperature": Key(float, doc="wall temperature (book 2.12: 1.5 bottom, 0.5 top)", check=positive),
}

SCHEMA = {
    "scene": scene_meta("fd"),
    "domain": {
        "dimension": Key(int, 2, "space dimension", choices=(2,)),
        "lower": Key(list, [0.0, 0.0], "lower-left corner [x0, y0]", length=2, item=float),
        "upper": Key(list, doc="upper-right corner [x1, y1]", length=2, item=float),
    },
    "boundaries": {
        "bottom": dict(_WALL),
        "top": dict(_WALL),
        "sides": {
            "type": Key(str, "periodic", "side boundaries", choices=("periodic", "rigid")),
            "thermal": Key(str, "insulated", "rigid sides: zero normal heat flux, or T held linear between the "
                                             "wall temperatures", choices=("insulated", "conducting")),
        },
    },
    "material": {
        "eos": Key(str, "ideal_gas", "equation of state: P = rho e, e = k T, k = 1, c_v = 1 (2D)",
                   choices=("ideal_gas",)),
    },
    "initial": {
        "velocity": Key(str, "two_roll", "initial roll pattern (book 2.12; four_roll for Figure 6.1)",
                        choices=initial.ROLLS),
        "amplitude": Key(float, 0.05, "initial velocity amplitude (the book gives none)", check=non_negative),
        "temperature": Key(str, "linear", "initial temperature between the walls", choices=("linear",)),
        "density": Key(str, "uniform", "uniform, or in discrete hydrostatic balance with the initial T",
                       choices=("uniform", "hydrostatic")),
        "mean_density": Key(float, 1.0, "mean density (book: 1)", check=positive),
    },
    "resolution": {
        "nx": Key(int, doc="zones across", check=positive),
        "ny": Key(int, doc="zones up", check=positive),
    },
    "time": {
        "t_end": Key(float, doc="end time (or earlier at steady state)", check=positive),
        "dt": Key((float, str), "auto", "time step, or 'auto' = safety x min(acoustic, diffusive RK4 limit)"),
        "safety": Key(float, 0.8, "fraction of the stable step used when dt = 'auto'", check=in_range(1e-3, 1.0)),
        "unchecked_dt": Key(bool, False, "run a given dt even when it exceeds the acoustic or diffusive RK4 limit "
                                         "of the initial state"),
        "integrator": Key(str, "rk4", "time integrator (book 1.3)", choices=("rk4",)),
        "steady_tolerance": Key(float, 1e-4, "relative band for KE and both Nusselt numbers over the window",
                                check=positive),
        "steady_window": Key(float, 500.0, "time window of the steady-state test", check=positive),
        "stop_at_steady": Key(bool, True, "stop when steady"),
    },
    "output": {
        "observe_interval": Key(float, 10.0, "time between time-series samples", check=positive),
        "snapshot_interval": Key(float, 0.0, "time between field snapshots (0: first and last only)",
                                 check=non_negative),
        "checkpoint_minutes": checkpoint_minutes(),
    },
    "effects": Table({
        "viscosity": {
            "nu": Key(float, None, "kinematic viscosity, eta = rho nu (book 2.12)", check=positive),
            "eta": Key(float, None, "constant shear viscosity (lambda = -eta)", check=positive),
        },
        "heat_conduction": {
            "D_T": Key(float, None, "thermal diffusivity, kappa = rho c_v D_T (book 2.12)", check=positive),
            "kappa": Key(float, None, "constant heat conductivity", check=positive),
        },
        "gravity": {
            "g": Key(list, doc="gravitational acceleration [gx, gy]", length=2, item=float),
        },
        "heat_source": {
            "q": Key(float, doc="uniform heat per unit volume and time (not in the book: the size of SPAM's energy "
                                "leak, for python -m comparisons.diagnose --grid-sensitivity)", check=positive),
        },
    }, doc="physical terms; a term not listed is not computed"),
}


#: memory per zone: the state, the RK4 stages, fluxes and diagnostics (a short 800 x 400 run peaks below this)
BYTES_PER_ZONE = 600


def check(scene) -> None:
    """Cross-key checks, before any computation."""
    d = scene.domain
    width, height = d.upper[0] - d.lower[0], d.upper[1] - d.lower[1]
    if width <= 0 or height <= 0:
        raise SceneError(f"key 'domain.upper' = {d.upper!r}: expected a corner above and right of domain.lower "
                         f"{d.lower!r}")
    dx, dy = width / scene.resolution.nx, height / scene.resolution.ny
    if not np.isclose(dx, dy, rtol=1e-9):
        raise SceneError(f"keys 'resolution.nx', 'resolution.ny' = {scene.resolution.nx}, {scene.resolution.ny}: "
                         f"expected square zones (book 2.12, dx = dy); got dx = {dx:.6g}, dy = {dy:.6g}")
    if scene.resolution.nx < 3 or scene.resolution.ny < 2:
        raise SceneError(f"key 'resolution' = {scene.resolution.raw()!r}: expected nx >= 3 and ny >= 2")
    nx, ny = scene.resolution.nx, scene.resolution.ny
    require_memory(BYTES_PER_ZONE * nx * ny, f"the grid's {nx} x {ny} zones")
    effects = scene.effects
    for name, a, b in (("viscosity", "nu", "eta"), ("heat_conduction", "D_T", "kappa")):
        if name in effects and (effects[name][a] is None) == (effects[name][b] is None):
            raise SceneError(f"key 'effects.{name}' = {effects[name].raw()!r}: expected exactly one of '{a}', '{b}'")
    dt = scene.time.dt
    if (isinstance(dt, str) and dt != "auto") or (not isinstance(dt, str) and not dt > 0):
        raise SceneError(f"key 'time.dt' = {dt!r}: expected 'auto' or a number > 0")


def build(scene) -> tuple[Model, np.ndarray, dict]:
    """Model, initial state vector and the scene's dimensionless numbers."""
    d, b, fx = scene.domain, scene.boundaries, scene.effects
    grid = Grid(scene.resolution.nx, scene.resolution.ny, tuple(d.lower), tuple(d.upper),
                b.sides.type == "periodic")
    visc = fx.get("viscosity")
    cond = fx.get("heat_conduction")
    gravity = tuple(fx["gravity"].g) if "gravity" in fx else (0.0, 0.0)
    model = Model(grid, nu=visc.nu if visc else None, eta=visc.eta if visc else None,
                  diffusivity=cond.D_T if cond else None, kappa=cond.kappa if cond else None,
                  gravity=gravity, side_conducting=b.sides.thermal == "conducting",
                  heat_source=fx["heat_source"].q if "heat_source" in fx else 0.0)
    ini = scene.initial
    e = initial.linear_temperature(grid, b.bottom.temperature, b.top.temperature) * C_V
    vx, vy = initial.roll_velocity(grid, ini.velocity, ini.amplitude)
    rho = (initial.uniform_density(grid, ini.mean_density) if ini.density == "uniform"
           else initial.hydrostatic_density(grid, e, gravity[1], ini.mean_density))
    return model, model.pack(rho, vx, vy, e), numbers(scene, model)


def numbers(scene, model: Model) -> dict:
    """Book's nominal Rayleigh number and the superadiabatic (Spiegel-Veronis) one (book 2.12; SPEC B.6.12)."""
    b, rho = scene.boundaries, scene.initial.mean_density
    dT = b.bottom.temperature - b.top.temperature
    t_mean = 0.5 * (b.bottom.temperature + b.top.temperature)
    H = model.grid.height
    g = abs(model.gravity[1])
    nu = model.nu if model.nu is not None else (model.eta / rho if model.eta is not None else 0.0)
    D = model.diffusivity if model.diffusivity is not None else (
        model.kappa / (rho * C_V) if model.kappa is not None else 0.0)
    kappa = rho * C_V * D
    dT_ad = g * H / C_P
    ra = g * H ** 3 * dT / (t_mean * nu * D) if nu * D > 0 else float("inf")
    d_eff = D * C_V / C_P
    ra_eff = g * (dT - dT_ad) * H ** 3 / (t_mean * nu * d_eff) if nu * D > 0 else float("inf")
    return {"rayleigh_book": ra, "rayleigh_superadiabatic": ra_eff, "prandtl_superadiabatic": nu / d_eff if D else 0,
            "delta_T": dT, "delta_T_adiabatic": dT_ad, "conduction_flux": kappa * dT / H, "T_mean": t_mean}


def superadiabatic_nusselt(nu_raw: float, nums: dict) -> float:
    """Nu_sup = (Nu_raw Delta T - Delta T_ad) / (Delta T - Delta T_ad) (SPEC B.6.12)."""
    dT, dT_ad = nums["delta_T"], nums["delta_T_adiabatic"]
    return (nu_raw * dT - dT_ad) / (dT - dT_ad) if dT != dT_ad else float("nan")


def node_sampler(model, y):
    """points -> {velocity_x, velocity_y, temperature}: the grid's bilinear interpolation of the state y."""
    _, vx, vy, e, _ = model.split(y)

    def sample(points) -> dict:
        return {"velocity_x": model.grid.interpolate(vx, points), "velocity_y": model.grid.interpolate(vy, points),
                "temperature": model.grid.interpolate(e, points)}

    return sample


def run(scene, out_dir=None, progress=True, state=None, resume: bool = False) -> Result:
    """Integrate the scene to t_end or to the steady state; `state` (a state vector) overrides the initial state;
    `resume`: continue from the checkpoint in `out_dir`, to the same result as the run never stopped.

    The result also carries `.state` (the final state vector) and `.model` (for cross-checks and plots).
    """
    model, y0, nums = build(scene)
    if state is not None:
        y0 = np.array(state, dtype=float)
        y0[model.size - BUDGET:] = 0.0
    dt = _time_step(scene, model, y0)
    n_steps = int(np.ceil(scene.time.t_end / dt - 1e-9))
    observe_every = max(1, int(round(scene.output.observe_interval / dt)))
    snapshot_every = int(round(scene.output.snapshot_interval / dt)) if scene.output.snapshot_interval else 0
    g = model.grid
    result = Result("fd", scene, out_dir, resolution={"nx": g.nx, "ny": g.ny, "dx": g.dx, "dt": dt})
    result.counters.update({"dt_limits": model.stable_dt(y0), "zones": g.nx * g.ny})
    clock = {"t": 0.0, "step": 0, "y": y0.copy(), "energy0": _energy(model, y0)}
    detector = SteadyStateDetector(("kinetic_energy", "nusselt_bottom", "nusselt_top"), scene.time.steady_tolerance,
                                   scene.time.steady_window)
    first = _restore(result, clock, detector, out_dir, dt) if resume else 0

    def advance():  # state, step and time change together, so that an interrupt saves a consistent set
        y = rk4_step(model.rates, clock["y"], clock["t"], dt)
        clock.update(y=y, step=clock["step"] + 1, t=(clock["step"] + 1) * dt)

    def observe():
        d = model.diagnostics(clock["y"], nums["conduction_flux"])
        change = _energy(model, clock["y"]) - clock["energy0"]
        row = {"time": clock["t"], **d,
               "energy_change": change, "energy_budget_residual": change - sum(d[k] for k in BUDGET_TERMS)}
        detector.update(clock["t"], row)
        return row

    def save(step, tag, st):
        _snapshot(result, model, st["y"], st["t"], step, tag)

    def checkpoint(step):
        result.write_checkpoint(step, {"y": clock["y"], "time": clock["t"], "energy0": clock["energy0"]})

    stepper = Stepper(advance, observe, lambda: health(model, clock["y"]),
                      lambda: {"y": clock["y"].copy(), "t": clock["t"]}, save, clock=lambda: clock["t"],
                      stop=lambda: "steady" if detector.reached_at is not None and scene.time.stop_at_steady else None,
                      checkpoint=checkpoint)
    run_steps(result, stepper, Schedule(n_steps, observe_every, snapshot_every, first_step=first,
                                        checkpoint_seconds=60.0 * scene.output.checkpoint_minutes,
                                        progress=progress, label=f"fd {scene.name}"))
    result.final = _final(result, nums, detector, clock, model, dt)
    result.state, result.model, result.sampler = clock["y"], model, node_sampler(model, clock["y"])
    if result.out_dir is not None:
        from continuum.fd.plots import plot_fields

        plot_fields(model, clock["y"], result.out_dir / "fields" / "final.png",
                    f"{scene.name}: t = {clock['t']:.0f}, KE = {result.final['kinetic_energy']:.3g}")
    result.write()
    return result


def _time_step(scene, model: Model, y0) -> float:
    """The scene's dt, or `safety` times the smallest RK4 limit of the initial state; a given dt above a limit is
    refused unless `time.unchecked_dt`."""
    limits, tm = model.stable_dt(y0), scene.time
    dt = tm.safety * min(limits.values()) if tm.dt == "auto" else float(tm.dt)
    require_stable_dt(dt, {k: (v, f"the RK4 {k} limit of the initial state, SPEC A.13.4") for k, v in limits.items()},
                      tm.unchecked_dt)
    return dt


def _restore(result, clock, detector, out_dir, dt) -> int:
    """Continue from the checkpoint in out_dir: the state, its step and the initial energy the budget counts
    from; the steady-state test is fed the restored series again. Returns the step to continue after."""
    first, saved = result.restore(out_dir)
    clock.update(step=first, t=first * dt, y=saved["y"], energy0=float(saved["energy0"]))
    series = result.series
    for i, t in enumerate(series["time"]):
        detector.update(t, {name: series[name][i] for name in detector.names})
    return first


def health(model: Model, y) -> str | None:
    """None while the state y is physical; otherwise what went wrong and in which zone or at which node."""
    rho, vx, vy, e, _ = model.split(y)
    if not np.all(np.isfinite(y)):
        return "non-finite field values"
    if rho.min() <= 0:
        j, i = np.unravel_index(np.argmin(rho), rho.shape)
        return f"negative density {rho.min():.3g} in zone (row {j}, column {i})"
    if e.min() <= 0:
        j, i = np.unravel_index(np.argmin(e), e.shape)
        return f"negative temperature {e.min():.3g} at node (row {j}, column {i})"
    return None


def _energy(model: Model, y) -> float:
    """Internal plus kinetic energy, sum over zones of rho (e + v^2/2) dA (zone e and v^2: four-node averages)."""
    rho, vx, vy, e, _ = model.split(y)
    g = model.grid
    return float(np.sum(rho * g.zone_average(C_V * e + 0.5 * (vx ** 2 + vy ** 2)))) * g.dx * g.dy


def _snapshot(result: Result, model: Model, y, t, step, tag):
    rho, vx, vy, e, _ = model.split(y)
    zone = model.zone_fields(y)
    mesh = model.grid.mesh(
        {"velocity": np.stack([vx, vy, np.zeros_like(vx)], axis=-1), "temperature": e / C_V},
        {"density": rho, **{k: v for k, v in zone.items()}})
    result.snapshot(step, t, mesh=mesh, arrays={"y": y, "rho": rho, "vx": vx, "vy": vy, "e": e}, tag=tag)


def _final(result: Result, nums: dict, detector: SteadyStateDetector, clock: dict, model: Model, dt: float) -> dict:
    s = result.series
    last = {k: v[-1] for k, v in s.items()}
    heat = max(abs(last["budget_heat_y_lower"]), 1e-300)
    nu_b, nu_t = last["nusselt_bottom"], last["nusselt_top"]
    return {
        "time": clock["t"],
        "steps": clock["step"],
        "dt": dt,
        "steady": detector.reached_at is not None,
        "steady_at": detector.reached_at if detector.reached_at is not None else float("nan"),
        "kinetic_energy": last["kinetic_energy"],
        "nusselt_bottom": nu_b,
        "nusselt_top": nu_t,
        "nusselt_mean": 0.5 * (nu_b + nu_t),
        "nusselt_superadiabatic": superadiabatic_nusselt(0.5 * (nu_b + nu_t), nums),
        "max_speed": last["max_speed"],
        "mass_relative_drift": (last["mass"] - s["mass"][0]) / s["mass"][0],
        "energy_budget_residual": last["energy_budget_residual"],
        "energy_budget_relative": last["energy_budget_residual"] / heat,
        **nums,
    }


def table(result: Result) -> list[dict]:
    """Rows printed by `spamcv run`."""
    f = result.final
    keys = ("time", "steady", "kinetic_energy", "nusselt_bottom", "nusselt_top", "nusselt_superadiabatic",
            "max_speed", "mass_relative_drift", "energy_budget_relative", "rayleigh_book", "rayleigh_superadiabatic")
    return [{"quantity": k, "value": float(f[k])} for k in keys if k in f]
