"""Stress as a particle variable for SPAM solids [book 8.6, 9.7, 9.13; SPEC B.27]: sigma = -P(rho) I + s.

The deviator s (2D, traceless: s_yy = -s_xx) is integrated from the hypoelastic rate
s_dot = 2 eta (eps_dot - (1/2) tr(eps_dot) I), plus the Jaumann rotation when that effect is listed. After each
step, perfectly plastic yield returns s radially to the yield surface (the rule shared with the finite-element
solver), and tensile failure (mean stress above sigma_tensile) resets the particle's stress to zero and, when
the density is a state variable, its density to the stress-free value [book 9.13].
"""

from __future__ import annotations

import numba
import numpy as np

from spam.core.solids.plasticity import radial_return


@numba.njit(cache=True, parallel=True)
def deviator_rate(grad_v, s, eta, jaumann, out):
    """out[i] = (d s_xx/dt, d s_xy/dt) from grad_v[i, a, b] = d v_b / d x_a [book 8.6]."""
    for i in numba.prange(s.shape[0]):
        dxx = grad_v[i, 0, 0]
        dyy = grad_v[i, 1, 1]
        shear = 0.5 * (grad_v[i, 1, 0] + grad_v[i, 0, 1])
        out[i, 0] = eta * (dxx - dyy)  # 2 eta (d_xx - (d_xx + d_yy)/2)
        out[i, 1] = 2.0 * eta * shear
        if jaumann:
            omega = 0.5 * (grad_v[i, 0, 1] - grad_v[i, 1, 0])  # (dv_y/dx - dv_x/dy)/2
            out[i, 0] -= 2.0 * omega * s[i, 1]  # s_xx: -2 omega s_xy
            out[i, 1] += 2.0 * omega * s[i, 0]  # s_xy: omega (s_xx - s_yy) = 2 omega s_xx


@numba.njit(cache=True, parallel=True)
def yield_and_fail(s, failed, Y, rule, eta, plastic_strain):
    """In place after a step: the deviator of a particle that failed (at the step's last evaluation) is reset to
    zero; every other one returns radially onto the yield surface where it lies outside it (Y > 0), and its
    equivalent plastic strain grows by s : (s_trial - s) / (2 eta Y), the finite elements' measure."""
    track = plastic_strain.size > 0
    for i in numba.prange(s.shape[0]):
        if failed[i]:
            s[i, 0] = 0.0
            s[i, 1] = 0.0
        elif Y > 0.0:
            txx, txy = s[i, 0], s[i, 1]
            sxx, syy, sxy, _, f = radial_return(txx, -txx, txy, 0.0, Y, rule)
            s[i, 0] = sxx
            s[i, 1] = sxy
            if track and f > 1.0:  # s_yy = -s_xx: s : ds = 2 s_xx ds_xx + 2 s_xy ds_xy
                plastic_strain[i] += (2.0 * sxx * (txx - sxx) + 2.0 * sxy * (txy - sxy)) / (2.0 * eta * Y)


def mirror_deviator(s, twin, sign):
    """Deviators of mirror images: s_ab of the twin times sign_a sign_b (s_xy flips across a wall)."""
    return np.concatenate([s, np.column_stack([s[twin, 0], s[twin, 1] * sign[:, 0] * sign[:, 1]])])
