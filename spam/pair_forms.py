"""Pressure, viscosity and heat conduction as direct pair differences, beside the book's forms [book 3.9, 3.12].

**Pressure.** The book's symmetric force sum_j m_j [(P/rho^2)_i + (P/rho^2)_j] grad_i w_ij conserves momentum and
energy exactly, but on any arrangement that is not a perfect lattice it carries the zeroth-moment error
P sum_j V_j grad_i w_ij, proportional to the pressure itself, not to its gradient. In a gas whose pressure is a
hundred times its dynamic pressure that error drives particle-scale noise and an effective viscosity that no N
removes. The difference form (Monaghan, Annu. Rev. Astron. Astrophys. 30, 1992, eq. 2.9; Price 2012 sec. 2.4)

    dv_i/dt = -sum_j (m_j / rho_i rho_j) (P_j - P_i) grad_i w_ij,   de_i/dt = (P_i / rho_i^2) sum_j m_j v_ij . grad_i w_ij

feels only pressure differences, so a uniform pressure exerts no force on any arrangement. It gives up exact
conservation: the pair forces are not antisymmetric, so momentum and energy drift at the discretisation error.
With the kernel-gradient correction (spam/gradient_correction.py) a linear pressure is exact as well.

No work term can be both: the one that conserves total energy with the difference force is its adjoint,
de_i/dt = -(P_i / rho_i) sum_j V_j (v_i + v_j) . grad_i w_ij, which feels the absolute velocity through the
arrangement's zeroth moment sum_j V_j grad_i w_ij (``energy = "conservative"``, for walled flows whose walls
fix the frame); the Galilean-invariant one above leaves the energy open by P v . sum_j V_j grad_i w_ij
(``energy = "galilean"``, the default).

**Viscosity and conduction.**

The book computes grad v and grad T by one pair sum and their fluxes' divergence by a second [book 3.12, 5.8].
That nested operator does not see the shortest particle-scale modes: a velocity that alternates from particle to
particle has nearly zero summed gradient, so the book's viscosity leaves particle noise undamped. The pair forms
of Morris, Fox and Zhu (J. Comput. Phys. 136, 1997), Cleary and Monaghan (J. Comput. Phys. 148, 1999) and
Espanol and Revenga (Phys. Rev. E 67, 2003) difference the values of each pair directly and damp every scale:

    dv_i/dt = sum_j (m_j / rho_i rho_j) (w'/r)_ij [A_ij v_ij + B_ij (e_ij . v_ij) e_ij],
              A = eta - lambda, B = (D + 2)(lambda + eta),
    de_i/dt = -1/2 sum_j (m_j / rho_i rho_j) (w'/r)_ij [A_ij |v_ij|^2 + B_ij (e_ij . v_ij)^2]
              + sum_j (m_j / rho_i rho_j) (kappa_i + kappa_j) (w'/r)_ij (T_i - T_j),

with v_ij = v_i - v_j, e_ij = r_ij / r_ij and pair means of eta and lambda. To second order in the separation
these are eta lap v + (lambda + eta) grad div v [book 2.5] and div(kappa grad T) per unit density (the kernel's
moments: sum_j V_j (w'/r) r_ij r_ij = -I). Each pair exchanges equal and opposite momentum and heat and the
viscous work is dissipated as heat, so linear momentum and total energy are conserved to round-off; the
shear part is a non-central force (angular momentum is not). Images carry their wall rule's velocity and
temperature, so the walls act through the same pair terms.
"""

from __future__ import annotations

import numba
import numpy as np

from spam.kernels import kernel
from spam.neighbours import pair_vector, separation
from spam.passes import CHUNK


@numba.njit(cache=True, inline="always")
def _corrected_gradient(i, correction, dw_r, dx, g):
    """g = grad_i w_ij, or L_i grad_i w_ij where `correction` has rows (spam/gradient_correction.py)."""
    dim = dx.size
    if correction.size > 0:
        for a in range(dim):
            g[a] = 0.0
            for b in range(dim):
                g[a] += correction[i, a, b] * dw_r * dx[b]
    else:
        for a in range(dim):
            g[a] = dw_r * dx[a]


@numba.njit(cache=True, inline="always")
def _difference_pressure(i, j, v, mass, rho, P, conservative, dv, g, a_ij):
    """Add the difference pressure force -(m_j / rho_i rho_j) (P_j - P_i) g to a_ij; return the velocity factor of
    its work, v_ij . g (Galilean-invariant) or -(v_i + v_j) . g (`conservative`, the force's adjoint)."""
    dP = P[j] - P[i]
    work = 0.0
    for a in range(g.size):
        a_ij[a] -= mass[j] / (rho[i] * rho[j]) * dP * g[a]
        work += (-(v[i, a] + v[j, a]) if conservative else dv[a]) * g[a]
    return work


@numba.njit(cache=True, inline="always")
def _pair_viscosity(i, j, shear_coeff, normal_coeff, f, r2, dx, dv, a_ij):
    """Add the pair viscous force f [A_ij v_ij + B_ij (e_ij . v_ij) e_ij] to a_ij (f = (m_j / rho_i rho_j) (w'/r)_ij);
    return the heating it is due, 1/2 f [A_ij |v_ij|^2 + B_ij (e_ij . v_ij)^2]."""
    A = 0.5 * (shear_coeff[i] + shear_coeff[j])
    B = 0.5 * (normal_coeff[i] + normal_coeff[j])
    r = np.sqrt(r2)
    ev = 0.0
    vv = 0.0
    for a in range(dx.size):
        ev += dx[a] * dv[a]
        vv += dv[a] * dv[a]
    ev /= r
    for a in range(dx.size):
        a_ij[a] += f * (A * dv[a] + B * ev * dx[a] / r)
    return 0.5 * f * (A * vv + B * ev * ev)


@numba.njit(cache=True, inline="always")
def _boundary_exchange(i, c, v, m_i, mech, q, a_ij, boundary_heat, boundary_work):
    """Add to the energy boundary class c passes to particle i through one pair: heat m_i q and work
    m_i (v_i . a_ij + mech) [book 5.10 energy budget]."""
    power = mech
    for a in range(a_ij.size):
        power += v[i, a] * a_ij[a]
    boundary_work[i, c] += m_i * power
    boundary_heat[i, c] += m_i * q


@numba.njit(cache=True)
def pair_forms(fields, form, table, geometry, shear_rate, source, acc, e_dot, boundary_heat, boundary_work):
    """Add the listed pair forms to acc and, where e_dot has rows, to the energy rate; fields = (x, v, T, mass, rho),
    form = PairForm.packed: the difference pressure force and its work (P has zero length when off), the pair
    viscosity and its heating (A_i, B_i per point, pair means taken), the pair conduction (kappa), those two with
    their own (kernel, norm) where its kernel is >= 0 (resolution.transport_kernel). A sheared box adds the stream
    velocity difference. Where boundary_heat has rows, also the energy the boundary points j of class
    source[j] >= 0 pass to each moving particle i (source[i] < 0), as `passes.boundary_exchange` does for the
    book's forms [book 5.10 energy budget]: heat m_i (de_i/dt)_conduction, work m_i [v_i . dv_i/dt + (de_i/dt)_mech].
    2D without that account runs the scalar form `_pair_forms_2d`."""
    if acc.shape[1] == 2 and boundary_heat.size == 0:
        _pair_forms_2d(fields, form, table, geometry, shear_rate, acc, e_dot)
    else:
        _pair_forms_any_dim(fields, form, table, geometry, shear_rate, source, acc, e_dot, boundary_heat, boundary_work)


@numba.njit(cache=True, parallel=True)
def _pair_forms_any_dim(fields, form, table, geometry, shear_rate, source, acc, e_dot, boundary_heat, boundary_work):
    """`pair_forms` in any dimension, with the boundary account, with scratch vectors per chunk of particles."""
    x, v, T, mass, rho = fields
    P, correction, conservative, shear_coeff, normal_coeff, kappa, (transport_kind, transport_norm) = form
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n, dim = acc.shape
    energy, heat, viscous, pressure = e_dot.size > 0, kappa.size > 0, shear_coeff.size > 0, P.size > 0
    corrected, account = correction.size > 0, boundary_heat.size > 0
    for chunk in numba.prange((n + CHUNK - 1) // CHUNK):  # scratch vectors once per chunk
        dx, dv, a_ij, g, a_i = np.empty(dim), np.empty(dim), np.empty(dim), np.empty(dim), np.empty(dim)
        for i in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            a_i[:] = 0.0
            edot = 0.0
            if account:
                boundary_heat[i, :] = 0.0
                boundary_work[i, :] = 0.0
            for k in range(count[i]):
                j = nb[i, k]
                r2 = pair_vector(x, i, j, dim, periodic, length, dx)
                if r2 == 0.0:
                    continue
                w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
                dw_transport = dw_r if transport_kind < 0 else kernel(transport_kind, transport_norm, h, np.sqrt(r2))[1]
                f = mass[j] / (rho[i] * rho[j]) * dw_transport
                for a in range(dim):
                    dv[a] = v[i, a] - v[j, a]
                    a_ij[a] = 0.0
                if dim > 1:
                    dv[0] += shear_rate * dx[1]
                mech = 0.0
                q = 0.0
                if pressure:
                    _corrected_gradient(i, correction, dw_r, dx, g)
                    work = _difference_pressure(i, j, v, mass, rho, P, conservative, dv, g, a_ij)
                    # (P_i / rho_i^2) m_j work, or -(P_i / rho_i) times the divergence sum_j V_j (...) . g
                    mech += (P[i] / rho[i] * mass[j] / rho[j] if corrected or conservative else
                             P[i] / (rho[i] * rho[i]) * mass[j]) * work
                if viscous:
                    mech -= _pair_viscosity(i, j, shear_coeff, normal_coeff, f, r2, dx, dv, a_ij)
                if heat:
                    q = f * (kappa[i] + kappa[j]) * (T[i] - T[j])
                for a in range(dim):
                    a_i[a] += a_ij[a]
                edot += mech + q
                if account and source[i] < 0 and source[j] >= 0:
                    _boundary_exchange(i, source[j], v, mass[i], mech, q, a_ij, boundary_heat, boundary_work)
            for a in range(dim):
                acc[i, a] += a_i[a]
            if energy:
                e_dot[i] += edot


@numba.njit(cache=True, parallel=True)
def _pair_forms_2d(fields, form, table, geometry, shear_rate, acc, e_dot):
    """`pair_forms` in 2D without the boundary account, with scalar sums that the compiler keeps in registers: the
    same operations in the same order as `_pair_forms_any_dim`, so identical to the bit (tests/benchmarks/
    test_specialised_passes.py)."""
    x, v, T, mass, rho = fields
    P, correction, conservative, shear_coeff, normal_coeff, kappa, (transport_kind, transport_norm) = form
    nb, count = table
    kind, norm, h, periodic, length = geometry
    energy, heat, viscous, pressure = e_dot.size > 0, kappa.size > 0, shear_coeff.size > 0, P.size > 0
    corrected = correction.size > 0
    for i in numba.prange(acc.shape[0]):
        sum_x, sum_y, edot = 0.0, 0.0, 0.0
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            r2 = 0.0 + d_x * d_x + d_y * d_y
            if r2 == 0.0:
                continue
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
            dw_transport = dw_r if transport_kind < 0 else kernel(transport_kind, transport_norm, h, np.sqrt(r2))[1]
            f = mass[j] / (rho[i] * rho[j]) * dw_transport
            dv_x = v[i, 0] - v[j, 0] + shear_rate * d_y
            dv_y = v[i, 1] - v[j, 1]
            a_x, a_y, mech, q = 0.0, 0.0, 0.0, 0.0
            if pressure:
                if corrected:
                    g_x = 0.0 + correction[i, 0, 0] * dw_r * d_x + correction[i, 0, 1] * dw_r * d_y
                    g_y = 0.0 + correction[i, 1, 0] * dw_r * d_x + correction[i, 1, 1] * dw_r * d_y
                else:
                    g_x, g_y = dw_r * d_x, dw_r * d_y
                c = mass[j] / (rho[i] * rho[j]) * (P[j] - P[i])
                a_x -= c * g_x
                a_y -= c * g_y
                if conservative:
                    work = 0.0 + -(v[i, 0] + v[j, 0]) * g_x + -(v[i, 1] + v[j, 1]) * g_y
                else:
                    work = 0.0 + dv_x * g_x + dv_y * g_y
                mech += (P[i] / rho[i] * mass[j] / rho[j] if corrected or conservative else
                         P[i] / (rho[i] * rho[i]) * mass[j]) * work
            if viscous:
                A = 0.5 * (shear_coeff[i] + shear_coeff[j])
                B = 0.5 * (normal_coeff[i] + normal_coeff[j])
                r = np.sqrt(r2)
                ev = (0.0 + d_x * dv_x + d_y * dv_y) / r
                a_x += f * (A * dv_x + B * ev * d_x / r)
                a_y += f * (A * dv_y + B * ev * d_y / r)
                mech -= 0.5 * f * (A * (0.0 + dv_x * dv_x + dv_y * dv_y) + B * ev * ev)
            if heat:
                q = f * (kappa[i] + kappa[j]) * (T[i] - T[j])
            sum_x += a_x
            sum_y += a_y
            edot += mech + q
        acc[i, 0] += sum_x
        acc[i, 1] += sum_y
        if energy:
            e_dot[i] += edot
