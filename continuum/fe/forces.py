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


@numba.njit(cache=True)
def _jacobian(xe, dndxi_q, nen, grad):
    """det J of one quadrature point for element coordinates xe (nen, 2); writes dN/dx (nen, 2) into grad."""
    j00 = j01 = j10 = j11 = 0.0
    for i in range(nen):
        j00 += xe[i, 0] * dndxi_q[i, 0]
        j01 += xe[i, 0] * dndxi_q[i, 1]
        j10 += xe[i, 1] * dndxi_q[i, 0]
        j11 += xe[i, 1] * dndxi_q[i, 1]
    det = j00 * j11 - j01 * j10
    for i in range(nen):
        # dN/dx_a = sum_b dN/dxi_b (J^-1)_ba
        grad[i, 0] = (dndxi_q[i, 0] * j11 - dndxi_q[i, 1] * j10) / det
        grad[i, 1] = (-dndxi_q[i, 0] * j01 + dndxi_q[i, 1] * j00) / det
    return det


@numba.njit(cache=True, parallel=True)
def element_forces(x, v, dt, conn, dndxi, wq, mass_e, area0_e, s, eps_p, elastic_work, q_visc, alive, par, fe,
                   diag, scratch):
    """Advance every live element's stress from the half-step velocities v and write its nodal forces fe.

    elastic_work[e] accumulates the deviatoric stress work  int s:D dV dt  minus the plastic dissipation, so that
    it plus the EOS energy is the element's stored energy, consistent with its forces (as Dyna's internal energy).
    Work rates use the mid-step rule (old + new stress)/2 : D, which the central-difference force work matches.
    q_visc[e] keeps the artificial-viscous pressure of the previous step for that rule.
    scratch (ne, 7 + nq, max(nen, nq), 2) is per-element work space (no allocation inside the loop), see `scratch_for`.
    """
    ne, nen = conn.shape
    nq = wq.shape[0]
    eta = par[ETA]
    dim = 3 if int(par[RULE]) == VON_MISES_PLANE_STRAIN else 2
    for e in numba.prange(ne):
        for k in range(N_DIAG):
            if k != D_PLASTIC_STRAIN:
                diag[e, k] = 0.0
        for i in range(nen):
            fe[e, i, 0] = 0.0
            fe[e, i, 1] = 0.0
        if not alive[e]:
            continue
        xe, xm, ve = scratch[e, 0], scratch[e, 1], scratch[e, 2]
        grads = scratch[e, 3:3 + nq]
        gmid = scratch[e, 3 + nq]
        for i in range(nen):
            for a in range(2):
                xe[i, a] = x[conn[e, i], a]
                ve[i, a] = v[conn[e, i], a]
                xm[i, a] = xe[i, a] - 0.5 * dt * ve[i, a]
        # geometry at the end of the step: area, density, quadrature weights
        dvol = scratch[e, 4 + nq, :nq, 0]
        dvol_mid = scratch[e, 4 + nq, :nq, 1]
        dxx = scratch[e, 5 + nq, :nq, 0]
        dyy = scratch[e, 5 + nq, :nq, 1]
        dxy = scratch[e, 6 + nq, :nq, 0]
        omega = scratch[e, 6 + nq, :nq, 1]
        area = 0.0
        for q in range(nq):
            det = _jacobian(xe, dndxi[q], nen, grads[q])
            if det <= 0.0:
                diag[e, D_INVERTED] = 1.0
            dvol[q] = wq[q] * det
            area += dvol[q]
        rho = mass_e[e] / area
        # mid-step velocity gradient: strain rates per point and the element-mean dilatation rate
        divv_mean = 0.0
        area_mid = 0.0
        for q in range(nq):
            g = gmid
            det = _jacobian(xm, dndxi[q], nen, g)
            dvol_mid[q] = wq[q] * det
            l00 = l01 = l10 = l11 = 0.0  # l_ab = dv_a / dx_b
            for i in range(nen):
                l00 += ve[i, 0] * g[i, 0]
                l01 += ve[i, 0] * g[i, 1]
                l10 += ve[i, 1] * g[i, 0]
                l11 += ve[i, 1] * g[i, 1]
            dxx[q] = l00
            dyy[q] = l11
            dxy[q] = 0.5 * (l01 + l10)
            omega[q] = 0.5 * (l10 - l01)
            divv_mean += (l00 + l11) * wq[q] * det
            area_mid += wq[q] * det
        divv_mean /= area_mid
        # mean stress: equation of state of the element density plus bulk artificial viscosity (book 2.6)
        P = pressure(rho, par[RHO0], par[BULK], int(par[EOS_KIND]), par[EOS_M], par[EOS_N])
        K = bulk_modulus(rho, par[RHO0], par[BULK], int(par[EOS_KIND]), par[EOS_M], par[EOS_N])
        c = math.sqrt(max(K + (2.0 * (dim - 1) / dim) * eta, 0.0) / rho)
        length = math.sqrt(area)
        qv = 0.0
        if divv_mean < 0.0:
            qv = rho * length * (par[AV_QUADRATIC] ** 2 * length * divv_mean ** 2 - par[AV_LINEAR] * c * divv_mean)
        diag[e, D_VISCOUS] = -0.5 * (qv + q_visc[e]) * divv_mean * area_mid * dt
        q_visc[e] = qv
        # deviatoric stress update at each point
        plastic_work = 0.0
        for q in range(nq):
            sq = s[e, q]
            if par[JAUMANN] > 0.0:
                sq[0], sq[1], sq[3] = rotate_stress(sq[0], sq[1], sq[3], omega[q] * dt)
            power_old = sq[0] * dxx[q] + sq[1] * dyy[q] + 2.0 * sq[3] * dxy[q]
            tr = (dxx[q] + dyy[q]) / dim
            sq[0] += 2.0 * eta * dt * (dxx[q] - tr)
            sq[1] += 2.0 * eta * dt * (dyy[q] - tr)
            sq[3] += 2.0 * eta * dt * dxy[q]
            if dim == 3:
                sq[2] += 2.0 * eta * dt * (-tr)
            if par[PLASTIC] > 0.0:
                t0, t1, t2, t3 = sq[0], sq[1], sq[2], sq[3]
                sq[0], sq[1], sq[3], sq[2], f = radial_return(t0, t1, t3, t2, par[YIELD], int(par[RULE]))
                if f > 1.0:
                    # dissipation s : d eps_p with the plastic strain increment (s_trial - s) / (2 eta)
                    ds = sq[0] * (t0 - sq[0]) + sq[1] * (t1 - sq[1]) + 2.0 * sq[3] * (t3 - sq[3])
                    if dim == 3:
                        ds += sq[2] * (t2 - sq[2])
                    w = ds / (2.0 * eta) * dvol[q]
                    plastic_work += w
                    eps_p[e, q] += w / (dvol[q] * par[YIELD])
            power_new = sq[0] * dxx[q] + sq[1] * dyy[q] + 2.0 * sq[3] * dxy[q]
            elastic_work[e] += 0.5 * (power_old + power_new) * dvol_mid[q] * dt
        elastic_work[e] -= plastic_work
        diag[e, D_PLASTIC] = plastic_work
        # internal forces at the new configuration
        sxx_mean = syy_mean = sxy_mean = 0.0
        stored = stored_energy(area, area0_e[e], par[BULK], int(par[EOS_KIND]), par[EOS_M], par[EOS_N])
        stored += elastic_work[e]
        strain = 0.0
        for q in range(nq):
            sq = s[e, q]
            sxx = sq[0] - P - qv
            syy = sq[1] - P - qv
            sxy = sq[3]
            for i in range(nen):
                fe[e, i, 0] -= (sxx * grads[q, i, 0] + sxy * grads[q, i, 1]) * dvol[q]
                fe[e, i, 1] -= (sxy * grads[q, i, 0] + syy * grads[q, i, 1]) * dvol[q]
            sxx_mean += (sq[0] - P) * dvol[q]
            syy_mean += (sq[1] - P) * dvol[q]
            sxy_mean += sxy * dvol[q]
            strain += eps_p[e, q] * wq[q]
        if par[HOURGLASS] > 0.0 and nq == 1 and nen == 4:
            _hourglass(xe, ve, grads[0], par[HOURGLASS] * rho * c * length, fe[e], diag, e, dt)
        diag[e, D_SXX] = sxx_mean / area
        diag[e, D_SYY] = syy_mean / area
        diag[e, D_SXY] = sxy_mean / area
        mean_stress = 0.5 * (sxx_mean + syy_mean) / area
        strain /= wq.sum()
        diag[e, D_MEAN_STRESS] = mean_stress
        diag[e, D_PLASTIC_STRAIN] = strain
        diag[e, D_STORED] = stored
        if mean_stress >= par[FAIL_TENSION] or strain >= par[FAIL_STRAIN]:
            alive[e] = 0
            diag[e, D_ERODED] = stored
            for i in range(nen):
                fe[e, i, 0] = 0.0
                fe[e, i, 1] = 0.0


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
