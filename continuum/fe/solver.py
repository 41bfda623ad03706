"""`fe` solver: scene -> explicit Lagrangian plane-strain FE run -> Result (book 9.2 tension, 9.10 penetration).

Scene sections read like the problem: domain and mesh, end boundaries, material and EOS, initial state,
resolution, time, output, the optional rigid projectile, and the effects (plasticity, jaumann, failure,
artificial_viscosity, hourglass, body_force_windows). An effect the scene does not list is not computed.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from spam.core.guards import require_stable_dt
from spam.core.result import Result, Schedule, Stepper, deferred_interrupts, run_steps
from spam.core.scene.schema import Key, SceneError, Table, checkpoint_minutes, in_range, non_negative, positive, \
    scene_meta
from spam.core.solids.plasticity import RULES
from continuum.fe import forces
from continuum.fe.contact import RigidDisc
from continuum.fe.eos import EOS
from continuum.fe.loads import EndVelocity, end_nodes
from spam.core.loads import WINDOWS_SCHEMA, BodyForceWindows
from continuum.fe.mesh import discretise, from_file, rectangle, tapered_bar
from continuum.fe.model import Body, Material
from continuum.fe.output import render, state_arrays, to_meshio

EFFECTS = {
    "plasticity": {
        "yield_stress": Key(float, doc="yield stress Y in the convention of `rule`", check=positive),
        "rule": Key(str, "longitudinal_2d", "yield invariant (spam.core.solids.plasticity)", choices=tuple(RULES)),
    },
    "jaumann": {},
    "tensile_failure": {
        "stress": Key(float, math.inf, "erode an element whose mean stress (s_xx+s_yy)/2 reaches this",
                      check=positive),
        "plastic_strain": Key(float, math.inf, "erode an element whose plastic strain (W_p / Y) reaches this",
                              check=positive),
    },
    "artificial_viscosity": {
        "linear": Key(float, 0.06, "linear coefficient c_L of q = rho l (c_Q^2 l div v^2 - c_L c div v)",
                      check=non_negative),
        "quadratic": Key(float, 1.2, "quadratic coefficient c_Q", check=non_negative),
    },
    "hourglass": {
        "coefficient": Key(float, 0.1, "Flanagan-Belytschko viscous hourglass coefficient (reduced quads)",
                           check=positive),
    },
    "body_force_windows": WINDOWS_SCHEMA,
}

SCHEMA = {
    "scene": scene_meta("fe"),
    "domain": {
        "dimension": Key(int, 2, "space dimension (plane strain)", choices=(2,)),
        "lower": Key(list, doc="[x0, y0] of the body's box", length=2, item=float),
        "upper": Key(list, doc="[x1, y1] of the body's box", length=2, item=float),
    },
    "boundaries": {
        "ends": Key(str, "free", "x-ends of the body", choices=("free", "velocity")),
        "end_speed": Key(float, 0.0, "each end moves outward at this speed (ends = 'velocity')", check=non_negative),
        "ramp_time": Key(float, 0.0, "end speed grows linearly from 0 over this time", check=non_negative),
    },
    "material": {
        "eos": Key(str, "linear", "mean-stress equation of state (continuum.fe.eos)", choices=tuple(EOS)),
        "density": Key(float, 1.0, "stress-free density rho0", check=positive),
        "lambda": Key(float, 1.0, "Lame constant lambda", check=non_negative),
        "eta": Key(float, 1.0, "shear modulus eta = G", check=positive),
        "bulk_modulus": Key(float, 0.0, "EOS bulk modulus; 0 = from the Lame constants", check=non_negative),
        "m": Key(float, 4.0, "(m, n) cold curve exponent m (book 9.10)", check=positive),
        "n": Key(float, 8.0, "(m, n) cold curve exponent n > m", check=positive),
    },
    "initial": {
        "shape": Key(str, "box", "body shape: the box, the tapered bar of book 9.5, or a mesh file",
                     choices=("box", "tapered_bar", "file")),
        "mesh_file": Key(str, "", "mesh file read by meshio when shape = 'file'"),
        "velocity": Key(list, [0.0, 0.0], "initial body velocity", length=2, item=float),
        "zero_momentum": Key(bool, False, "give the body the velocity that makes total momentum zero (book 9.9)"),
    },
    "resolution": {
        "nx": Key(int, doc="elements along x", check=positive),
        "ny": Key(int, doc="elements along y", check=positive),
        "element": Key(str, "quad", "element type", choices=("quad", "tri")),
        "quadrature": Key(str, "full", "quads: full 2x2 Gauss, or reduced 1 point (needs hourglass)",
                          choices=("full", "reduced")),
    },
    "time": {
        "t_end": Key(float, doc="end time", check=positive),
        "dt": Key(float, 0.0, "time step; 0 = courant * stable step", check=non_negative),
        "courant": Key(float, 0.5, "fraction of the stable step", check=in_range(0.01, 1.0)),
        "unchecked_dt": Key(bool, False, "run a given dt even when it exceeds the Courant limit of the initial mesh"),
        "integrator": Key(str, "central_difference", "time integrator", choices=("central_difference",)),
    },
    "output": {
        "snapshots": Key(int, 4, "field snapshots (VTU + npz) besides the first and last", check=non_negative),
        "observations": Key(int, 400, "time-series records over the run", check=positive),
        "render": Key(bool, False, "write a pyvista PNG of the plastic strain with every snapshot"),
        "checkpoint_minutes": checkpoint_minutes(),
    },
    "projectile": {
        "present": Key(bool, False, "a rigid disc hits the body"),
        "radius": Key(float, 1.0, "disc radius", check=positive),
        "density": Key(float, 1.0, "disc density (mass = density pi R^2)", check=positive),
        "centre": Key(list, [0.0, 0.0], "initial disc centre", length=2, item=float),
        "velocity": Key(list, [0.0, 0.0], "initial disc velocity", length=2, item=float),
        "penalty": Key(float, 10.0, "contact stiffness in units of the P-wave modulus lambda + 2 eta",
                       check=positive),
    },
    "effects": Table(EFFECTS, "physical terms; unlisted terms are not computed"),
}


def check(scene):
    """Cross-key checks, before any work."""
    d, ini, fx = scene.domain, scene.initial, scene.effects
    if not (d.upper[0] > d.lower[0] and d.upper[1] > d.lower[1]):
        raise SceneError(f"key 'domain.upper' = {d.upper!r}: expected each component > domain.lower {d.lower!r}")
    if ini.shape == "file" and not Path(ini.mesh_file).is_file():
        raise SceneError(f"key 'initial.mesh_file' = {ini.mesh_file!r}: expected an existing mesh file "
                         "(shape = 'file')")
    if scene.boundaries.ends == "velocity" and scene.boundaries.end_speed <= 0:
        raise SceneError("key 'boundaries.end_speed' = 0.0: expected a value > 0 when boundaries.ends = 'velocity'")
    if scene.material.eos == "cold_mn" and scene.material.n <= scene.material.m:
        raise SceneError(f"key 'material.n' = {scene.material.n!r}: expected n > material.m = {scene.material.m!r}")
    if "tensile_failure" in fx and math.isfinite(fx.tensile_failure.plastic_strain) and "plasticity" not in fx:
        raise SceneError("key 'effects.tensile_failure.plastic_strain' needs effects.plasticity "
                         "(no plastic strain without it)")
    if scene.resolution.quadrature == "reduced" and scene.resolution.element == "tri":
        raise SceneError("key 'resolution.quadrature' = 'reduced': expected 'full' for triangles (already 1 point)")


def material_of(scene) -> Material:
    m, fx = scene.material, scene.effects
    kwargs = dict(density=m.density, lam=m["lambda"], eta=m.eta, eos=m.eos, bulk_modulus=m.bulk_modulus,
                  m=m.m, n=m.n, jaumann="jaumann" in fx)
    if "plasticity" in fx:
        kwargs.update(yield_stress=fx.plasticity.yield_stress, rule=fx.plasticity.rule)
    if "tensile_failure" in fx:
        kwargs.update(fail_tension=fx.tensile_failure.stress, fail_plastic_strain=fx.tensile_failure.plastic_strain)
    if "artificial_viscosity" in fx:
        kwargs.update(av_linear=fx.artificial_viscosity.linear, av_quadratic=fx.artificial_viscosity.quadratic)
    if "hourglass" in fx:
        kwargs.update(hourglass=fx.hourglass.coefficient)
    return Material(**kwargs)


def build_mesh(scene):
    d, ini, r = scene.domain, scene.initial, scene.resolution
    if ini.shape == "file":
        return from_file(ini.mesh_file)
    make = tapered_bar if ini.shape == "tapered_bar" else rectangle
    return make(d.lower, d.upper, r.nx, r.ny, r.element)


def build_body(scene) -> Body:
    """The body, its loads and projectile as the scene describes them."""
    disc = discretise(build_mesh(scene), scene.resolution.quadrature)
    material = material_of(scene)
    x0 = disc.mesh.p.T
    d, b = scene.domain, scene.boundaries
    end_velocity = None
    if b.ends == "velocity":
        dx = (d.upper[0] - d.lower[0]) / scene.resolution.nx
        left, right = end_nodes(x0, 1e-6 * dx)
        end_velocity = EndVelocity(left, right, b.end_speed, b.ramp_time)
    windows = None
    if "body_force_windows" in scene.effects:
        w = scene.effects.body_force_windows
        windows = BodyForceWindows(d.upper[0] - d.lower[0], 0.5 * (d.upper[0] + d.lower[0]), w.peak, w.t_max,
                                   w.reading)
    projectile = None
    velocity = np.tile(np.asarray(scene.initial.velocity, dtype=float), (len(x0), 1))
    if scene.projectile.present:
        p = scene.projectile
        projectile = RigidDisc(radius=p.radius, mass=p.density * math.pi * p.radius ** 2,
                               stiffness=p.penalty * material.longitudinal_modulus,
                               centre=np.asarray(p.centre, dtype=float), velocity=np.asarray(p.velocity, dtype=float))
    body = Body(disc, material, courant=scene.time.courant, dt=scene.time.dt, end_velocity=end_velocity,
                windows=windows, projectile=projectile, velocity=velocity)
    if scene.time.dt > 0:
        require_stable_dt(scene.time.dt, {"Courant": (body.stable_dt(), "min over the elements of l_e / c_e, the "
                                                                       "P-wave speed, with the ball's contact spring")},
                          scene.time.unchecked_dt)
    if scene.initial.zero_momentum and projectile is not None:
        body.v[:] = -projectile.mass * projectile.velocity / body.mass.sum()
        body.energy0 = body.energy_sum()
    return body


class Probes:
    """Scene observables: tension (centre-section stress, neck width, overall strain) and penetration (ball)."""

    def __init__(self, body: Body, scene):
        self.body = body
        d = scene.domain
        self.length0 = d.upper[0] - d.lower[0]
        self.xc = 0.5 * (d.upper[0] + d.lower[0])
        dx = self.length0 / scene.resolution.nx
        centroid0 = body.x0[body.t_conn].mean(axis=1)
        self.centre_elements = np.flatnonzero(np.abs(centroid0[:, 0] - self.xc) < 0.5 * dx + 1e-9)
        self.centre_nodes = np.flatnonzero(np.abs(body.x0[:, 0] - self.xc) < 0.5 * dx + 1e-9)
        self.width0 = np.ptp(body.x0[self.centre_nodes, 1])
        self.mass0 = body.mass.sum()

    def tension(self) -> dict:
        b = self.body
        if b.end_velocity is not None:
            left, right = b.end_velocity.left, b.end_velocity.right
            length = b.x[right, 0].mean() - b.x[left, 0].mean()
        else:
            length = np.ptp(b.x[:, 0])
        live = self.centre_elements[b.alive[self.centre_elements].astype(bool)]
        sxx = float(np.mean(b.diag[live, forces.D_SXX])) if live.size else 0.0
        width = float(np.ptp(b.x[self.centre_nodes, 1]))
        return {"strain": length / self.length0 - 1.0, "centre_stress": sxx,
                "engineering_stress": b.end_force / self.width0, "neck_width": width,
                "eroded_mass": b.eroded_mass, "plastic_strain_max": float(b.diag[:, forces.D_PLASTIC_STRAIN].max())}

    def penetration(self) -> dict:
        b = self.body
        ball = b.projectile
        attached = np.zeros(len(b.x), dtype=bool)
        attached[b.t_conn[b.alive.astype(bool)].ravel()] = True
        u = b.x[:, 1] - b.x0[:, 1]
        com = float(np.sum(b.mass * u) / self.mass0)
        sign = -1.0 if ball.velocity[1] <= 0 or ball.centre[1] > b.x0[:, 1].mean() else 1.0
        deflection = float(np.max(sign * (u[attached] - com))) if attached.any() else 0.0
        return {"ball_vx": float(ball.velocity[0]), "ball_vy": float(ball.velocity[1]),
                "ball_y": float(ball.centre[1]), "deflection": deflection, "eroded_mass": b.eroded_mass,
                "contact_force": float(np.hypot(*ball.force))}


def run(scene, out_dir=None, progress=True, resume: bool = False) -> Result:
    """Integrate the scene, one record per macro step; `resume`: continue from the checkpoint in `out_dir`, to the
    same result as the run never stopped (an interrupt waits for the end of its macro step)."""
    body = build_body(scene)
    t_end = scene.time.t_end
    n_steps = scene.output.observations  # one record per macro step; each takes many Courant-limited steps
    probes = Probes(body, scene)
    result = Result("fe", scene, out_dir, resolution={
        "nx": scene.resolution.nx, "ny": scene.resolution.ny, "elements": len(body.t_conn),
        "nodes": len(body.x), "element": scene.resolution.element, "quadrature": scene.resolution.quadrature,
        "dt_initial": body.dt})
    snapshot_every = n_steps // (scene.output.snapshots + 1) if scene.output.snapshots else 0

    def observe():
        e = body.energies()
        row = {"time": body.time, **e}
        row.update(probes.tension() if body.projectile is None else probes.penetration())
        return row

    def save(step, tag, arrays):
        if out_dir is None:
            result.snapshot(step, body.time, arrays=arrays, tag=tag)
            return
        entry = result.snapshot(step, body.time, mesh=to_meshio(body), arrays=arrays, tag=tag)
        if scene.output.render:
            name = Path(entry["vtu"]).with_suffix(".png").name
            entry["png"] = str(Path("fields") / name)
            render(body, Path(out_dir) / entry["png"], title=f"{scene.name}  t = {body.time:.4g}")

    first = 0
    if resume:
        first, saved = result.restore(out_dir)
        body.resume(saved)
    targets = iter(np.linspace(0.0, t_end, n_steps + 1)[1 + first:])

    def advance():
        with deferred_interrupts():
            body.advance_to(next(targets))

    stepper = Stepper(advance, observe, body.health, lambda: state_arrays(body), save, clock=lambda: body.time,
                      checkpoint=lambda step: result.write_checkpoint(step, body.checkpoint()))
    run_steps(result, stepper, Schedule(n_steps, 1, snapshot_every, first_step=first, progress=progress,
                                        checkpoint_seconds=60.0 * scene.output.checkpoint_minutes, label=scene.name))
    result.final = {k: v[-1] for k, v in result.series.items() if k != "step"}
    scale = max(np.max(np.abs(result.array("external_work"))), body.energy0, 1e-300)
    result.final["energy_error_relative"] = float(np.max(np.abs(result.array("energy_error"))) / scale)
    if body.first_erosion is not None:
        result.final.update(dict(zip(("first_void_time", "first_void_x", "first_void_y"), body.first_erosion)))
    result.counters = {"element_updates": int(body.steps * len(body.t_conn)), "steps": body.steps}
    if body.projectile is not None:
        perforated = _perforated(body)
        result.final["residual_velocity"] = float(np.hypot(*body.projectile.velocity)) if perforated else 0.0
        result.final["perforated"] = float(perforated)
        result.final["max_deflection"] = float(np.max(result.array("deflection")))
    result.write()
    return result


def _perforated(body) -> bool:
    """The disc has left the plate: wholly beyond the plate's far surface (moved with the body's centre of mass)
    and still moving away (`spam.core.perforation.perforated`, shared with the particle methods)."""
    from spam.core.perforation import perforated

    ball = body.projectile
    direction = 1.0 if ball.velocity[1] > 0 else -1.0
    far = direction * np.max(direction * body.x0[:, 1])
    shift = float(np.sum(body.mass * (body.x[:, 1] - body.x0[:, 1])) / body.mass.sum())
    return perforated(float(ball.centre[1]), ball.radius, direction, far, shift)


def table(result) -> list[dict]:
    keys = ["time", "strain", "centre_stress", "neck_width", "ball_vy", "residual_velocity", "perforated",
            "max_deflection", "eroded_mass", "first_void_time", "first_void_x", "first_void_y", "plastic_strain_max", "energy_error_relative"]
    return [{"quantity": k, "value": result.final[k]} for k in keys if k in result.final]
