"""delta-SPH density diffusion, beyond the book: a diffusive term in the continuity equation that damps the
particle-scale density (and so pressure) noise a continuity density accumulates.

    drho_i/dt += delta h sum_j V_j c_ij psi_ij . grad_i w_ij,     V_j = m_j / rho_j,  c_ij = (c_i + c_j)/2,
    psi_ij = 2 [(rho_j - rho_i) - (g_i + g_j) . (x_j - x_i) / 2] (x_j - x_i) / r_ij^2

* ``form = "molteni"``: g = 0, the term of Molteni and Colagrossi (Comput. Phys. Commun. 180, 2009); to leading
  order it is delta h c lap(rho), which also diffuses a hydrostatic density profile;
* ``form = "antuono"``: g_i = L_i sum_j V_j (rho_j - rho_i) grad_i w_ij, the renormalised density gradient
  (L_i = M_i^-1, spam/gradient_correction.py), which makes the term vanish for any linear density, so a
  hydrostatic column keeps its profile (Antuono, Colagrossi, Marrone and Molteni, Comput. Phys. Commun. 181,
  2010).

It needs the continuity density (resolution.density = "continuity"): a summed density has no such noise to
damp, its value is fixed by the arrangement. What it gives up: the density is no longer the one the continuity
equation carries, so the kernel sum of the masses and the evolved density drift apart by O(delta h c lap(rho) t).
"""

from __future__ import annotations

import numba
import numpy as np

from spam.core.scene.schema import Key, SceneError, positive
from spam.effects.base import EMPTY2, Effect
from spam.gradient_correction import correction_matrices, kernel_moments
from spam.kernels import kernel
from spam.neighbours import pair_vector


@numba.njit(cache=True, parallel=True)
def density_diffusion(fields, table, geometry, delta, rho_dot):
    """rho_dot_i += delta h sum_j V_j c_ij psi_ij . grad_i w_ij (module docstring; grad has zero rows: g = 0).
    With dx = x_i - x_j and grad_i w_ij = (w'/r) dx, psi_ij . grad_i w_ij = -2 [(rho_j - rho_i) + (g_i + g_j) . dx
    / 2] (w'/r). fields = (x, mass, rho, sound, grad)."""
    x, mass, rho, sound, grad = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n, dim = rho_dot.size, x.shape[1]
    renormalised = grad.shape[0] > 0
    for i in numba.prange(n):
        dx = np.empty(dim)
        s = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            r2 = pair_vector(x, i, j, dim, periodic, length, dx)
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
            jump = rho[j] - rho[i]
            if renormalised:
                for a in range(dim):
                    jump += 0.5 * (grad[i, a] + grad[j, a]) * dx[a]
            s -= mass[j] / rho[j] * 0.5 * (sound[i] + sound[j]) * 2.0 * jump * dw_r
        rho_dot[i] += delta * h * s


class DensityDiffusion(Effect):
    """delta-SPH diffusion of the continuity density, delta h c lap(rho) to leading order, in the form of
    Molteni and Colagrossi (2009) or with the renormalised-gradient correction of Antuono et al. (2010) that
    leaves a hydrostatic profile alone; beyond the book."""

    name = "density_diffusion"
    schema = {
        "delta": Key(float, 0.1, "delta (Antuono et al.: 0.1)", check=positive),
        "form": Key(str, "antuono", "molteni: psi = 2 (rho_j - rho_i) r_ji / r^2; antuono: minus the renormalised "
                                    "density gradients' part, zero for a linear density (hydrostatic)",
                    choices=("molteni", "antuono")),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.delta, self.renormalised = params.delta, params.form == "antuono"

    @classmethod
    def check(cls, scene):
        if scene.resolution.density != "continuity":
            raise SceneError(f"effect 'density_diffusion' diffuses the continuity density; resolution.density = "
                             f"{scene.resolution.density!r} sums it from the arrangement (allowed: 'continuity')")

    def passes(self, ev):
        rates, N, D = ev.rates, ev.N, ev.D
        grad = EMPTY2
        if self.renormalised:  # the renormalised density gradient of particles, carried to the images
            grad = np.ascontiguousarray(ev.extend("scalar_gradient", self.renormalised_gradient(ev)))
        density_diffusion((ev.X, ev.mass, ev.rho_all, ev.sound, grad), (ev.nb, ev.count), ev.geometry, self.delta,
                          ev.rho_dot)
        rates.calls["density_diffusion"] += 1

    @staticmethod
    def renormalised_gradient(ev):
        """g_i = L_i sum_j V_j (rho_j - rho_i) grad_i w_ij = L_i (G_i - rho_i Z_i), from the arrangement's moments
        (spam/gradient_correction.py): Z_i = sum_j V_j grad_i w_ij, M_i and L_i = M_i^-1, and G_i = sum_j m_j
        grad_i w_ij (the moments' zeroth sum with unit volumes' density, V_j -> m_j)."""
        rates, N, D = ev.rates, ev.N, ev.D
        zeroth, first = rates.field("zeroth_moments", (N, D)), rates.field("first_moments", (N, D, D))
        kernel_moments(ev.X, ev.mass, ev.rho_all, (ev.nb, ev.count), ev.geometry, zeroth, first)
        L = rates.field("correction", (N, D, D))
        correction_matrices(first, L)
        G = np.empty((N, D))
        kernel_moments(ev.X, ev.mass, np.ones(ev.rho_all.size), (ev.nb, ev.count), ev.geometry, G,
                       np.empty((N, D, D)))
        return np.einsum("iab,ib->ia", L, G - ev.rho[:, None] * zeroth)
