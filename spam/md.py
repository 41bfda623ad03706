"""Molecular dynamics with pair potentials, run from the same scene files as SPAM [book 1.9, 3.11, 7.2], in open,
periodic or sheared-periodic boxes (the SPAM solver's images and comoving equations, book 5.9, 6.13).

Potentials phi(r), zero beyond their range:

* ``kernel``      phi = epsilon w(r), a SPAM weight function as pair potential: with P = rho^2/2, SPAM is this MD
                  (the Lucy-fluid isomorphism, book 3.11)
* ``polynomial``  phi = epsilon (1 - r^2/sigma^2)^4, the book's short-ranged repulsion (1.9: epsilon = 100, sigma = 1)
* ``mn``          phi_{m,n} = epsilon {[m/(n-m)] (2 - r^2)^n - [n/(n-m)] (2 - r^2)^m} for r < sqrt(2) (r in units of
                  sigma), minimum -epsilon at r = sigma, phi''(sigma) = 4 n m epsilon / sigma^2; the "standard
                  molecular dynamics" of chapter 9 uses (m, n) = (4, 8) [book 9.3]
"""

from __future__ import annotations

import numba
import numpy as np

from spam import lyapunov, solver as spam_solver, viscosity
from spam.kernels import KERNELS, kernel, normalisation
from spam.boundaries import Ghosts, check_sheared
from spam.model import boundaries_from_scene
from spam.projectile import attach
from spam.neighbours import CellList, pair_vector
from spam.threads import threads_for
from spam.core.scene.schema import Key, SceneError, Table, positive, scene_meta
from spam.effects import EFFECTS, BodyTerms, Setup, active_effects, check_effects, state_columns
from spam.effects.base import EMPTY3

POTENTIALS = ("kernel", "polynomial", "mn")
#: the effects a molecular-dynamics scene may list: the particle solver's body forces and thermostats
MD_EFFECTS = ("gravity", "damping", "body_force_windows", "isoenergetic", "nose_hoover")

SCHEMA = {
    **{k: v for k, v in spam_solver.SCHEMA.items() if k not in ("scene", "resolution", "effects", "material")},
    "scene": scene_meta("md"),
    "material": {"mass": Key(float, 1.0, "particle mass", check=positive)},
    "potential": {
        "kind": Key(str, doc="pair potential", choices=POTENTIALS),
        "epsilon": Key(float, 1.0, "energy scale", check=positive),
        "sigma": Key(float, 1.0, "range of the polynomial potential", check=positive),
        "kernel": Key(str, "lucy", "weight function used as potential (kind = 'kernel')", choices=tuple(KERNELS)),
        "h": Key(float, 3.0, "range of the kernel potential", check=positive),
        "m": Key(float, 4.0, "attractive power m of phi_{m,n} (kind = 'mn'; book 9.3: 4)", check=positive),
        "n": Key(float, 8.0, "repulsive power n > m of phi_{m,n} (book 9.3: 8)", check=positive),
    },
    "effects": Table({k: EFFECTS[k].schema for k in MD_EFFECTS},
                     "external forces and thermostats"),
    "fixed": {"positions": Key(list, [], "immobile particles (after the mobile ones) that act through the same "
                                         "potential, e.g. the scatterers of book 1.3: [[x, y], ...]", item=list)},
}


@numba.njit(cache=True, parallel=True)
def pair_forces(x, mass, table, geometry, potential, first_fixed, acc, energy, virial):
    """a_i = -(1/m_i) sum_j phi'(r_ij) r_ij / r_ij; energy_i = 1/2 sum_j phi; virial_i = 1/2 sum_j r_ij F_ij.
    Particles from `first_fixed` to n = acc.shape[0] are held in place: no acceleration, and a mobile particle
    carries the whole energy of its pairs with them. Points of x beyond n are images (a sheared box, book 5.9):
    ordinary neighbours, half the pair each. potential = (kind, eps, sigma, m, n) of `POTENTIALS`; geometry =
    (kernel, norm, h, periodic, length), the weight of the kernel potential eps w(r)."""
    nb, count = table
    kkind, norm, h, periodic, length = geometry
    kind, eps, sigma, pm, pn = potential
    n, dim = acc.shape
    sig2 = sigma * sigma
    for i in numba.prange(n):
        dx = np.empty(dim)
        a_i = np.zeros(dim)
        e_i = 0.0
        if virial.size:
            virial[i, :, :] = 0.0
        for k in range(count[i] if i < first_fixed else 0):
            j = nb[i, k]
            r2 = pair_vector(x, i, j, dim, periodic, length, dx)
            if kind == 0:
                w, dw_r, _ = kernel(kkind, norm, h, np.sqrt(r2))
                phi, minus_dphi_r = eps * w, -eps * dw_r
            elif kind == 1:
                if r2 >= sig2:
                    continue
                u = 1.0 - r2 / sig2
                phi, minus_dphi_r = eps * u * u * u * u, 8.0 * eps / sig2 * u * u * u
            else:
                u = 2.0 - r2 / sig2
                if u <= 0.0:
                    continue
                phi = eps * (pm * u ** pn - pn * u ** pm) / (pn - pm)
                minus_dphi_r = 2.0 * eps * pn * pm / ((pn - pm) * sig2) * (u ** (pn - 1.0) - u ** (pm - 1.0))
            e_i += phi if first_fixed <= j < n else 0.5 * phi
            for a in range(dim):
                f = minus_dphi_r * dx[a]
                a_i[a] += f / mass[i]
                if virial.size:
                    for b in range(dim):
                        virial[i, b, a] += 0.5 * dx[b] * f
        for a in range(dim):
            acc[i, a] = a_i[a]
        energy[i] = e_i


class PairRates:
    """Newton's equations for pair potentials, with the interface of `spam.rates.Rates`."""

    def __init__(self, scene, n, fixed=0):
        """n particles, the last `fixed` of them held in place."""
        pot = scene.potential
        self.fixed = fixed
        self.b = boundaries_from_scene(scene)
        self.D = scene.domain.dimension
        self.mass = np.full(n, scene.material.mass)
        self.potential = (POTENTIALS.index(pot.kind), pot.epsilon, pot.sigma, pot.m, pot.n)
        kkind = KERNELS[pot.kernel]
        norm = normalisation(kkind, self.D, pot.h)
        self.range = range_of(pot)
        self.periodic = self.b.periodic
        self.length = np.where(self.periodic, self.b.length, 1.0)
        self.geometry = (kkind, norm, pot.h, self.periodic, self.length)
        self.cells = CellList(self.D, self.range, self.b.lower, self.b.upper, self.periodic)
        self.ghosts = Ghosts(self.b, self.range) if self.b.sheared else None  # the sliding images [book 5.9]
        # the body-force and thermostat units of the particle solver (spam/effects/), the same code and parameters
        self.effects = active_effects(scene, Setup(scene, kkind, norm, pot.h), MD_EFFECTS)
        self.body = [e.body for e in self.effects]
        self.state_rates = [e.state_rates for e in self.effects if hasattr(e, "state_rates")]
        self.needs = frozenset().union(*(e.needs for e in self.effects))
        self.reference_x = np.zeros(n)  # initial x of each particle, where the windows act
        self.ncomp = state_columns(self.effects, 2 * self.D)
        self.calls = {"forces": 0, "evaluations": 0}
        self.allocated = set()

    def evaluate(self, y, t, with_energies=False):
        """All per-particle fields at state y, time t (dict); the rates are under 'dy'."""
        with threads_for(y.shape[0]):
            return self._evaluate(y, t, with_energies)

    def _evaluate(self, y, t, with_energies=False):
        D, N = self.D, y.shape[0]
        x = self.b.in_box(y[:, :D], t)
        v = np.ascontiguousarray(y[:, D:2 * D])
        X = np.concatenate([x, self.ghosts.build(x, t)]) if self.ghosts is not None else x
        nb, count = self.cells.build(X, N)
        acc, energy = np.empty((N, D)), np.empty(N)
        virial = np.empty((N, D, D)) if with_energies or "virial" in self.needs else EMPTY3
        pair_forces(X, self.mass, (nb, count), self.geometry, self.potential, N - self.fixed, acc, energy, virial)
        self.calls["forces"] += 1
        self.calls["evaluations"] += 1
        ev = BodyTerms(acc, v, t, N, self.reference_x, self.mass, y, virial, with_energies)
        for term in self.body:
            term(ev)
        if self.fixed:  # held in place against the external forces too
            acc[N - self.fixed:] = 0.0
        ev.dy = dy = np.empty((N, self.ncomp))
        dy[:, :D] = v
        self.b.comoving(dy[:, :D], acc, y, v)
        dy[:, D:2 * D] = acc
        for term in self.state_rates:
            term(ev)
        return {"dy": dy, "x": x, "v": v, "e": energy / self.mass, "count": count, "virial": virial,
                "core_energy": np.zeros(0), "mirror_energy": np.zeros(0)}

    def __call__(self, y, t):
        return self.evaluate(y, t)["dy"]

    def post_step(self, y, t):
        y[:, :self.D] = self.b.in_box(y[:, :self.D], t)
        return y


class _MDModel:
    """The few model attributes the shared diagnostics read."""

    def __init__(self, rates):
        self.mass, self.boundaries, self.dim = rates.mass, rates.b, rates.D
        self.gravity = next((e.g for e in rates.effects if e.name == "gravity"), None)
        self.effects = rates.effects  # the units whose accounts the diagnostics add (spam/diagnostics.py)
        self.n, self.h = rates.mass.size, rates.range
        self.frozen = rates.fixed
        self.n_mobile = self.n - self.frozen


def range_of(potential) -> float:
    """Cut-off distance of the potential."""
    return {"kernel": potential.h, "polynomial": potential.sigma, "mn": np.sqrt(2.0) * potential.sigma}[potential.kind]


def check(scene):
    dim = scene.domain.dimension
    kinds = [getattr(scene.boundaries, "xyz"[a]) for a in range(dim)]
    if any(k not in ("periodic", "sheared", "open") for k in kinds):
        raise SceneError(f"boundaries {kinds!r}: molecular dynamics supports 'periodic', 'sheared' and 'open' here")
    check_sheared(kinds, scene.boundaries.shear_rate)
    if "sheared" in kinds and scene.fixed.positions:
        raise SceneError(f"key 'fixed.positions' = {scene.fixed.positions!r}: a sheared box has no fixed "
                         f"particles; allowed: []")
    cutoff = range_of(scene.potential)
    if scene.potential.kind == "mn" and scene.potential.n <= scene.potential.m:
        raise SceneError(f"key 'potential.n' = {scene.potential.n!r}: must exceed potential.m = {scene.potential.m!r}")
    for a, k in enumerate(kinds):
        L = scene.domain.upper[a] - scene.domain.lower[a]
        if k in ("periodic", "sheared") and cutoff > 0.5 * L:
            raise SceneError(f"potential range {cutoff!r} exceeds half the periodic box along {'xyz'[a]} ({L / 2!r})")
    check_effects(scene)
    if "damping" in scene.effects and scene.effects.damping.frame != "lab":
        raise SceneError(f"key 'effects.damping.frame' = {scene.effects.damping.frame!r}: molecular dynamics has no "
                         f"stream velocity; allowed: 'lab'")
    for p in scene.fixed.positions:
        if len(p) != dim or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in p):
            raise SceneError(f"key 'fixed.positions' = {scene.fixed.positions!r}: expected [x, ...] lists of {dim} "
                             f"numbers")
    t = scene.time
    if (t.steps > 0) == (t.t_end > 0):
        raise SceneError(f"key 'time.steps' = {t.steps!r}, 'time.t_end' = {t.t_end!r}: give exactly one, > 0")
    lyapunov.check(scene, spam_solver.steps_of(scene))
    viscosity.check(scene, spam_solver.steps_of(scene))


def initial_state(scene):
    """Mobile particles as the scene's initial table places them, then the fixed ones at rest."""
    uniform = spam_solver.random_source(scene)
    x = spam_solver.initial_positions(scene, uniform)
    v = spam_solver.initial_velocities(scene, x, uniform)
    fixed = np.asarray(scene.fixed.positions, dtype=float).reshape(-1, x.shape[1])
    x, v = np.concatenate([x, fixed]), np.concatenate([v, np.zeros_like(fixed)])
    rates = PairRates(scene, x.shape[0], fixed=fixed.shape[0])
    rates.reference_x = x[:, 0].copy()
    model = _MDModel(rates)
    y = np.zeros((x.shape[0], rates.ncomp))  # the units' own columns (a thermostat's friction) start at zero
    y[:, :x.shape[1]], y[:, x.shape[1]:2 * x.shape[1]] = x, v
    return attach(scene, y, model, rates, rates.mass)


def run(scene, out_dir=None, progress=True, resume=False):
    return spam_solver.run(scene, out_dir, progress, state_factory=initial_state, solver_name="md", resume=resume)


table = spam_solver.table
