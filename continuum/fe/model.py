"""Explicit central-difference Lagrangian dynamics of one plane-strain body (lumped mass, geometry updated each step).

    a^n = (f_int^n + f_ext^n + f_contact^n) / M
    v^{n+1/2} = v^{n-1/2} + (dt_{n-1/2} + dt_{n+1/2})/2 a^n   (half a step at n = 0; prescribed velocities
                                                                 overwrite their components)
    x^{n+1}   = x^n + dt v^{n+1/2}
    f_int^{n+1} from element stresses updated with v^{n+1/2} (continuum.fe.forces)
dt = courant * min_e l_e / c_e, refreshed every few steps as the mesh deforms (unless the scene fixes dt).

Energy bookkeeping (issue 4): kinetic + stored elastic + plastic + artificial-viscous + hourglass dissipation
+ eroded + contact penalty - external work stays at its initial value; `energy_error` is the departure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from continuum.fe import forces
from continuum.fe.contact import RigidDisc
from continuum.fe.eos import EOS
from continuum.fe.loads import EndVelocity
from spam.core.loads import BodyForceWindows
from continuum.fe.mesh import Discretisation, lumped_mass, node_element_index
from spam.core.solids.plasticity import RULES, VON_MISES_PLANE_STRAIN


@dataclass(frozen=True)
class Material:
    """Elastic-plastic solid: Lame constants, mean-stress EOS, yield rule, failure thresholds (book 2.7-2.9, 9.10)."""

    density: float = 1.0
    lam: float = 1.0
    eta: float = 1.0
    eos: str = "linear"
    bulk_modulus: float = 0.0  # 0: from the Lame constants (lambda + eta in 2D, lambda + 2 eta/3 for von Mises)
    m: float = 4.0
    n: float = 8.0
    yield_stress: float = np.inf  # inf: elastic
    rule: str = "longitudinal_2d"
    jaumann: bool = True
    av_linear: float = 0.0
    av_quadratic: float = 0.0
    hourglass: float = 0.0
    fail_tension: float = np.inf
    fail_plastic_strain: float = np.inf

    @property
    def dim(self) -> int:
        return 3 if RULES[self.rule] == VON_MISES_PLANE_STRAIN else 2

    @property
    def bulk(self) -> float:
        if self.bulk_modulus > 0:
            return self.bulk_modulus
        return self.lam + self.eta if self.dim == 2 else self.lam + 2.0 * self.eta / 3.0

    @property
    def longitudinal_modulus(self) -> float:
        """P-wave modulus at rest: B + 2 (d - 1) eta / d (= lambda + 2 eta with the Lame bulk modulus)."""
        return self.bulk + 2.0 * (self.dim - 1) / self.dim * self.eta

    def parameters(self) -> np.ndarray:
        par = np.zeros(forces.N_PAR)
        par[forces.RHO0] = self.density
        par[forces.ETA] = self.eta
        par[forces.BULK] = self.bulk
        par[forces.EOS_KIND] = EOS[self.eos]
        par[forces.EOS_M] = self.m
        par[forces.EOS_N] = self.n
        par[forces.YIELD] = self.yield_stress if np.isfinite(self.yield_stress) else 1.0
        par[forces.RULE] = RULES[self.rule]
        par[forces.PLASTIC] = float(np.isfinite(self.yield_stress))
        par[forces.JAUMANN] = float(self.jaumann)
        par[forces.AV_LINEAR] = self.av_linear
        par[forces.AV_QUADRATIC] = self.av_quadratic
        par[forces.HOURGLASS] = self.hourglass
        par[forces.FAIL_TENSION] = self.fail_tension
        par[forces.FAIL_STRAIN] = self.fail_plastic_strain
        return par


def characteristic_lengths(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Per element: area / longest diagonal (quads) or area / longest edge (triangles); the CFL length."""
    p = x[t.T]  # (ne, nen, 2)
    cross = p[:, :, 0] * np.roll(p[:, :, 1], -1, axis=1) - np.roll(p[:, :, 0], -1, axis=1) * p[:, :, 1]
    area = 0.5 * cross.sum(axis=1)
    if t.shape[0] == 4:
        span = np.maximum(np.linalg.norm(p[:, 2] - p[:, 0], axis=1), np.linalg.norm(p[:, 3] - p[:, 1], axis=1))
    else:
        span = np.linalg.norm(p - np.roll(p, -1, axis=1), axis=2).max(axis=1)
    return area / span


class Body:
    """State and time step of one deformable body, optionally loaded and hit by a rigid disc."""

    def __init__(self, disc: Discretisation, material: Material, courant: float = 0.5, dt: float = 0.0,
                 end_velocity: EndVelocity | None = None, windows: BodyForceWindows | None = None,
                 projectile: RigidDisc | None = None, velocity: np.ndarray | None = None):
        self.disc, self.material = disc, material
        self.t_conn = np.ascontiguousarray(disc.mesh.t.T, dtype=np.int64)  # (ne, nen)
        self.x0 = np.ascontiguousarray(disc.mesh.p.T, dtype=float)
        self.x = self.x0.copy()
        nn, ne, nq = len(self.x), len(self.t_conn), len(disc.weights)
        self.v = np.zeros((nn, 2)) if velocity is None else np.array(velocity, dtype=float)
        self.mass = lumped_mass(disc, material.density)
        area_q = self._point_areas()
        self.area0_e = area_q.sum(axis=1)
        self.mass_e = material.density * self.area0_e
        self.node_start, self.node_entries = node_element_index(disc.mesh.t, nn)
        self.par = material.parameters()
        self.s = np.zeros((ne, nq, 4))
        self.eps_p = np.zeros((ne, nq))
        self.elastic_work = np.zeros(ne)
        self.q_visc = np.zeros(ne)
        self.alive = np.ones(ne, dtype=np.uint8)
        self.fe = np.zeros((ne, self.t_conn.shape[1], 2))
        self.diag = np.zeros((ne, forces.N_DIAG))
        self.scratch = forces.scratch_for(ne, nq, self.t_conn.shape[1])
        self.f_int = np.zeros((nn, 2))
        self.end_velocity, self.windows, self.projectile = end_velocity, windows, projectile
        self.courant = courant
        self.adaptive = dt <= 0
        self.dt = dt if dt > 0 else courant * self.stable_dt()
        self.dt_prev = 0.0
        self.time, self.steps = 0.0, 0
        self.totals = dict.fromkeys(("plastic", "viscous", "hourglass", "eroded", "external_work"), 0.0)
        self.eroded_mass = 0.0
        self.first_erosion = None  # (time, x, y) of the first eroded element: where and when a void forms
        self.end_force = 0.0  # mean of the axial reaction forces pulling the two ends
        self.penalty = 0.0
        self._update(0.0)  # stresses are zero: initial forces and diagnostics
        self.energy0 = self.energy_sum()

    def _point_areas(self) -> np.ndarray:
        p = self.x0[self.t_conn]  # (ne, nen, 2)
        jac = np.einsum("eia,qib->eqab", p, self.disc.dndxi)
        det = jac[..., 0, 0] * jac[..., 1, 1] - jac[..., 0, 1] * jac[..., 1, 0]
        return det * self.disc.weights[None, :]

    # -- time step --------------------------------------------------------------------------------------------
    def stable_dt(self) -> float:
        """Courant limit min_e l_e / c_e at the current configuration (P-wave speed; contact spring included)."""
        length = characteristic_lengths(self.x, self.t_conn.T)[self.alive.astype(bool)]
        c = np.sqrt(self.material.longitudinal_modulus / self.material.density)
        dt = float(length.min() / c) if length.size else np.inf
        if self.projectile is not None:
            dt = min(dt, 2.0 / np.sqrt(self.projectile.stiffness / self.mass.min()))
        return dt

    @property
    def elements(self) -> tuple:
        """The read-only element data of forces.element_forces: (conn, dndxi, wq, mass_e, area0_e, par)."""
        return self.t_conn, self.disc.dndxi, self.disc.weights, self.mass_e, self.area0_e, self.par

    def _update(self, dt: float):
        forces.element_forces((self.x, self.v, dt), self.elements, self.s, self.eps_p, self.elastic_work, self.q_visc,
                              self.alive, self.fe, self.diag, self.scratch)
        forces.gather_forces(self.fe, self.node_start, self.node_entries, self.f_int)
        d = self.diag
        self.totals["plastic"] += d[:, forces.D_PLASTIC].sum()
        self.totals["viscous"] += d[:, forces.D_VISCOUS].sum()
        self.totals["hourglass"] += d[:, forces.D_HOURGLASS].sum()
        newly = d[:, forces.D_ERODED] > 0
        if newly.any():
            if self.first_erosion is None:
                e = int(np.flatnonzero(newly)[0])
                self.first_erosion = (self.time, *self.x[self.t_conn[e]].mean(axis=0))
            self.totals["eroded"] += d[newly, forces.D_ERODED].sum()
            self.eroded_mass += self.mass_e[newly].sum()

    def advance_to(self, t_target: float, refresh: int = 20):
        """Central-difference steps up to t_target, the step re-limited by the Courant condition every `refresh`."""
        while self.time < t_target * (1.0 - 1e-12):
            if self.adaptive and self.steps % refresh == 0:
                self.dt = self.courant * self.stable_dt()
            self.advance(min(self.dt, t_target - self.time))

    def advance(self, dt: float | None = None):
        """One central-difference step of length dt (default self.dt); variable steps use the mean interval."""
        dt = self.dt if dt is None else dt
        h = 0.5 * (self.dt_prev + dt)  # v^{n-1/2} -> v^{n+1/2}; half a step at n = 0 (dt_prev = 0)
        self.dt_prev = dt
        force = self.f_int.copy()
        external = np.zeros_like(force)
        if self.windows is not None:
            external[:, 0] = self.mass * self.windows.acceleration(self.x0[:, 0], self.time)
        if self.projectile is not None:
            contact, _ = self.projectile.contact_forces(self.x)
            force += contact
            ball = self.projectile
            v_ball = ball.velocity + h * ball.force / ball.mass
            ball.centre = ball.centre + dt * v_ball
            ball.velocity = v_ball
        force += external
        v_old = self.v
        v_new = v_old + h * force / self.mass[:, None]
        if self.end_velocity is not None:
            bc = self.end_velocity
            speed = bc.vx(self.time + 0.5 * dt)
            v_free = v_new.copy()
            v_new[bc.left, 0] = -speed
            v_new[bc.right, 0] = speed
            reaction = self.mass[:, None] * (v_new - v_free) / h
            self.end_force = float(reaction[bc.right, 0].sum() - reaction[bc.left, 0].sum()) / 2.0
            external += reaction
        self.totals["external_work"] += h * float(np.sum(external * 0.5 * (v_old + v_new)))
        self.v = v_new
        self.x = self.x + dt * v_new
        self.time += dt
        self.steps += 1
        self._update(dt)
        if self.projectile is not None:
            _, self.penalty = self.projectile.contact_forces(self.x)

    # -- checkpoints ------------------------------------------------------------------------------------------
    #: what a step reads and writes besides the mesh, the material and the loads' fixed data
    STATE = ("x", "v", "s", "eps_p", "elastic_work", "q_visc", "alive", "diag", "f_int", "dt", "dt_prev", "time",
             "steps", "eroded_mass", "end_force", "penalty")

    def checkpoint(self) -> dict:
        """The body's state as the arrays of a checkpoint: `resume` continues from it bit for bit."""
        arrays = {name: np.asarray(getattr(self, name)) for name in self.STATE}
        arrays.update({f"totals.{k}": np.float64(v) for k, v in self.totals.items()})
        if self.first_erosion is not None:
            arrays["first_erosion"] = np.array(self.first_erosion)
        if self.projectile is not None:
            arrays.update({f"ball.{k}": getattr(self.projectile, k) for k in ("centre", "velocity", "force")})
        return arrays

    def resume(self, saved: dict):
        for name in self.STATE:
            setattr(self, name, saved[name].copy() if saved[name].ndim else saved[name].item())
        self.totals = {k: float(saved[f"totals.{k}"]) for k in self.totals}
        self.first_erosion = tuple(saved["first_erosion"].tolist()) if "first_erosion" in saved else None
        if self.projectile is not None:
            for k in ("centre", "velocity", "force"):
                setattr(self.projectile, k, saved[f"ball.{k}"].copy())

    # -- diagnostics --------------------------------------------------------------------------------------------
    def kinetic_energy(self) -> float:
        return 0.5 * float(np.sum(self.mass[:, None] * self.v ** 2))

    def stored_energy(self) -> float:
        return float(self.diag[self.alive.astype(bool), forces.D_STORED].sum())

    def energy_sum(self) -> float:
        """Everything that should stay constant: all energies minus the work done on the body from outside."""
        ball = self.projectile.kinetic_energy() if self.projectile is not None else 0.0
        t = self.totals
        return (self.kinetic_energy() + ball + self.stored_energy() + self.penalty + t["plastic"] + t["viscous"]
                + t["hourglass"] + t["eroded"] - t["external_work"])

    def energies(self) -> dict:
        ball = self.projectile.kinetic_energy() if self.projectile is not None else 0.0
        e = {"kinetic_energy": self.kinetic_energy(), "ball_kinetic_energy": ball,
             "stored_energy": self.stored_energy(), "contact_energy": self.penalty, **self.totals}
        e["energy_error"] = self.energy_sum() - self.energy0
        return e

    def health(self) -> str | None:
        if not np.all(np.isfinite(self.x)):
            return "non-finite node positions"
        bad = (self.diag[:, forces.D_INVERTED] > 0) & self.alive.astype(bool)
        if bad.any():
            e = int(np.flatnonzero(bad)[0])
            return f"element {e} inverted (det J <= 0) at centroid {self.x[self.t_conn[e]].mean(axis=0).round(3).tolist()}"
        if self.dt_prev > self.stable_dt():
            return f"Courant limit broken: dt = {self.dt_prev:.4g} > stable {self.stable_dt():.4g} (mesh compressed)"
        return None
