"""Particle shifting: a transport velocity that keeps the particles evenly spread, beyond the book.

A lattice fluid under pressure rearranges (book 6.11) and turns part of its pressure into particle-scale
velocity noise that no N removes. Modern SPH moves each particle with its flow velocity plus a small shifting
velocity down the gradient of the particle concentration C_i = sum_j V_j w_ij (V_j = m_j / rho_j):

    dr_i/dt = v_i + dv_i,   dv_i = -D_i sum_j V_j [1 + R (w_ij / w(dp))^n] grad_i w_ij,   D_i = beta h c_i

* ``law = "lind"``: R = 0, the Fickian shift of Lind, Xu, Stansby and Rogers (J. Comput. Phys. 231, 2012);
* ``law = "sun"``: R = 0.2, n = 4, the anti-clumping shift of delta+-SPH (Sun, Colagrossi, Marrone and Zhang,
  J. Comput. Phys. 2017). Their dr = -CFL Ma (2h_s)^2 grad C per step is beta = 2 Ma with our full support h.

The particles then no longer move with the material, so every particle value phi is corrected by its
convective change, d phi_i/dt += dv_i . grad phi_i (the arbitrary Lagrangian-Eulerian form; Oger et al.,
J. Comput. Phys. 313, 2016), for the velocity and, for an ideal gas, the internal energy (grad e = c_v grad T).
The density is summed at the new positions, so the mass moves with the particles (exactly conserved in total,
diffused locally by O(dv)). What it gives up: the corrections are not pairwise antisymmetric, so linear
momentum and energy are conserved only to O(dv grad phi), not to round-off; at a free surface (no images) the
concentration gradient pushes particles outwards, so shifting needs walls or periodic boundaries.
"""

from __future__ import annotations

import numba
import numpy as np

from spam.kernels import kernel
from spam.neighbours import pair_vector
from spam.core.scene.schema import Key, positive

LAWS = {"lind": (0.0, 4.0), "sun": (0.2, 4.0)}

SCHEMA = {
    "law": Key(str, "sun", "shifting law: lind (Fickian, R = 0) or sun (delta+-SPH, R = 0.2, n = 4)",
               choices=tuple(LAWS)),
    "coefficient": Key(float, 0.1, "beta in D = beta h c (delta+-SPH's 2 Ma)", check=positive),
    "convective_correction": Key(bool, True, "correct v and e by dv . grad (the ALE terms); false shifts "
                                             "positions only"),
}


@numba.njit(cache=True, parallel=True)
def concentration_gradient(x, mass, rho, nb, count, kind, norm, h, periodic, length, clump, power, w_dp, grad_C):
    """grad_C_i = sum_j (m_j / rho_j) [1 + clump (w_ij / w_dp)^power] grad_i w_ij, the direction a particle
    is shifted away from (images and wall particles included as neighbours)."""
    n, dim = grad_C.shape
    for i in numba.prange(n):
        dx = np.empty(dim)
        g = np.zeros(dim)
        for k in range(count[i]):
            j = nb[i, k]
            r2 = pair_vector(x, i, j, dim, periodic, length, dx)
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
            f = mass[j] / rho[j] * dw_r
            if clump != 0.0:
                f *= 1.0 + clump * (w / w_dp) ** power
            for a in range(dim):
                g[a] += f * dx[a]
        grad_C[i, :] = g


class Shifting:
    """The shifting velocity and the convective corrections of one model."""

    def __init__(self, params, h: float, w_dp: float):
        self.clump, self.power = LAWS[params.law]
        self.beta, self.h, self.w_dp = params.coefficient, h, w_dp
        self.correct = params.convective_correction

    def velocity(self, X, mass_all, rho_all, sound, nb, count, geometry, n):
        """dv_i = -beta h c_i grad C_i for the n moving particles; geometry = (kernel, norm, h, periodic, length)."""
        grad_C = np.empty((n, X.shape[1]))
        concentration_gradient(X, mass_all, rho_all, nb, count, *geometry, self.clump, self.power, self.w_dp, grad_C)
        return -(self.beta * self.h * sound[:n])[:, None] * grad_C

    @staticmethod
    def convective(dv, grad):
        """dv . grad phi for a vector field (grad[i, a, b] = d phi_b / d x_a) or a scalar (grad[i, a])."""
        if grad.ndim == 3:
            return np.einsum("ia,iab->ib", dv, grad)
        return np.einsum("ia,ia->i", dv, grad)
