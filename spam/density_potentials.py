"""Potentials of the density derivatives, 2D, from W. G. Hoover, "Smooth Particle Applied Mechanics" (2006).

* surface   Phi_s = c_s sum_i (1/2) |grad rho_i|^2 [book 8.2], with grad rho_i = sum_j m_j grad_i w_ij;
* curvature Phi_c = c_c sum_i [(1/2) (rho_xx - rho_yy)_i^2 + 2 (rho_xy)_i^2] [book 5.7], with
  rho_ab,i = sum_{j != i} m_j d^2 w(r_ij)/dx_a dx_b (the self term is isotropic and drops out of both).

Both are rotation invariant and sums of pair terms, so their forces conserve linear and angular momentum.
Derivatives with respect to r_k (H = the Hessian of w, A = (w'' - w'/r)/r^2, d = (x^2 - y^2) A, e = x y A,
sums over the neighbours j of k) give the forces

    F_k = c_s sum_j H(r_kj) . [m_k (grad rho)_j - m_j (grad rho)_k]
        - c_c sum_j {[m_j (rho_xx - rho_yy)_k + m_k (rho_xx - rho_yy)_j] grad d(r_kj)
                     + 4 [m_j (rho_xy)_k + m_k (rho_xy)_j] grad e(r_kj)},

antisymmetric pair by pair. Passes follow `spam.passes`: race-free gathers over i < N writing only row i;
per-particle arrays are indexed by neighbour, so rows of images (j >= N) must hold their sources' values.
Pairs at zero separation are skipped (the second derivatives of w have no limit there).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from spam.kernels import kernel, kernel_id, kernel_third, normalisation
from spam.lattices import TRIANGULAR_SPACING, lattice_box
from spam.neighbours import CellList, separation, wrap


@numba.njit(cache=True, parallel=True)
def density_derivatives(x, mass, table, geometry, grad_rho, curvature):
    """grad_rho[i] = sum_j m_j (w'/r)_ij r_ij; curvature[i] = ((rho_xx - rho_yy)_i, (rho_xy)_i) with
    w_xx - w_yy = (x^2 - y^2) A, w_xy = x y A, A = (w'' - w'/r)/r^2 [book 5.7, 8.2]. Zero-length outputs
    are skipped. table = (nb, count), geometry = (kernel, norm, h, periodic, length)."""
    nb, count = table
    kind, norm, h, periodic, length = geometry
    do_grad, do_curv = grad_rho.size > 0, curvature.size > 0
    for i in numba.prange(count.size):
        g_x = 0.0
        g_y = 0.0
        c_d = 0.0
        c_e = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            r2 = d_x * d_x + d_y * d_y
            _, dw_r, d2w = kernel(kind, norm, h, np.sqrt(r2))
            if do_grad:
                g_x += mass[j] * dw_r * d_x
                g_y += mass[j] * dw_r * d_y
            if do_curv and r2 > 0.0:
                a = mass[j] * (d2w - dw_r) / r2
                c_d += (d_x * d_x - d_y * d_y) * a
                c_e += d_x * d_y * a
        if do_grad:
            grad_rho[i, 0] = g_x
            grad_rho[i, 1] = g_y
        if do_curv:
            curvature[i, 0] = c_d
            curvature[i, 1] = c_e


@numba.njit(cache=True, parallel=True)
def surface_and_curvature_forces(x, mass, table, geometry, coefficients, derivatives, acc):
    """Add to acc[i] the accelerations F_i / m_i of Phi_s [book 8.2] and Phi_c [book 5.7] (module docstring),
    from derivatives = (grad_rho, curvature) of `density_derivatives`, coefficients = (c_surface, c_curvature);
    a zero coefficient skips its terms (and its array may have zero length)."""
    nb, count = table
    kind, norm, h, periodic, length = geometry
    c_surface, c_curvature = coefficients
    grad_rho, curvature = derivatives
    surface, curv = c_surface != 0.0, c_curvature != 0.0
    for i in numba.prange(count.size):
        f_x = 0.0
        f_y = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            r2 = d_x * d_x + d_y * d_y
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            dw, d2w, d3w = kernel_third(kind, norm, h, r)
            if surface:
                dw_r3 = dw / (r2 * r)
                d2w_r2 = d2w / r2
                h_xx = d_y * d_y * dw_r3 + d_x * d_x * d2w_r2
                h_xy = d_x * d_y * (d2w_r2 - dw_r3)
                h_yy = d_x * d_x * dw_r3 + d_y * d_y * d2w_r2
                v_x = mass[i] * grad_rho[j, 0] - mass[j] * grad_rho[i, 0]
                v_y = mass[i] * grad_rho[j, 1] - mass[j] * grad_rho[i, 1]
                f_x += c_surface * (h_xx * v_x + h_xy * v_y)
                f_y += c_surface * (h_xy * v_x + h_yy * v_y)
            if curv:
                a = (d2w - dw / r) / r2
                da_r = (d3w - 3.0 * d2w / r + 3.0 * dw / r2) / (r2 * r)  # A'/r
                dd = d_x * d_x - d_y * d_y
                de = d_x * d_y
                s_d = c_curvature * (mass[j] * curvature[i, 0] + mass[i] * curvature[j, 0])
                s_e = 4.0 * c_curvature * (mass[j] * curvature[i, 1] + mass[i] * curvature[j, 1])
                f_x -= s_d * (2.0 * d_x * a + dd * da_r * d_x) + s_e * (d_y * a + de * da_r * d_x)
                f_y -= s_d * (-2.0 * d_y * a + dd * da_r * d_y) + s_e * (d_x * a + de * da_r * d_y)
        acc[i, 0] += f_x / mass[i]
        acc[i, 1] += f_y / mass[i]


def surface_energy(grad_rho: np.ndarray, c: float) -> np.ndarray:
    """Per-particle share of Phi_s: c |grad rho_i|^2 / 2 [book 8.2]."""
    return 0.5 * c * np.sum(grad_rho * grad_rho, axis=1)


def curvature_energy(curvature: np.ndarray, c: float) -> np.ndarray:
    """Per-particle share of Phi_c: c [(rho_xx - rho_yy)_i^2 / 2 + 2 (rho_xy)_i^2] [book 5.7]."""
    return c * (0.5 * curvature[:, 0] ** 2 + 2.0 * curvature[:, 1] ** 2)


def shear_modulus(kernel_name: str, h: float, eps: float = 1e-3) -> float:
    """G = d^2 (Delta Phi_c / V) / d eps^2 (c_c = 1, unit masses) for the simple shear x -> x + eps y of the
    triangular lattice at unit number density [book 5.7, 9.6], by central differences.

    The sheared lattice is periodic under (L_x, 0) and (eps L_y, L_y): the box is periodic in x and its
    images one box below and above, shifted by -+eps L_y in x, are explicit neighbour points.
    """
    kind = kernel_id(kernel_name)
    norm = normalisation(kind, 2, h)
    rows = 2 * math.ceil(1.5 * h / (0.5 * math.sqrt(3.0) * TRIANGULAR_SPACING))  # box sides >= 3 h
    x0, box = lattice_box("triangular", [rows, rows])
    n = x0.shape[0]
    cells = CellList(2, h, [0.0, -box[1]], [box[0], 2.0 * box[1]], [True, False])
    mass = np.ones(3 * n)
    curvature = np.empty((n, 2))

    def energy(e):
        s = x0 + np.outer(x0[:, 1], [e, 0.0])
        points = np.concatenate([s, s - [e * box[1], box[1]], s + [e * box[1], box[1]]])
        points = wrap(points, cells.lower, cells.periodic, cells.length)
        nb, count = cells.build(points, n)
        density_derivatives(points, mass, (nb, count), (kind, norm, h, cells.periodic, cells.length),
                            np.empty((0, 2)), curvature)
        return curvature_energy(curvature, 1.0).sum()

    return (energy(eps) - 2.0 * energy(0.0) + energy(-eps)) / (eps * eps * box[0] * box[1])
