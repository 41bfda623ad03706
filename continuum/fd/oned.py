"""Scene -> result for the 1D examples of chapter 2: periodic heat conduction (2.10) and Lagrangian sound (2.11).

Solver name "fd1d" (registered in `comparisons.solvers`). A scene with [effects.heat_conduction] and eos = "rigid"
is the heat problem; eos = "rho_squared_half" (P = rho^2/2) is sound, optionally with [effects.artificial_viscosity].
"""

from __future__ import annotations

import numpy as np

from continuum.fd import heat1d, sound1d
from spam.core.result import Result
from spam.core.scene.schema import Key, SceneError, Table, positive, scene_meta

SCHEMA = {
    "scene": scene_meta("fd1d"),
    "domain": {
        "dimension": Key(int, 1, "space dimension", choices=(1,)),
        "lower": Key(list, [-5.0], "left end", length=1, item=float),
        "upper": Key(list, [5.0], "right end", length=1, item=float),
    },
    "boundaries": {"type": Key(str, "periodic", "boundary", choices=("periodic",))},
    "material": {"eos": Key(str, doc="'rigid' (pure conduction, book 2.10) or P = rho^2/2 (book 2.11)",
                            choices=("rigid", "rho_squared_half")),
                 "printed_motion_equation": Key(bool, True, "sound: keep the printed 1/rho_i (SPEC B.5)")},
    "initial": {"amplitude": Key(float, 1.0, "heat: T amplitude of sin(2 pi x/10); sound: velocity amplitude",
                                 check=positive)},
    "resolution": {"n": Key(int, 10, "nodes / elements", check=positive)},
    "time": {"dt": Key(float, doc="time step", check=positive), "t_end": Key(float, doc="end time", check=positive),
             "integrator": Key(str, "rk4", "time integrator", choices=("rk4",))},
    "output": {"observe_interval": Key(float, 1.0, "time between samples", check=positive)},
    "effects": Table({
        "heat_conduction": {"D_T": Key(float, 1.0, "diffusivity", check=positive),
                            "form": Key(str, "between", "heat flux between or at the nodes", choices=heat1d.FORMS)},
        "artificial_viscosity": {"form": Key(str, "pairwise", "pairwise or one-sided (book 2.11)",
                                             choices=sound1d.VISCOSITIES[1:])},
    }),
}


def check(scene) -> None:
    width = scene.domain.upper[0] - scene.domain.lower[0]
    if not np.isclose(width, heat1d.LENGTH):
        raise SceneError(f"keys 'domain.lower', 'domain.upper' = {scene.domain.lower}, {scene.domain.upper}: "
                         f"expected the book's periodic box of length {heat1d.LENGTH:g}")
    heat = scene.material.eos == "rigid"
    if heat != ("heat_conduction" in scene.effects):
        raise SceneError(f"key 'material.eos' = {scene.material.eos!r}: 'rigid' goes with [effects.heat_conduction] "
                         f"(book 2.10), 'rho_squared_half' without it (book 2.11)")
    if heat and "artificial_viscosity" in scene.effects:
        raise SceneError("key 'effects.artificial_viscosity': expected only with eos = 'rho_squared_half'")


def run(scene, out_dir=None, progress=True) -> Result:
    """Integrate with RK4 and record amplitude, even-odd content and energy; final: breakdown or decay time."""
    n, dt, t_end = scene.resolution.n, scene.time.dt, scene.time.t_end
    steps = int(round(t_end / dt))
    every = max(1, int(round(scene.output.observe_interval / dt)))
    result = Result("fd1d", scene, out_dir, resolution={"n": n, "dt": dt})
    if scene.material.eos == "rigid":
        hc = scene.effects.heat_conduction
        T = heat1d.integrate(scene.initial.amplitude * heat1d.fundamental(n), hc.form, dt, steps, hc.D_T)
        alternating = (-1.0) ** np.arange(n)
        for k in range(0, steps + 1, every):
            if np.all(np.isfinite(T[k])):
                dev = T[k] - T[k].mean()
                result.record({"time": k * dt, "amplitude": np.max(np.abs(dev)),
                               "even_odd": abs(dev @ alternating) / n})
        a = result.array("amplitude")
        result.final = {"stable": bool(np.all(np.isfinite(T[-1])) and a[-1] <= a[0]),
                        "amplitude_final": a[-1], "decay_time_continuum": heat1d.continuum_decay_time(hc.D_T)}
    else:
        visc = scene.effects.artificial_viscosity.form if "artificial_viscosity" in scene.effects else "none"
        r = sound1d.integrate(scene.initial.amplitude, dt, t_end, visc, n, scene.material.printed_motion_equation)
        y = r["y"][::every]
        for t, eo, e, v in zip(r["t"][::every], sound1d.even_odd_amplitude(y), sound1d.energy(y),
                               np.abs(y[:, n:]).max(axis=1)):
            result.record({"time": t, "max_speed": v, "even_odd": eo, "energy": e})
        result.final = {"stable": bool(np.isnan(r["breakdown_time"])), "breakdown_time": r["breakdown_time"],
                        "even_odd_max": float(result.array("even_odd").max())}
    result.status = "finished"
    result.write()
    return result
