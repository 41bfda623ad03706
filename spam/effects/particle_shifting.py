"""Particle shifting: a transport velocity that keeps the particles evenly spread, beyond the book.

A lattice fluid under pressure rearranges (book 6.11) and turns part of its pressure into particle-scale
velocity noise that no N removes. Modern SPH moves each particle with its flow velocity plus a small shifting
velocity down the gradient of the particle concentration C_i = sum_j V_j w_ij (V_j = m_j / rho_j):

    dr_i/dt = v_i + dv_i,   dv_i = -D_i sum_j V_j [1 + R (w_ij / w(dp))^n] grad_i w_ij,   D_i = beta h c_i

* ``law = "lind"``: R = 0, the Fickian shift of Lind, Xu, Stansby and Rogers (J. Comput. Phys. 231, 2012);
* ``law = "sun"``: R = 0.2, n = 4, the anti-clumping shift of delta+-SPH (Sun, Colagrossi, Marrone and Zhang,
  J. Comput. Phys. 2017). Their dr = -CFL Ma (2h_s)^2 grad C per step is beta = 2 Ma with our full support h.
* ``law = "tvf"``: the transport velocity of Adami, Hu and Adams (J. Comput. Phys. 241, 2013),
  dv_i = -(p_b dt / m_i) sum_j (V_i^2 + V_j^2) grad_i w_ij, a background pressure p_b acting on the
  arrangement alone for one time step dt; here with the convective corrections below in place of the
  formulation's extra stress rho v (v_transport - v), which they equal to first order in dv.

The particles then no longer move with the material, so every particle value phi is corrected by its
convective change, d phi_i/dt += dv_i . grad phi_i (the arbitrary Lagrangian-Eulerian form; Oger et al.,
J. Comput. Phys. 313, 2016), for the velocity and, for an ideal gas, the internal energy (grad e = c_v grad T).
A summed density is summed at the new positions, so the mass moves with the particles (exactly conserved in
total, diffused locally by O(dv)); an integrated one (resolution.density = "continuity") gets the same
correction, d rho_i/dt += dv_i . grad rho_i with grad rho_i = sum_j V_j (rho_j - rho_i) grad_i w_ij, so the
shift resamples the density field instead of carrying it. What it gives up: the corrections are not pairwise antisymmetric, so linear
momentum and energy are conserved only to O(dv grad phi), not to round-off; at a free surface (no images) the
concentration gradient pushes particles outwards, so shifting needs walls or periodic boundaries.
"""

from __future__ import annotations

import numba
import numpy as np

from spam.kernels import kernel
from spam.neighbours import pair_vector, separation
from spam.passes import CHUNK, clumping_factor
from spam.core.scene.schema import Key, SceneError, non_negative, positive
from spam.effects.base import Effect

NO_FIELD = np.empty(0)  # concentration_gradient's `field` when the concentration itself is wanted
LAWS = {"lind": (0.0, 4.0), "sun": (0.2, 4.0), "tvf": (0.0, 4.0)}

SCHEMA = {
    "law": Key(str, "sun", "shifting law: lind (Fickian, R = 0), sun (delta+-SPH, R = 0.2, n = 4) or tvf (the "
                           "transport velocity of a background pressure, Adami et al. 2013)", choices=tuple(LAWS)),
    "background_pressure": Key(float, 0.0, "p_b of the tvf law (Adami et al.: the reference pressure)",
                               check=non_negative),
    "coefficient": Key(float, 0.1, "beta in D = beta h c (delta+-SPH's 2 Ma)", check=positive),
    "convective_correction": Key(bool, True, "correct v and e by dv . grad (the ALE terms); false shifts "
                                             "positions only"),
}


@numba.njit(cache=True)
def concentration_gradient(x, mass, rho, table, geometry, law, field, grad_C):
    """grad_C_i = sum_j (m_j / rho_j) [1 + clump (w_ij / w_dp)^power] grad_i w_ij, the direction a particle
    is shifted away from (images and wall particles included as neighbours); `squared`: the transport-velocity
    weight sum_j (V_i^2 + V_j^2) / m_i grad_i w_ij instead; with a `field` (one value per point, else empty) each
    V_j times (field_j - field_i): the field's difference-form gradient [book 3.12], grad rho for the correction
    of an integrated density (with clump = 0 and not squared). table = (nb, count), geometry = (kernel, norm, h,
    periodic, length), law = (clump, power, w_dp, squared), read-only; grad_C, written, stays a flat argument. 2D
    runs the scalar form `_concentration_gradient_2d`."""
    if grad_C.shape[1] == 2:
        _concentration_gradient_2d(x, mass, rho, table, geometry, law, field, grad_C)
    else:
        _concentration_gradient_any_dim(x, mass, rho, table, geometry, law, field, grad_C)


@numba.njit(cache=True, inline="always")
def _pair_weight(i, j, mass, rho, field, law, w, dw_r):
    """The pair's factor f of grad_C_i = sum_j f (x_i - x_j) (`concentration_gradient`)."""
    clump, power, w_dp, squared = law
    volume = mass[j] / rho[j]
    if field.size:
        volume *= field[j] - field[i]
    f = volume * dw_r
    if squared:
        f = ((mass[i] / rho[i]) ** 2 + (mass[j] / rho[j]) ** 2) / mass[i] * dw_r
    if clump != 0.0:
        f *= clumping_factor(w, (clump, power, w_dp))
    return f


@numba.njit(cache=True, parallel=True)
def _concentration_gradient_2d(x, mass, rho, table, geometry, law, field, grad_C):
    """`concentration_gradient` in 2D with scalar sums: the same operations in the same order as the general loop,
    so identical to the bit (tests/benchmarks/test_specialised_passes.py)."""
    nb, count = table
    kind, norm, h, periodic, length = geometry
    for i in numba.prange(grad_C.shape[0]):
        g_x, g_y = 0.0, 0.0
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(0.0 + d_x * d_x + d_y * d_y))
            f = _pair_weight(i, j, mass, rho, field, law, w, dw_r)
            g_x += f * d_x
            g_y += f * d_y
        grad_C[i, 0], grad_C[i, 1] = g_x, g_y


@numba.njit(cache=True, parallel=True)
def _concentration_gradient_any_dim(x, mass, rho, table, geometry, law, field, grad_C):
    """`concentration_gradient` in any dimension, with scratch vectors per chunk of particles."""
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n, dim = grad_C.shape
    for chunk in numba.prange((n + CHUNK - 1) // CHUNK):  # scratch vectors once per chunk
        dx, g = np.empty(dim), np.empty(dim)
        for i in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            g[:] = 0.0
            for k in range(count[i]):
                j = nb[i, k]
                r2 = pair_vector(x, i, j, dim, periodic, length, dx)
                w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
                f = _pair_weight(i, j, mass, rho, field, law, w, dw_r)
                for a in range(dim):
                    g[a] += f * dx[a]
            grad_C[i, :] = g


class ParticleShifting(Effect):
    """Shifting velocity down the particle-concentration gradient, dv = -beta h c grad C, with the convective
    corrections dv . grad of v and e (Lind et al. 2012; delta+-SPH, Sun et al. 2017); beyond the book, against the
    particle noise of a lattice fluid under pressure [book 6.11]."""

    name = "particle_shifting"
    schema = SCHEMA

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.clump, self.power = LAWS[params.law]
        self.beta, self.h = params.coefficient, setup.h
        self.transport = params.law == "tvf"
        self.p_b_dt = params.background_pressure * setup.scene.time.dt
        self.weight = setup.term_weight("shifting")  # resolution.shifting_kernel, or the scene's
        self.w_dp = setup.weight(setup.initial_spacing(), "shifting")
        self.correct = params.convective_correction
        gas = setup.scene.material.eos == "ideal_gas"
        self.needs = frozenset() if not self.correct else \
            frozenset({"grad_v", "grad_T", "temperature"}) if gas else frozenset({"grad_v"})
        # on the scene's own weight the gradient pass sums grad C on its pairs (spam/passes.py:gradients)
        if not self.transport and self.weight == (setup.kernel, setup.norm):
            self.needs |= {"concentration"}
            self.concentration_law = (self.clump, self.power, self.w_dp)

    @classmethod
    def check(cls, scene):
        kinds = [getattr(scene.boundaries, "xyz"[a]) for a in range(scene.domain.dimension)]
        p = scene.effects.particle_shifting
        if (p.law == "tvf") != (p.background_pressure > 0):
            raise SceneError(f"key 'effects.particle_shifting.background_pressure' = {p.background_pressure!r}: the "
                             f"tvf law needs one > 0, the other laws none (law = {p.law!r})")
        if scene.resolution.density == "continuity" and not p.convective_correction:
            raise SceneError("key 'resolution.density' = 'continuity' with effect 'particle_shifting' and "
                             "convective_correction = false: the shift would move particles without correcting "
                             "their integrated density (no dv . grad rho term), which the Rayleigh-Benard "
                             "convection turned into a 36 % KE error (README); keep the correction, or use "
                             "'summation', which sums the density at the shifted positions")
        if "sheared" in kinds or "open" in kinds:
            raise SceneError(f"effect 'particle_shifting' pushes particles out through a free surface and is not "
                             f"defined in a sheared box: it needs periodic, mirror, fixed or reflecting boundaries "
                             f"(got {kinds!r})")

    def velocity(self, ev):
        """dv_i = -beta h c_i grad C_i for the moving particles, or -p_b dt grad C_i (tvf)."""
        N = ev.N
        grad_C = ev.grad_C
        if not grad_C.size:  # an own weight or the tvf law: a pass of its own
            grad_C = np.empty((N, ev.D))
            _, _, h, periodic, length = ev.geometry
            concentration_gradient(ev.X, ev.mass, ev.rho_all, (ev.nb, ev.count), (*self.weight, h, periodic, length),
                                   (self.clump, self.power, self.w_dp, self.transport), NO_FIELD, grad_C)
        if self.transport:
            return -self.p_b_dt * grad_C
        return -(self.beta * self.h * ev.sound[:N])[:, None] * grad_C

    def motion(self, ev):
        shift = self.velocity(ev)
        ev.rates.calls["shifting"] += 1
        ev.position_rate += shift
        if self.correct:
            ev.acc += convective(shift, ev.grad_v)
            if ev.rates.col_e >= 0:
                ev.e_dot += ev.model.cv * convective(shift, ev.grad_T)
            if ev.rates.col_rho >= 0:
                grad_rho = np.empty((ev.N, ev.D))
                concentration_gradient(ev.X, ev.mass, ev.rho_all, (ev.nb, ev.count), (*self.weight, *ev.geometry[2:]),
                                       (0.0, 4.0, 1.0, False), ev.rho_all, grad_rho)
                ev.rho_dot += convective(shift, grad_rho)


def convective(dv, grad):
    """dv . grad phi for a vector field (grad[i, a, b] = d phi_b / d x_a) or a scalar (grad[i, a])."""
    if grad.ndim == 3:
        return np.einsum("ia,iab->ib", dv, grad)
    return np.einsum("ia,ia->i", dv, grad)
