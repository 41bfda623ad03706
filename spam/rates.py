"""The SPAM right-hand side dy/dt = f(y, t), assembled from the scene's effects [book 4.3 rhs order].

State layout: y has one row per particle, columns x (D), v (D), then e (ideal gas only), rho (continuity
density only), the stress deviator (2, elasticity), the plastic strain (1, plasticity) and the listed units' own
columns (a thermostat's friction; spam/effects/base.py). One evaluation:

1. wrap periodic coordinates, add images (mirror or sheared-periodic ghosts), build the neighbour table;
2. density by summation (or from the state), and the values the images carry;
3. gradient pass, only for the fields the listed effects need (grad v, grad T, rho_dot, <v>);
4. constitutive step on particles and images: P from the equation of state, then the effects' stages
   `pressure` and `fluxes` (stress, heat flux);
5. the effects' `pair_terms`, then the two fused pair passes (the book's symmetric forms, spam/passes.py:forces,
   and the direct pair forms, spam/pair_forms.py), then the effects' own `passes`;
6. the effects' `body` and `motion` stages, the sheared-box (SLLOD) correction, the effects' `state_rates`.

What each effect contributes at each stage is in its unit (spam/effects/); only the listed ones run.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from spam import eos, passes
from spam.boundaries import Ghosts, reflect_walls
from spam.cell_order import PER_PARTICLE, CellOrder
from spam.effects import STAGES, Evaluation, state_columns
from spam.effects.base import EMPTY1, EMPTY2, EMPTY3
from spam.gradient_correction import kernel_moments
from spam.model import Model
from spam.neighbours import CellList
from spam.pair_forms import pair_forms
from spam.threads import threads_for
from spam.verlet import Skin, compact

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
        listed = {e.name for e in model.effects}
        self.col_s = 2 * D + (self.col_e >= 0) + (self.col_rho >= 0) if "elasticity" in listed else -1
        # equivalent plastic strain, changed only by the radial return after each step [book 9.10 failure rule]
        self.col_ep = self.col_s + 2 if self.col_s >= 0 and "plasticity" in listed else -1
        self.ncomp = state_columns(model.effects, 2 * D + (self.col_e >= 0) + (self.col_rho >= 0) +
                                   (2 if self.col_s >= 0 else 0) + (self.col_ep >= 0))
        self.failed = np.zeros(0, dtype=np.bool_)  # particles that failed in tension at the last evaluation
        self.periodic = b.periodic
        self.length = np.where(self.periodic, b.length, 1.0)
        fixed = np.array([k == "fixed" for k in b.kinds])
        reach = np.where(fixed, FIXED_LAYER_REACH * model.h, 0.0)  # room for the fixed wall particles
        # the Verlet skin (spam/verlet.py): none in a sheared box, whose images slide; within half a periodic box
        half_box = np.where(self.periodic, 0.5 * b.length, np.inf).min()
        skin = 0.0 if b.sheared else max(0.0, min(model.skin * model.h, half_box - model.h))
        self.skin = Skin(skin, self.periodic, self.length)
        self.cells = CellList(D, model.h + skin, b.lower - reach, b.upper + reach, self.periodic)
        # particles renumbered in cell order at each rebuild (spam/cell_order.py): only where the table is reused,
        # and not by units that keep a per-particle array from one evaluation to the next
        self.order = CellOrder(model.frozen) if model.cell_order and skin > 0.0 and \
            all(e.reorderable for e in model.effects) else None
        self.table = (self.cells.neighbours, self.cells.count)  # the table in the evaluation's numbering
        self.mass = self.reference_x = None  # the model's masses and reference positions in that numbering
        self.walled = any(k in ("mirror", "fixed") for k in b.kinds) and not b.sheared
        self.ghosts = Ghosts(b, model.h + skin) if b.has_ghosts else None
        self._twin_built = None  # the images' numbering at the last build of the table
        self._resume_build = None  # (positions, time) of the build a resumed run must repeat first
        self.within = (np.zeros((0, 0), dtype=np.int32), np.zeros(0, dtype=np.int32))  # its pairs within h
        self.shear_rate = b.shear_rate if b.sheared else 0.0
        self.reflecting_axes = np.array([a for a in range(D) if b.kinds[a] == "reflecting"], dtype=np.int64)
        self.needs = set(model.needs) | ({"div_v"} if model.continuity else set())
        # the law of the concentration gradient the gradient pass computes for the unit that needs it (shifting)
        self.concentration_law = next((e.concentration_law for e in model.effects if "concentration" in e.needs),
                                      passes.NO_LAW)
        # each stage's methods of the listed effects, in spam.effects:EFFECTS order
        self.stages = {stage: [getattr(e, stage) for e in model.effects if hasattr(e, stage)] for stage in STAGES}
        self.after_step = [e.after_step for e in model.effects if hasattr(e, "after_step")]
        self.reflection_energy = 0.0  # energy added by particles reflected at mirrors, summed over the run
        self.step_time = 0.0  # the time of the last post_step (rules that act after a step may depend on it)
        self.calls = Counter()  # pass name (and "evaluations") -> number of calls
        self.allocated = set()  # names of intermediate fields ever allocated

    def internal_energy(self, y: np.ndarray) -> np.ndarray:
        """The internal energy per unit mass of a state y (or of its rates) as a view to read or set, for an ideal
        gas: how a comparison writes a known start without knowing the state's layout."""
        if self.col_e < 0:
            raise ValueError("this model does not evolve an internal energy (not an ideal gas)")
        return y[:, self.col_e]

    # -- boundaries --------------------------------------------------------------------------------
    def positions(self, y: np.ndarray, t: float) -> np.ndarray:
        """Positions mapped into the box (periodic wrap, sheared-box crossing), as a new array."""
        return self.m.boundaries.in_box(y[:, :self.D], t)

    def post_step(self, y: np.ndarray, t: float) -> np.ndarray:
        """After a full step: keep positions in the box, return particles that crossed a mirror, apply the
        reflecting walls [book 5.2, 5.4; SPEC A.13.1]."""
        D = self.D
        y[:, :D] = self.positions(y, t)
        self.step_time = t  # the time the rules below act at (the outflow zone of book 7.9 moves at start-up)
        for rule in self.after_step:  # yield and tensile failure of the stress deviator [book 9.7, 9.13]
            rule(y, self)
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
    def extend(self, how, values):
        """A per-particle field carried to the images by the wall rules (the field itself without images)."""
        if self.ghosts is None:
            return values
        return getattr(self.ghosts, how)(values)

    def field(self, name, shape):
        """An intermediate field, recorded as allocated (tests prove that unlisted effects allocate nothing)."""
        self.allocated.add(name)
        return np.empty(shape)

    def _stage(self, stage, ev):
        for method in self.stages[stage]:
            method(ev)

    # -- the right-hand side ------------------------------------------------------------------
    def evaluate(self, y, t, with_energies=False, summed_density=False):
        """All per-particle fields at state y, time t (dict); the rates are under 'dy'.
        `summed_density` sums the density even when the scene integrates the continuity equation."""
        fields = self._evaluate(y, t, with_energies, summed_density)
        return {k: self._caller(v) if k in PER_PARTICLE else v for k, v in fields.items()}

    def _evaluate(self, y, t, with_energies, summed_density):
        """`evaluate` with the per-particle fields in the evaluation's numbering (spam/cell_order.py)."""
        self.calls["evaluations"] += 1
        with threads_for(y.shape[0]):
            ev = Evaluation(self, y, t, with_energies)
            self._neighbours(ev)
            self._density(ev, summed_density)
            self._gradients(ev)
            self._constitutive(ev)
            self._force_passes(ev)
            self._stage("passes", ev)
            self._rates(ev)
            return self._fields(ev)

    def _caller(self, values):
        """A per-particle array of the evaluation in the caller's numbering (spam/cell_order.py)."""
        return values if self.order is None or not values.size else self.order.scatter(values)

    def skin_checkpoint(self) -> dict:
        """The positions and time of the table's last build, for a checkpoint: a resumed run repeats that build
        (`resume_skin`), so it walks the same table in the same order as the uninterrupted run, bit for bit."""
        if self.skin.reference is None:
            return {}
        return {"skin_reference": self._caller(self.skin.reference), "skin_time": np.float64(self.skin.time)}

    def resume_skin(self, saved: dict):
        if "skin_reference" in saved:
            self._resume_build = (np.ascontiguousarray(saved["skin_reference"]), float(saved["skin_time"]))

    def _build(self, x, t, N):
        """The images of positions x at time t and the table of radius h + skin over them."""
        ghost_x = self.ghosts.build(x, t) if self.ghosts is not None else None
        X = np.concatenate([x, ghost_x]) if ghost_x is not None else np.ascontiguousarray(x)
        nb, count = self.cells.build(X, N)
        self.skin.built(x, t)
        m = self.m
        if self.order is not None:  # into cell order: the table, the images' twins, masses, reference positions
            nb, count = self.order.renumber(self.cells.points_by_cell, N, X.shape[0], nb, count)
            if self.skin.reference is not None:
                self.skin.reference = self.order.gather(self.skin.reference)
            if self.ghosts is not None:
                self.ghosts.twin = self.order.inverse[self.ghosts.twin]
            self.mass = self.order.gather(m.mass)
            self.reference_x = None if m.reference_x is None else self.order.gather(m.reference_x)
        self.table = (nb, count)
        self._twin_built = self.ghosts.twin if self.ghosts is not None else None
        self.calls["neighbours"] += 1
        return ghost_x, nb, count

    def _neighbours(self, ev):
        """Positions in the box, the images, and the neighbour table (rebuilt when the skin is used up)."""
        y, N, D, m, order = ev.y, ev.N, self.D, self.m, self.order
        if self._resume_build is not None:
            self._build(*self._resume_build, N)
            self._resume_build = None
        # the evaluation runs in the last build's cell order, if any (spam/cell_order.py); a build, in the caller's
        numbered = order.gather(y) if order is not None and order.fits(N) else y
        x = self.positions(numbered, ev.t)
        # a build of the images elsewhere (comparisons sample fields through them) renumbers them: rebuild too
        rebuild = self.skin.stale(x) or (self.ghosts is not None and self.ghosts.count and
                                         self.ghosts.twin is not self._twin_built)
        ghost_x = None
        if rebuild:
            x = x if numbered is y else self.positions(y, ev.t)
            ghost_x = self._build(x, ev.t, N)[0]
            if order is not None:
                numbered, x = order.gather(y), order.gather(x)
        nb, count = self.table
        ev.y = y = numbered
        ev.x = x
        ev.v = np.ascontiguousarray(y[:, D:2 * D])
        mass, ev.reference_x = (m.mass, m.reference_x) if order is None else (self.mass, self.reference_x)
        if self.ghosts is not None:
            ev.ghost_x = ghost_x if rebuild else self.ghosts.move(x)
            ev.X = np.concatenate([x, ev.ghost_x])
            ev.ghost_mirror = self.ghosts.is_mirror
        else:
            ev.ghost_x, ev.X = None, np.ascontiguousarray(x)
            ev.ghost_mirror = np.zeros(0, dtype=np.bool_)
        if self.skin.skin > 0.0:  # the pairs within h
            if self.within[0].shape != nb.shape:
                self.within = (np.empty_like(nb), np.empty_like(count))
            compact(ev.X, nb, count, m.h, self.periodic, self.length, *self.within)
            nb, count = self.within
        ev.nb, ev.count = nb, count
        ev.mass = self.extend("scalar", mass)
        ev.geometry = (m.kernel, m.norm, m.h, self.periodic, self.length)
        # the wall each boundary point stands for, for the walls' energy budget [book 5.10]
        ev.source = m.boundaries.boundary_class(ev.X, N - m.frozen, N) if ev.with_energies and self.walled else None

    def summed_density(self, X, mass, nb, count, N):
        """rho_i = sum_j m_j w_ij over points X (images included) [book 3.6] with the scene's density weight, and
        Shepard-normalised by the volumes of that first sum where the scene asks (spam/passes.py:density)."""
        m = self.m
        geometry = (*m.density_geometry, self.periodic, self.length)
        rho = np.empty(N)
        passes.density(X, mass, EMPTY1, nb, count, geometry, rho)
        self.calls["density"] += 1
        if m.normalised:
            volume = self.extend("scalar", mass[:N] / rho)
            passes.density(X, mass, volume, nb, count, geometry, rho)
            self.calls["density"] += 1
        return rho

    def _density(self, ev, summed_density):
        """Density by summation [book 3.6] or from the state (continuity), then the values the images carry."""
        m, N = self.m, ev.N
        if m.continuity and not summed_density:
            ev.rho = ev.y[:, self.col_rho].copy()
        else:
            ev.rho = self.summed_density(ev.X, ev.mass, ev.nb, ev.count, N)
        ev.rho_all = self.extend("scalar", ev.rho)
        ev.v_all = self.extend("velocity", ev.v)
        if m.evolves_energy:
            ev.T = (m.gamma - 1.0) * ev.y[:, self.col_e]
            ev.T_all = self.extend("temperature", ev.T)
            ev.e_all = ev.T_all / (m.gamma - 1.0)
        else:
            ev.T, ev.T_all = None, EMPTY1
            ev.e_all = np.zeros(ev.rho_all.size)

    def _gradients(self, ev):
        """The gradient pass, only for the fields some listed effect needs [book 3.12, 3.7, 8.4]."""
        N, D = ev.N, self.D
        needs = self.needs
        ev.grad_v = self.field("grad_v", (N, D, D)) if "grad_v" in needs else EMPTY3
        ev.grad_T = self.field("grad_T", (N, D)) if "grad_T" in needs else EMPTY2
        ev.rho_dot = self.field("rho_dot", N) if "div_v" in needs else EMPTY1
        ev.v_avg = self.field("v_average", (N, D)) if "v_average" in needs else EMPTY2
        ev.first_moments = self.field("first_moments", (N, D, D)) if "first_moments" in needs else EMPTY3
        ev.grad_C = self.field("concentration_gradient", (N, D)) if "concentration" in needs else EMPTY2
        if ev.grad_v.size or ev.grad_T.size or ev.rho_dot.size or ev.v_avg.size or ev.first_moments.size or \
                ev.grad_C.size:
            passes.gradients((ev.X, ev.v_all, ev.T_all, ev.mass, ev.rho_all), (ev.nb, ev.count), ev.geometry,
                             (self.shear_rate, self.concentration_law), ev.grad_v, ev.grad_T, ev.rho_dot, ev.v_avg,
                             ev.first_moments, ev.grad_C)
            self.calls["gradients"] += 1

    def _constitutive(self, ev):
        """Equation of state on particles and images, then the effects' pressure, stress and heat flux."""
        M = ev.rho_all.size
        ev.P, ev.e_int, ev.sound = np.empty(M), np.empty(M), np.empty(M)
        eos.evaluate(self.m.eos_kind, self.m.eos_params, ev.rho_all, ev.e_all, ev.P, ev.e_int, ev.sound)
        ev.P_force = np.zeros(M)  # the pressure effect sets it
        self._stage("pressure", ev)
        ev.inv_rho2 = 1.0 / (ev.rho_all * ev.rho_all)
        self._stage("fluxes", ev)
        if ev.sigma is not None:
            ev.s_tensor, ev.s_iso = np.ascontiguousarray(ev.sigma * ev.inv_rho2[:, None, None]), EMPTY1
        else:  # division keeps P = rho^2/2 exactly -1/2 (book 3.11)
            ev.s_tensor, ev.s_iso = EMPTY3, -ev.P_force / (ev.rho_all * ev.rho_all)

    def _force_passes(self, ev):
        """The book's symmetric forms with their pair terms [book 3.9], then the direct pair forms."""
        m, N, D = self.m, ev.N, self.D
        self._stage("pair_terms", ev)
        terms = ev.forces_terms
        # the book's forms, unless every one of their terms is zero (the difference pressure with pair transport);
        # they write every row, so their outputs need zeros only where they are skipped and the pair forms add
        book_forms = terms.active or ev.s_tensor.size or ev.q.size or ev.s_iso.any()
        allocate = np.empty if book_forms else np.zeros
        ev.acc = allocate((N, D))
        ev.e_dot = allocate(N) if m.evolves_energy else EMPTY1
        ev.virial = allocate((N, D, D)) if ev.with_energies or "virial" in self.needs else EMPTY3
        if book_forms:
            passes.forces((ev.X, ev.v_all, ev.mass, ev.rho_all, ev.s_iso, ev.s_tensor, ev.q, ev.sound),
                          (ev.nb, ev.count), ev.geometry, self.shear_rate, terms.packed(ev.ghost_mirror),
                          ev.acc, ev.e_dot, terms.core_energy, terms.mirror_energy, ev.virial)
            self.calls["forces"] += 1
        account = ev.source is not None
        ev.pair_heat, ev.pair_work = (np.empty((N, 2 * D)), np.empty((N, 2 * D))) if account and \
            ev.pair_form.active else (EMPTY2, EMPTY2)
        if ev.pair_form.active:
            source = ev.source if account else EMPTY1.astype(np.int64)
            ev.pair_form.transport_weight = m.transport_weight
            pair_forms((ev.X, ev.v_all, ev.T_all, ev.mass, ev.rho_all), ev.pair_form.packed(), (ev.nb, ev.count),
                       ev.geometry, self.shear_rate, source, ev.acc, ev.e_dot, ev.pair_heat, ev.pair_work)
            self.calls["pair_forms"] += 1

    def _rates(self, ev):
        """Body terms, the position rate, the sheared-box (SLLOD) correction, and the state's rates."""
        N, D = ev.N, self.D
        self._stage("body", ev)
        ev.dy = dy = np.empty((N, self.ncomp))
        ev.position_rate = dy[:, :D]
        ev.position_rate[:] = ev.v
        self._stage("motion", ev)
        self.m.boundaries.comoving(ev.position_rate, ev.acc, ev.y, ev.v)
        dy[:, D:2 * D] = ev.acc
        if self.col_e >= 0:
            dy[:, self.col_e] = ev.e_dot
        if self.col_rho >= 0:
            dy[:, self.col_rho] = ev.rho_dot
        self._stage("state_rates", ev)
        if self.m.frozen:  # fixed wall particles keep their place and their wall values
            dy[N - self.m.frozen:] = 0.0

    def _fields(self, ev):
        """The rates and the per-particle fields behind the diagnostics."""
        N, y = ev.N, ev.y
        out = {"dy": ev.dy, "rho": ev.rho, "P": ev.P[:N], "e": ev.e_int[:N], "sound": ev.sound[:N], "x": ev.x,
               "v": ev.v, "count": ev.count}
        if ev.with_energies and self.walled:
            heat, work = np.empty((N, 2 * self.D)), np.empty((N, 2 * self.D))
            passes.boundary_exchange((ev.X, ev.v_all, ev.mass, ev.s_iso, ev.s_tensor, ev.q), (ev.nb, ev.count),
                                     ev.geometry, ev.source, heat, work)
            # summed in the caller's order, as without the cell order (spam/cell_order.py), to the bit
            out["boundary_heat"], out["boundary_work"] = self._caller(heat).sum(axis=0), self._caller(work).sum(axis=0)
            if ev.pair_heat.size:  # the boundary terms of the pair forms
                out["boundary_heat"] = out["boundary_heat"] + self._caller(ev.pair_heat).sum(axis=0)
                out["boundary_work"] = out["boundary_work"] + self._caller(ev.pair_work).sum(axis=0)
            out["reflection_energy"] = self.reflection_energy
        if ev.with_energies:
            out["core_energy"] = ev.forces_terms.core_energy
            out["mirror_energy"] = ev.forces_terms.mirror_energy
            out["gradient_energy"] = ev.outputs.get("gradient_energy", EMPTY1)
            out["virial"] = ev.virial
        if ev.sigma is not None:
            out["stress"] = ev.s_tensor[:N] * (ev.rho * ev.rho)[:, None, None]
        if self.col_s >= 0:
            out["deviator"] = y[:, self.col_s:self.col_s + 2]
        if self.col_ep >= 0:
            out["plastic_strain"] = y[:, self.col_ep]
        if ev.T is not None:
            out["T"] = ev.T
        if ev.q.size:  # Q = -kappa grad T of the book's two-pass conduction [book 5.8]
            out["heat_flux"] = ev.q[:N] * (ev.rho * ev.rho)[:, None]
        return out

    def kernel_moments(self, y: np.ndarray, t: float):
        """The arrangement's zeroth and first kernel moments at each particle (spam/gradient_correction.py), the
        errors a pressure feels on it: (N, D) and (N, D, D), zero and the identity on a lattice."""
        m, D, N = self.m, self.D, y.shape[0]
        x = self.positions(y, t)
        X = np.concatenate([x, self.ghosts.build(x, t)]) if self.ghosts is not None else np.ascontiguousarray(x)
        nb, count = self.cells.build(X, N)
        self.skin.reference = None  # this table is not the one the skin tracks: the next evaluation rebuilds
        mass = self.extend("scalar", m.mass)
        geometry = (m.kernel, m.norm, m.h, self.periodic, self.length)
        rho = self.summed_density(X, mass, nb, count, N)  # whatever the scene evolves: V_j = m_j / rho_j
        zeroth, first = np.empty((N, D)), np.empty((N, D, D))
        kernel_moments(X, mass, self.extend("scalar", rho), (nb, count), geometry, zeroth, first)
        return zeroth, first

    def __call__(self, y: np.ndarray, t: float) -> np.ndarray:
        return self._caller(self._evaluate(y, t, False, False)["dy"])
