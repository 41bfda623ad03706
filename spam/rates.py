"""The SPAM right-hand side dy/dt = f(y, t), assembled from the scene's effects [book 4.3 rhs order].

State layout: y has one row per particle, columns x (D), v (D), then e (ideal gas only) and rho (continuity
density only). One evaluation:

1. wrap periodic coordinates, add images (mirror or sheared-periodic ghosts), build the neighbour table;
2. density by summation (or from the state);
3. gradient pass, only for the fields the listed effects need (grad v, grad T, rho_dot, <v>);
4. constitutive step on particles and images: P from the equation of state, stress, heat flux;
5. force pass: acceleration and energy rate;
6. body terms: gravity, damping, the sheared-box (SLLOD) correction.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from spam import density_potentials, eos, passes
from spam.boundaries import Ghosts, reflect_walls, wrap_sheared
from spam.model import Model
from spam.neighbours import CellList, wrap
from spam.core.solids.stress import deviator_rate, yield_and_fail
from spam.gradient_correction import correction_matrices, kernel_moments
from spam.pair_forms import pair_forms
from spam.threads import threads_for
from spam.verlet import Skin, compact

EMPTY1 = np.zeros(0)
EMPTY2 = np.zeros((0, 0))
EMPTY3 = np.zeros((0, 0, 0))

#: fixed wall particles fill this many smoothing lengths beyond the wall (the solver's layers are 2 h thick)
FIXED_LAYER_REACH = 3.0


class Rates:
    """f(y, t) for one model; also the per-particle fields behind the diagnostics (`fields`)."""

    def __init__(self, model: Model):
        self.m = model
        D, b = model.dim, model.boundaries
        self.D = D
        self.col_e = 2 * D if model.evolves_energy else -1
        self.col_rho = 2 * D + (1 if model.evolves_energy else 0) if model.continuity else -1
        self.col_s = 2 * D + (self.col_e >= 0) + (self.col_rho >= 0) if model.elastic_eta > 0 else -1
        # equivalent plastic strain, changed only by the radial return after each step [book 9.10 failure rule]
        self.col_ep = self.col_s + 2 if self.col_s >= 0 and model.yield_stress > 0 else -1
        self.ncomp = 2 * D + (self.col_e >= 0) + (self.col_rho >= 0) + (2 if self.col_s >= 0 else 0) + \
            (self.col_ep >= 0)
        self.failed = np.zeros(0, dtype=np.bool_)  # particles that failed in tension at the last evaluation
        self.periodic = b.periodic
        self.any_periodic = bool(self.periodic.any())
        self.length = np.where(self.periodic, b.length, 1.0)
        fixed = np.array([k == "fixed" for k in b.kinds])
        reach = np.where(fixed, FIXED_LAYER_REACH * model.h, 0.0)  # room for the fixed wall particles
        # the Verlet skin (spam/verlet.py): none in a sheared box, whose images slide; within half a periodic box
        half_box = np.where(self.periodic, 0.5 * b.length, np.inf).min()
        skin = 0.0 if b.sheared else max(0.0, min(model.skin * model.h, half_box - model.h))
        self.skin = Skin(skin, self.periodic, self.length)
        self.cells = CellList(D, model.h + skin, b.lower - reach, b.upper + reach, self.periodic)
        self.walled = any(k in ("mirror", "fixed") for k in b.kinds) and not b.sheared
        self.ghosts = Ghosts(b, model.h + skin) if b.has_ghosts else None
        self._twin_built = None  # the images' numbering at the last build of the table
        self.within = (np.zeros((0, 0), dtype=np.int32), np.zeros(0, dtype=np.int32))  # its pairs within h
        self.shear_rate = b.shear_rate if b.sheared else 0.0
        self.reflecting_axes = np.array([a for a in range(D) if b.kinds[a] == "reflecting"], dtype=np.int64)
        self.y_centre = 0.5 * (b.lower[1] + b.upper[1]) if b.sheared else 0.0
        self.has = set(model.effects)
        self.tensor = ("viscosity" in self.has and not model.viscosity_pair) or "elasticity" in self.has
        self.reflection_energy = 0.0  # energy added by particles reflected at mirrors, summed over the run
        self.calls = Counter()  # pass name -> number of calls
        self.allocated = set()  # names of intermediate fields ever allocated

    # -- boundaries --------------------------------------------------------------------------------
    def positions(self, y: np.ndarray, t: float) -> np.ndarray:
        """Positions mapped into the box (periodic wrap, sheared-box crossing), as a new array."""
        b, D = self.m.boundaries, self.D
        x = wrap(y[:, :D], b.lower, self.periodic, self.length) if self.any_periodic else y[:, :D].copy()
        if b.sheared:
            wrap_sheared(x, b.lower, b.upper, b.shear_rate * b.length[1] * t)
        return x

    def post_step(self, y: np.ndarray, t: float) -> np.ndarray:
        """After a full step: keep positions in the box, return particles that crossed a mirror, apply the
        reflecting walls [book 5.2, 5.4; SPEC A.13.1]."""
        D = self.D
        y[:, :D] = self.positions(y, t)
        if self.col_s >= 0:  # perfectly plastic yield and tensile failure of the stress deviator [book 9.7, 9.13]
            m = self.m
            s = np.ascontiguousarray(y[:, self.col_s:self.col_s + 2])
            failed = self.failed if self.failed.size == y.shape[0] else np.zeros(y.shape[0], dtype=np.bool_)
            eps_p = y[:, self.col_ep].copy() if self.col_ep >= 0 else EMPTY1
            yield_and_fail(s, failed, m.yield_stress, m.yield_rule, m.elastic_eta, eps_p)
            y[:, self.col_s:self.col_s + 2] = s
            if self.col_ep >= 0:
                y[:, self.col_ep] = eps_p
            if self.col_rho >= 0:
                y[failed, self.col_rho] = m.failure_density
        if self.ghosts is not None:
            x, v = y[:, :D].copy(), y[:, D:2 * D].copy()
            self.ghosts.bounce(x, v)
            # the energy a reflection adds (kinetic, and gravitational from the position jump) [book 5.10 budget]
            m = self.m.mass[:, None]
            jump = 0.5 * float((m * (v * v - y[:, D:2 * D] ** 2)).sum())
            if self.m.gravity is not None:
                jump -= float((m * (x - y[:, :D]) * self.m.gravity).sum())
            self.reflection_energy += jump
            y[:, :D], y[:, D:2 * D] = x, v
        if self.reflecting_axes.size:
            b = self.m.boundaries
            reflect_walls(y[:, :D], y[:, D:2 * D], self.reflecting_axes, b.lower, b.upper)
        return y

    # -- helpers ---------------------------------------------------------------------------------
    def _extend(self, how, values):
        if self.ghosts is None:
            return values
        return getattr(self.ghosts, how)(values)

    def _viscosities(self, rho_all):
        """(eta, lambda) at every point: lambda = -eta in 2D and -2 eta/3 in 3D unless given, 0 in 1D [book 2.5]."""
        m, D = self.m, self.D
        eta = np.ascontiguousarray(np.broadcast_to(m.eta if m.eta > 0 else m.nu * rho_all, rho_all.shape))
        if D == 1:
            return eta, np.zeros(rho_all.size)
        lam = np.full(rho_all.size, m.lambda_) if m.lambda_ is not None else (-eta if D == 2 else -2.0 * eta / 3.0)
        return eta, lam

    def _conductivity(self, rho_all):
        """kappa at every point (kappa, or rho c_v D_T)."""
        m = self.m
        return np.ascontiguousarray(np.broadcast_to(m.kappa if m.kappa > 0 else m.D_T * m.cv * rho_all,
                                                    rho_all.shape))

    def _field(self, name, shape):
        self.allocated.add(name)
        return np.empty(shape)

    # -- the right-hand side ------------------------------------------------------------------
    def evaluate(self, y, t, with_energies=False, summed_density=False):
        """All per-particle fields at state y, time t (dict); the rates are under 'dy'.
        `summed_density` sums the density even when the scene integrates the continuity equation."""
        with threads_for(y.shape[0]):
            return self._evaluate(y, t, with_energies, summed_density)

    def _evaluate(self, y: np.ndarray, t: float, with_energies: bool = False, summed_density: bool = False):
        m, D, N = self.m, self.D, y.shape[0]
        x = self.positions(y, t)
        v = np.ascontiguousarray(y[:, D:2 * D])
        # a build of the images elsewhere (comparisons sample fields through them) renumbers them: rebuild too
        rebuild = self.skin.stale(x) or (self.ghosts is not None and self.ghosts.count and
                                         self.ghosts.twin is not self._twin_built)
        if self.ghosts is not None:
            gx = self.ghosts.build(x, t) if rebuild else self.ghosts.move(x)
            X = np.concatenate([x, gx])
            ghost_mirror = self.ghosts.is_mirror
        else:
            X = np.ascontiguousarray(x)
            ghost_mirror = np.zeros(0, dtype=np.bool_)
        if rebuild:
            nb, count = self.cells.build(X, N)
            self.skin.built(x)
            self._twin_built = self.ghosts.twin if self.ghosts is not None else None
            self.calls["neighbours"] += 1
        else:
            nb, count = self.cells.neighbours, self.cells.count
        if self.skin.skin > 0.0:  # the pairs within h
            if self.within[0].shape != nb.shape:
                self.within = (np.empty_like(nb), np.empty_like(count))
            compact(X, nb, count, m.h, self.periodic, self.length, *self.within)
            nb, count = self.within
        mass = self._extend("scalar", m.mass)
        geometry = (m.kernel, m.norm, m.h, self.periodic, self.length)
        # the wall each boundary point stands for, for the walls' energy budget [book 5.10]
        source = m.boundaries.boundary_class(X, N - m.frozen, N) if with_energies and self.walled else None

        if m.continuity and not summed_density:
            rho = y[:, self.col_rho].copy()
        else:
            rho = np.empty(N)
            passes.density(X, mass, nb, count, m.kernel, m.norm, m.h, self.periodic, self.length, rho)
            self.calls["density"] += 1
        rho_all = self._extend("scalar", rho)
        v_all = self._extend("velocity", v)

        e_state = y[:, self.col_e] if self.col_e >= 0 else np.zeros(N)
        if m.evolves_energy:
            T = (m.gamma - 1.0) * e_state
            T_all = self._extend("temperature", T)
            e_all = T_all / (m.gamma - 1.0)
        else:
            T = T_all = None
            e_all = np.zeros(rho_all.size)

        # gradient pass: only the fields some listed effect needs
        needs = set(m.needs) | ({"div_v"} if m.continuity else set())
        grad_v = self._field("grad_v", (N, D, D)) if "grad_v" in needs else EMPTY3
        grad_T = self._field("grad_T", (N, D)) if "grad_T" in needs else EMPTY2
        rho_dot = self._field("rho_dot", N) if "div_v" in needs else EMPTY1
        v_avg = self._field("v_average", (N, D)) if "v_average" in needs else EMPTY2
        if grad_v.size or grad_T.size or rho_dot.size or v_avg.size:
            passes.gradients(X, v_all, T_all if T_all is not None else EMPTY1, rho_all, mass, nb, count,
                             m.kernel, m.norm, m.h, self.periodic, self.length, self.shear_rate,
                             grad_v, grad_T, rho_dot, v_avg)
            self.calls["gradients"] += 1

        # constitutive step on particles and images
        M = rho_all.size
        P, e_int, sound = np.empty(M), np.empty(M), np.empty(M)
        eos.evaluate(m.eos_kind, m.eos_params, rho_all, e_all, P, e_int, sound)
        if m.hydrostatic_images and self.ghosts is not None and not m.boundaries.sheared:
            P = self.ghosts.hydrostatic_pressure(P[:N], rho, x, gx, m.gravity)
        if "pressure" not in self.has:
            P_force = np.zeros(M)
        else:
            P_force = P.copy()
        if m.tensile_stress > 0:  # tensile failure: no stress where the mean stress -P exceeds it [book 9.13]
            broken = -P > m.tensile_stress
            if m.failure_strain > 0:  # and where the plastic strain exceeds its limit (permanent)
                broken |= self._extend("scalar", y[:, self.col_ep]) > m.failure_strain
            P_force[broken] = 0.0
            self.failed = broken[:N]
        if m.av_form == "particle":
            div_v = self._extend("scalar", -rho_dot / rho)
            compress = np.minimum(div_v, 0.0)
            P_force += rho_all * (m.av_linear * m.h * sound * (-compress) + m.av_quadratic * m.h**2 * compress**2)
        P_pair, pair_heat = EMPTY1, EMPTY2
        if m.pressure_difference:  # the pressure acts through the pair forms, not the symmetric stress
            P_pair, P_force = P_force, np.zeros(M)
        inv_rho2 = 1.0 / (rho_all * rho_all)
        if self.tensor:
            sigma = -P_force[:, None, None] * np.eye(D)
            if "viscosity" in self.has and not m.viscosity_pair:
                gv = self._extend("velocity_gradient", grad_v)
                eta, lam = self._viscosities(rho_all)
                div = np.trace(gv, axis1=1, axis2=2)
                sigma = sigma + (np.asarray(lam) * div)[:, None, None] * np.eye(D) + \
                    eta[:, None, None] * (gv + gv.transpose(0, 2, 1))
            if self.col_s >= 0:  # the elastic-plastic deviator, zero where the material failed [book 9.7, 9.13]
                s_all = self._extend("deviator", np.ascontiguousarray(y[:, self.col_s:self.col_s + 2]))
                if m.tensile_stress > 0:
                    s_all[broken] = 0.0
                sigma[:, 0, 0] += s_all[:, 0]
                sigma[:, 1, 1] -= s_all[:, 0]
                sigma[:, 0, 1] += s_all[:, 1]
                sigma[:, 1, 0] += s_all[:, 1]
            s_tensor = np.ascontiguousarray(sigma * inv_rho2[:, None, None])
            s_iso = EMPTY1
            self.allocated.add("stress")
        else:
            s_tensor = EMPTY3
            s_iso = -P_force / (rho_all * rho_all)  # division keeps P = rho^2/2 exactly -1/2 (book 3.11)
        if "heat_conduction" in self.has and not m.conduction_pair:
            gT = self._extend("temperature_gradient", grad_T)
            Q = -self._conductivity(rho_all)[:, None] * gT
            q = np.ascontiguousarray(Q * inv_rho2[:, None])
            self.allocated.add("heat_flux")
        else:
            q = EMPTY2

        # force pass
        acc = np.empty((N, D))
        e_dot = np.empty(N) if m.evolves_energy else EMPTY1
        core_e = np.empty(N) if with_energies and m.core_eps else EMPTY1
        mirror_e = np.empty(N) if with_energies and m.core_eps else EMPTY1
        virial = np.empty((N, D, D)) if with_energies else EMPTY3
        pair_av = m.av_form == "pair"
        art_R = m.art_epsilon * np.maximum(-P, 0.0) * inv_rho2 if m.art_epsilon else EMPTY1
        passes.forces(X, v_all, mass, rho_all, s_iso, s_tensor, q, sound, nb, count, m.kernel, m.norm, m.h,
                      self.periodic, self.length, self.shear_rate,
                      m.av_linear if pair_av else 0.0, m.av_quadratic if pair_av else 0.0,
                      m.core_eps, m.core_sigma, ghost_mirror, art_R, m.art_n, m.art_w,
                      acc, e_dot, core_e, mirror_e, virial)
        self.calls["forces"] += 1
        if m.pressure_difference or m.viscosity_pair or m.conduction_pair:  # the pair forms (spam/pair_forms.py)
            if m.viscosity_pair:
                eta, lam = self._viscosities(rho_all)
                shear, normal = eta - lam, (D + 2) * (lam + eta)
            else:
                shear = normal = EMPTY1
            kappa = self._conductivity(rho_all) if m.conduction_pair else EMPTY1
            account = source is not None
            pair_heat, pair_work = (np.empty((N, 2 * D)), np.empty((N, 2 * D))) if account else (EMPTY2, EMPTY2)
            correction = EMPTY3
            if m.pressure_correction:  # L_i = M_i^-1, first-order consistent pair gradients
                first, correction = self._field("first_moments", (N, D, D)), self._field("correction", (N, D, D))
                kernel_moments(X, mass, rho_all, nb, count, *geometry, EMPTY2, first)
                correction_matrices(first, correction)
                self.calls["gradient_correction"] += 1
            pair_forms(X, v_all, T_all if T_all is not None else EMPTY1, mass, rho_all, P_pair, correction,
                       m.pressure_conservative, shear, normal, kappa, nb, count, *geometry, self.shear_rate,
                       source if account else EMPTY1.astype(np.int64), acc, e_dot, pair_heat, pair_work)
            self.calls["pair_forms"] += 1
        if "torque_correction" in self.has and s_tensor.size:  # cancel the pair forces' torque [book 8.9]
            torque, magnitude = np.empty(N), np.empty(N)
            args = (X, mass, s_tensor, nb, count, m.kernel, m.norm, m.h, self.periodic, self.length)
            passes.pair_torques(*args, torque, magnitude)
            total = magnitude.sum()
            if total > 0.0:
                passes.torque_correction(*args, torque.sum() / total, acc)
            self.calls["torque_correction"] += 1

        gradient_e = EMPTY1
        if m.surface_c or m.curvature_c:  # the density-derivative potentials [book 8.2, 5.7]
            grad_rho = self._field("grad_rho", (N, D)) if m.surface_c else EMPTY2
            curvature = self._field("curvature", (N, 2)) if m.curvature_c else EMPTY2
            args = (X, mass, nb, count, m.kernel, m.norm, m.h, self.periodic, self.length)
            density_potentials.density_derivatives(*args, grad_rho, curvature)
            density_potentials.surface_and_curvature_forces(*args, m.surface_c, m.curvature_c, grad_rho, curvature,
                                                            acc)
            self.calls["density_potentials"] += 1
            if with_energies:
                gradient_e = np.zeros(N)
                if m.surface_c:
                    gradient_e += density_potentials.surface_energy(grad_rho, m.surface_c)
                if m.curvature_c:
                    gradient_e += density_potentials.curvature_energy(curvature, m.curvature_c)

        # body terms
        if m.gravity is not None:
            acc += m.gravity
        if m.windows is not None:
            acc[:, 0] += m.windows.acceleration(m.reference_x[:N], t)
        if m.tau and t >= m.damping_start:
            acc -= (v - v_avg if m.damping_stream else v) / m.tau
        dy = np.empty((N, self.ncomp))
        dy[:, :D] = v_avg if "xsph" in self.has else v
        if m.shifting is not None:  # transport velocity and its convective corrections (spam/shifting.py)
            shift = m.shifting.velocity(X, mass, rho_all, sound, nb, count, geometry, N)
            self.calls["shifting"] += 1
            dy[:, :D] += shift
            if m.shifting.correct:
                acc += m.shifting.convective(shift, grad_v)
                if self.col_e >= 0:
                    e_dot += m.cv * m.shifting.convective(shift, grad_T)
        if self.shear_rate:
            dy[:, 0] += self.shear_rate * (x[:, 1] - self.y_centre)
            acc[:, 0] -= self.shear_rate * v[:, 1]
        dy[:, D:2 * D] = acc
        if self.col_e >= 0:
            dy[:, self.col_e] = e_dot
        if self.col_rho >= 0:
            dy[:, self.col_rho] = rho_dot
        if self.col_ep >= 0:
            dy[:, self.col_ep] = 0.0
        if self.col_s >= 0:
            deviator_rate(grad_v, np.ascontiguousarray(y[:, self.col_s:self.col_s + 2]), m.elastic_eta, m.jaumann,
                          dy[:, self.col_s:self.col_s + 2])
        if m.frozen:  # fixed wall particles keep their place and their wall values
            dy[N - m.frozen:] = 0.0
        out = {"dy": dy, "rho": rho, "P": P[:N], "e": e_int[:N], "sound": sound[:N], "x": x, "v": v,
               "count": count}
        if with_energies and self.walled:
            heat, work = np.empty((N, 2 * D)), np.empty((N, 2 * D))
            passes.boundary_exchange(X, v_all, mass, s_iso, s_tensor, q, nb, count, m.kernel, m.norm, m.h,
                                     self.periodic, self.length, source, heat, work)
            out["boundary_heat"], out["boundary_work"] = heat.sum(axis=0), work.sum(axis=0)
            if pair_heat.size:  # the boundary terms of the pair forms
                out["boundary_heat"] = out["boundary_heat"] + pair_heat.sum(axis=0)
                out["boundary_work"] = out["boundary_work"] + pair_work.sum(axis=0)
            out["reflection_energy"] = self.reflection_energy
        if with_energies:
            out["core_energy"] = core_e
            out["mirror_energy"] = mirror_e
            out["gradient_energy"] = gradient_e
            out["virial"] = virial
        if self.tensor:
            out["stress"] = s_tensor[:N] * (rho * rho)[:, None, None]
        if self.col_s >= 0:
            out["deviator"] = y[:, self.col_s:self.col_s + 2]
        if self.col_ep >= 0:
            out["plastic_strain"] = y[:, self.col_ep]
        if T is not None:
            out["T"] = T
        return out

    def kernel_moments(self, y: np.ndarray, t: float):
        """The arrangement's zeroth and first kernel moments at each particle (spam/gradient_correction.py), the
        errors a pressure feels on it: (N, D) and (N, D, D), zero and the identity on a lattice."""
        m, D, N = self.m, self.D, y.shape[0]
        x = self.positions(y, t)
        X = np.concatenate([x, self.ghosts.build(x, t)]) if self.ghosts is not None else np.ascontiguousarray(x)
        nb, count = self.cells.build(X, N)
        self.skin.reference = None  # this table is not the one the skin tracks: the next evaluation rebuilds
        mass = self._extend("scalar", m.mass)
        geometry = (m.kernel, m.norm, m.h, self.periodic, self.length)
        rho = np.empty(N)  # the summed density, whatever the scene evolves: V_j = m_j / rho_j of the arrangement
        passes.density(X, mass, nb, count, *geometry, rho)
        zeroth, first = np.empty((N, D)), np.empty((N, D, D))
        kernel_moments(X, mass, self._extend("scalar", rho), nb, count, *geometry, zeroth, first)
        return zeroth, first

    def __call__(self, y: np.ndarray, t: float) -> np.ndarray:
        return self.evaluate(y, t)["dy"]
