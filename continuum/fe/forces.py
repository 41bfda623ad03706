"""The per-step element loop: velocity gradient, stress update, internal nodal forces, erosion (numba).

For each live element and quadrature point q (book 2.7, 8.6, 8.8, 2.9):
    L = grad v at the mid-step configuration,  D = (L + L^T)/2,  omega = (dv_y/dx - dv_x/dy)/2
    s <- R(omega dt) s R^T + 2 eta dt (D - tr(D)/d I)      hypoelastic deviator with exact Jaumann rotation
    s <- radial_return(s)                                  perfect plasticity, spam.core.solids.plasticity
    sigma = s - (P(rho_e) + q_e) I                         mean stress from the EOS of the element density
    f_I -= sum_q sigma . grad N_I  w_q det J_q              at the new configuration
The mean stress is element-constant (mean dilatation, rho_e = mass/area exactly: the standard remedy, after
Nagtegaal, Parks and Rice 1974, for volumetric locking of fully integrated quads in isochoric plastic flow). d = 2 for the 2D yield rules (in-plane
deviator, s_zz = 0), d = 3 for plane-strain von Mises (3D deviator with D_zz = 0, s_zz tracked).
Bulk artificial viscosity (book 2.6): q = rho l (c_Q^2 l div v^2 - c_L c div v) in compression, l = sqrt(area).
Single-point quadrilaterals get the Flanagan-Belytschko viscous hourglass force C = kappa rho c l when kappa > 0.
Erosion (book 9.10): an element whose mean stress reaches the tensile threshold, or whose mean plastic strain
(plastic work per unit area / Y, book 9.10) reaches its threshold, stops carrying stress; its nodes keep their
mass (a node left without live elements moves as a free mass point) and its stored energy is reported as eroded.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from continuum.fe.eos import bulk_modulus, pressure, stored_energy
from spam.core.solids.plasticity import VON_MISES_PLANE_STRAIN, radial_return
from spam.core.solids.jaumann import rotate_stress

# indices into the material parameter vector `par`
RHO0, ETA, BULK, EOS_KIND, EOS_M, EOS_N, YIELD, RULE, PLASTIC, JAUMANN, AV_LINEAR, AV_QUADRATIC, \
    HOURGLASS, FAIL_TENSION, FAIL_STRAIN = range(15)
N_PAR = 15

# columns of the per-element diagnostics `diag`
D_PLASTIC, D_VISCOUS, D_HOURGLASS, D_ERODED, D_MEAN_STRESS, D_PLASTIC_STRAIN, D_INVERTED, D_STORED, \
    D_SXX, D_SYY, D_SXY = range(11)
N_DIAG = 11


@numba.njit(cache=True, inline="always")
def _nodal_gradient(f, dn, nen):
    """sum_i f_ia dn_ib of nodal values f (nen, 2) and shape-function gradients dn (nen, 2), as (00, 01, 10, 11)."""
    g00 = g01 = g10 = g11 = 0.0
    for i in range(nen):
        g00 += f[i, 0] * dn[i, 0]
        g01 += f[i, 0] * dn[i, 1]
        g10 += f[i, 1] * dn[i, 0]
        g11 += f[i, 1] * dn[i, 1]
    return g00, g01, g10, g11


@numba.njit(cache=True)
def _jacobian(xe, dndxi_q, nen, grad):
    """det J of one quadrature point for element coordinates xe (nen, 2); writes dN/dx (nen, 2) into grad."""
    j00, j01, j10, j11 = _nodal_gradient(xe, dndxi_q, nen)
    det = j00 * j11 - j01 * j10
    for i in range(nen):
        # dN/dx_a = sum_b dN/dxi_b (J^-1)_ba
        grad[i, 0] = (dndxi_q[i, 0] * j11 - dndxi_q[i, 1] * j10) / det
        grad[i, 1] = (-dndxi_q[i, 0] * j01 + dndxi_q[i, 1] * j00) / det
    return det


@numba.njit(cache=True, parallel=True)
def element_forces(motion, elements, s, eps_p, elastic_work, q_visc, alive, fe, diag, scratch):
    """Advance every live element's stress from the half-step velocities v and write its nodal forces fe.

    motion = (x, v, dt) and elements = (conn, dndxi, wq, mass_e, area0_e, par) are read only; every array written
    is a flat argument (numba loses prange writes to arrays unpacked from a tuple, tests/test_architecture.py).
    elastic_work[e] accumulates the deviatoric stress work  int s:D dV dt  minus the plastic dissipation, so that
    it plus the EOS energy is the element's stored energy, consistent with its forces (as Dyna's internal energy).
    Work rates use the mid-step rule (old + new stress)/2 : D, which the central-difference force work matches.
    q_visc[e] keeps the artificial-viscous pressure of the previous step for that rule.
    scratch (ne, 7 + nq, max(nen, nq), 2) is per-element work space (no allocation inside the loop), see `scratch_for`.
    """
    x, v, dt = motion
    conn, dndxi, wq, mass_e, area0_e, par = elements
    ne, nen = conn.shape
    nq = wq.shape[0]
    dim = 3 if int(par[RULE]) == VON_MISES_PLANE_STRAIN else 2
    for e in numba.prange(ne):
        _clear(diag, fe, e)
        if not alive[e]:
            continue
        xe, xm, ve = scratch[e, 0], scratch[e, 1], scratch[e, 2]
        grads, gmid = scratch[e, 3:3 + nq], scratch[e, 3 + nq]
        dvol, dvol_mid = scratch[e, 4 + nq, :nq, 0], scratch[e, 4 + nq, :nq, 1]
        dxx, dyy = scratch[e, 5 + nq, :nq, 0], scratch[e, 5 + nq, :nq, 1]
        dxy, omega = scratch[e, 6 + nq, :nq, 0], scratch[e, 6 + nq, :nq, 1]
        nodal_motion(x, v, conn, e, dt, xe, xm, ve)
        area, inverted = end_geometry(xe, dndxi, wq, grads, dvol)
        if inverted:
            diag[e, D_INVERTED] = 1.0
        rho = mass_e[e] / area
        divv_mean = 0.0
        area_mid = 0.0
        for q in range(nq):
            l00, l01, l10, l11, det = velocity_gradient(xm, ve, dndxi[q], gmid)
            dvol_mid[q] = wq[q] * det
            dxx[q] = l00
            dyy[q] = l11
            dxy[q] = 0.5 * (l01 + l10)
            omega[q] = 0.5 * (l10 - l01)
            divv_mean += (l00 + l11) * wq[q] * det
            area_mid += wq[q] * det
        divv_mean /= area_mid
        P, qv, c, length = mean_stress(rho, area, divv_mean, par, dim)
        diag[e, D_VISCOUS] = -0.5 * (qv + q_visc[e]) * divv_mean * area_mid * dt
        q_visc[e] = qv
        plastic_work = 0.0
        for q in range(nq):
            rate = (dxx[q], dyy[q], dxy[q], omega[q])
            power_old, power_new, w = stress_update(s[e, q], rate, dt, dvol[q], eps_p, e, q, par, dim)
            plastic_work += w
            elastic_work[e] += 0.5 * (power_old + power_new) * dvol_mid[q] * dt
        elastic_work[e] -= plastic_work
        diag[e, D_PLASTIC] = plastic_work
        nodal_forces(s, eps_p, e, grads, dvol, wq, P, qv, fe, diag)
        if par[HOURGLASS] > 0.0 and nq == 1 and nen == 4:
            _hourglass(xe, ve, grads[0], par[HOURGLASS] * rho * c * length, fe[e], diag, e, dt)
        diag[e, D_STORED] = stored_energy(area, area0_e[e], par[BULK], int(par[EOS_KIND]), par[EOS_M],
                                          par[EOS_N]) + elastic_work[e]
        erosion(alive, e, fe, diag, par)


@numba.njit(cache=True, inline="always")
def _clear(diag, fe, e):
    """Zero element e's forces and its diagnostics of this step (the plastic strain is kept: it is a state)."""
    for k in range(N_DIAG):
        if k != D_PLASTIC_STRAIN:
            diag[e, k] = 0.0
    _no_forces(fe, e)


@numba.njit(cache=True, inline="always")
def _no_forces(fe, e):
    """fe[e] = 0."""
    for i in range(fe.shape[1]):
        fe[e, i, 0] = 0.0
        fe[e, i, 1] = 0.0


@numba.njit(cache=True, inline="always")
def nodal_motion(x, v, conn, e, dt, xe, xm, ve):
    """Element e's coordinates at the end of the step xe and at mid-step xm = xe - v dt/2, nodal velocities ve."""
    for i in range(conn.shape[1]):
        for a in range(2):
            xe[i, a] = x[conn[e, i], a]
            ve[i, a] = v[conn[e, i], a]
            xm[i, a] = xe[i, a] - 0.5 * dt * ve[i, a]


@numba.njit(cache=True, inline="always")
def end_geometry(xe, dndxi, wq, grads, dvol):
    """Shape-function gradients grads and weights dvol = w_q det J_q at the end of the step (book 8.6).

    Returns the element area and whether a point is inverted (det J <= 0).
    """
    area = 0.0
    inverted = False
    for q in range(wq.shape[0]):
        det = _jacobian(xe, dndxi[q], dndxi.shape[1], grads[q])
        if det <= 0.0:
            inverted = True
        dvol[q] = wq[q] * det
        area += dvol[q]
    return area, inverted


@numba.njit(cache=True, inline="always")
def velocity_gradient(xm, ve, dndxi_q, g):
    """l_ab = dv_a/dx_b at one quadrature point of the mid-step configuration xm, and det J there (book 8.6)."""
    nen = dndxi_q.shape[0]
    det = _jacobian(xm, dndxi_q, nen, g)
    return (*_nodal_gradient(ve, g, nen), det)


@numba.njit(cache=True, inline="always")
def _stress_power(sq, rate):
    """s : D at one point, rate = (D_xx, D_yy, D_xy, omega)."""
    return sq[0] * rate[0] + sq[1] * rate[1] + 2.0 * sq[3] * rate[2]


@numba.njit(cache=True, inline="always")
def stress_update(sq, rate, dt, dvol_q, eps_p, e, q, par, dim):
    """Hypoelastic deviator update at one point (book 2.7, 2.9): exact Jaumann rotation by omega dt, the increment
    2 eta dt (D - tr(D)/d I), radial return; its plastic strain eps_p[e, q] grows by the dissipation / (Y dV).

    Returns the stress power s : D before and after, and the plastic dissipation  s : d eps_p dV  (0 if elastic).
    """
    dxx, dyy, dxy, omega = rate
    eta = par[ETA]
    if par[JAUMANN] > 0.0:
        sq[0], sq[1], sq[3] = rotate_stress(sq[0], sq[1], sq[3], omega * dt)
    power_old = _stress_power(sq, rate)
    tr = (dxx + dyy) / dim
    sq[0] += 2.0 * eta * dt * (dxx - tr)
    sq[1] += 2.0 * eta * dt * (dyy - tr)
    sq[3] += 2.0 * eta * dt * dxy
    if dim == 3:
        sq[2] += 2.0 * eta * dt * (-tr)
    w = 0.0
    if par[PLASTIC] > 0.0:
        t0, t1, t2, t3 = sq[0], sq[1], sq[2], sq[3]
        sq[0], sq[1], sq[3], sq[2], f = radial_return(t0, t1, t3, t2, par[YIELD], int(par[RULE]))
        if f > 1.0:
            # dissipation s : d eps_p with the plastic strain increment (s_trial - s) / (2 eta)
            ds = sq[0] * (t0 - sq[0]) + sq[1] * (t1 - sq[1]) + 2.0 * sq[3] * (t3 - sq[3])
            if dim == 3:
                ds += sq[2] * (t2 - sq[2])
            w = ds / (2.0 * eta) * dvol_q
            eps_p[e, q] += w / (dvol_q * par[YIELD])
    return power_old, _stress_power(sq, rate), w


@numba.njit(cache=True, inline="always")
def mean_stress(rho, area, divv_mean, par, dim):
    """EOS pressure of the element density plus bulk artificial viscosity q (book 2.6).

    Returns (P, q, c, l): c the longitudinal sound speed, l = sqrt(area).
    """
    P = pressure(rho, par[RHO0], par[BULK], int(par[EOS_KIND]), par[EOS_M], par[EOS_N])
    K = bulk_modulus(rho, par[RHO0], par[BULK], int(par[EOS_KIND]), par[EOS_M], par[EOS_N])
    c = math.sqrt(max(K + (2.0 * (dim - 1) / dim) * par[ETA], 0.0) / rho)
    length = math.sqrt(area)
    qv = 0.0
    if divv_mean < 0.0:
        qv = rho * length * (par[AV_QUADRATIC] ** 2 * length * divv_mean ** 2 - par[AV_LINEAR] * c * divv_mean)
    return P, qv, c, length


@numba.njit(cache=True, inline="always")
def nodal_forces(s, eps_p, e, grads, dvol, wq, P, qv, fe, diag):
    """f_I -= sum_q sigma . grad N_I dV_q, sigma = s - (P + q) I, at the new configuration; records element e's mean
    stress (without q), its mean and the mean plastic strain in diag."""
    sxx_mean = syy_mean = sxy_mean = 0.0
    area = strain = 0.0
    for q in range(wq.shape[0]):
        sq = s[e, q]
        sxx = sq[0] - P - qv
        syy = sq[1] - P - qv
        sxy = sq[3]
        for i in range(fe.shape[1]):
            fe[e, i, 0] -= (sxx * grads[q, i, 0] + sxy * grads[q, i, 1]) * dvol[q]
            fe[e, i, 1] -= (sxy * grads[q, i, 0] + syy * grads[q, i, 1]) * dvol[q]
        sxx_mean += (sq[0] - P) * dvol[q]
        syy_mean += (sq[1] - P) * dvol[q]
        sxy_mean += sxy * dvol[q]
        strain += eps_p[e, q] * wq[q]
        area += dvol[q]
    diag[e, D_SXX] = sxx_mean / area
    diag[e, D_SYY] = syy_mean / area
    diag[e, D_SXY] = sxy_mean / area
    diag[e, D_MEAN_STRESS] = 0.5 * (sxx_mean + syy_mean) / area
    diag[e, D_PLASTIC_STRAIN] = strain / wq.sum()


@numba.njit(cache=True, inline="always")
def erosion(alive, e, fe, diag, par):
    """Book 9.10: an element whose mean stress or mean plastic strain reaches its threshold stops carrying stress;
    its stored energy is reported as eroded."""
    if diag[e, D_MEAN_STRESS] >= par[FAIL_TENSION] or diag[e, D_PLASTIC_STRAIN] >= par[FAIL_STRAIN]:
        alive[e] = 0
        diag[e, D_ERODED] = diag[e, D_STORED]
        _no_forces(fe, e)


@numba.njit(cache=True)
def _hourglass(xe, ve, grad, C, fe_e, diag, e, dt):
    """Flanagan-Belytschko viscous hourglass force f_aI = -C q_a gamma_I, gamma = (h - (h.x_a) b_a)/4."""
    h = (1.0, -1.0, 1.0, -1.0)
    hx = 0.0
    hy = 0.0
    for i in range(4):
        hx += h[i] * xe[i, 0]
        hy += h[i] * xe[i, 1]
    gamma = (0.25 * (h[0] - hx * grad[0, 0] - hy * grad[0, 1]), 0.25 * (h[1] - hx * grad[1, 0] - hy * grad[1, 1]),
             0.25 * (h[2] - hx * grad[2, 0] - hy * grad[2, 1]), 0.25 * (h[3] - hx * grad[3, 0] - hy * grad[3, 1]))
    qx = 0.0
    qy = 0.0
    for i in range(4):
        qx += ve[i, 0] * gamma[i]
        qy += ve[i, 1] * gamma[i]
    for i in range(4):
        fe_e[i, 0] -= C * qx * gamma[i]
        fe_e[i, 1] -= C * qy * gamma[i]
    diag[e, D_HOURGLASS] = C * (qx * qx + qy * qy) * dt


def scratch_for(ne: int, nq: int, nen: int) -> np.ndarray:
    """Work space for element_forces: coordinates, gradients and per-point rates of every element."""
    return np.zeros((ne, 7 + nq, max(nen, nq), 2))


@numba.njit(cache=True, parallel=True)
def gather_forces(fe, node_start, node_entries, f):
    """Race-free assembly: node i sums fe[e, local] over its (e, local) entries in node_entries[node_start[i]:...]."""
    nn = f.shape[0]
    nen = fe.shape[1]
    for i in numba.prange(nn):
        fx = 0.0
        fy = 0.0
        for k in range(node_start[i], node_start[i + 1]):
            e = node_entries[k] // nen
            local = node_entries[k] % nen
            fx += fe[e, local, 0]
            fy += fe[e, local, 1]
        f[i, 0] = fx
        f[i, 1] = fy
