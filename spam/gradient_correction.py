"""Kernel-gradient correction: pair gradients exact for linear fields on any arrangement, beyond the book.

The difference-form pressure force -(1/rho_i) sum_j V_j (P_j - P_i) grad_i w_ij (spam/pair_forms.py) is free of
the zeroth-moment error, but not of the first: on a disordered arrangement the moment matrix

    M_i = sum_j V_j grad_i w_ij (x_j - x_i)^T,    V_j = m_j / rho_j,

is not the identity it is on a lattice (sum_j V_j (w'/r) r_ij r_ij = -I), and a linear pressure, the
hydrostatic rho g y of a stratified layer above all, pushes with an error (M_i - I) grad P that no N removes at
fixed h/dx. Multiplying each particle's kernel gradients by L_i = M_i^-1 (Randles and Libersky, Comput. Methods
Appl. Mech. Eng. 139, 1996; Bonet and Lok, Comput. Methods Appl. Mech. Eng. 180, 1999) makes the pair gradient
and divergence exact for every linear field: the pressure force for a hydrostatic pressure and the compression
work for a uniform expansion. What it gives up: the corrected pair forces are no more antisymmetric than the
difference form's, so momentum and energy are conserved only to the discretisation error. Where M_i is nearly
singular (a particle with too few neighbours on one side, e.g. at a free surface) L_i falls back to the
identity, the uncorrected gradient.
"""

from __future__ import annotations

import numba
import numpy as np

from spam.kernels import kernel
from spam.neighbours import pair_vector, separation
from spam.passes import CHUNK

SINGULAR = 0.1  # |det M_i| below which a particle keeps its uncorrected gradient (det M = 1 on a lattice)


@numba.njit(cache=True)
def kernel_moments(x, mass, rho, table, geometry, zeroth, first):
    """The arrangement's kernel moments at the first len(first) points, images and wall particles included as
    neighbours: first[i] = M_i = sum_j V_j grad_i w_ij (x_j - x_i)^T (the identity on a lattice) and, where zeroth
    has rows, zeroth[i] = sum_j V_j grad_i w_ij (zero on a lattice), V_j = m_j / rho_j. table = (nb, count),
    geometry = (kernel, norm, h, periodic, length). 2D runs the scalar form `_kernel_moments_2d`."""
    if x.shape[1] == 2:
        _kernel_moments_2d(x, mass, rho, table, geometry, zeroth, first)
    else:
        _kernel_moments_any_dim(x, mass, rho, table, geometry, zeroth, first)


@numba.njit(cache=True, parallel=True)
def _kernel_moments_2d(x, mass, rho, table, geometry, zeroth, first):
    """`kernel_moments` in 2D with scalar sums: the same operations in the same order as `_kernel_moments_any_dim`,
    so identical to the bit (tests/benchmarks/test_specialised_passes.py)."""
    nb, count = table
    kind, norm, h, periodic, length = geometry
    with_zeroth = zeroth.size > 0
    for i in numba.prange(first.shape[0]):
        m_xx, m_xy, m_yx, m_yy, z_x, z_y = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            r2 = 0.0 + d_x * d_x + d_y * d_y
            if r2 == 0.0:
                continue
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
            f = mass[j] / rho[j] * dw_r
            z_x += f * d_x
            m_xx -= f * d_x * d_x
            m_xy -= f * d_x * d_y
            z_y += f * d_y
            m_yx -= f * d_y * d_x
            m_yy -= f * d_y * d_y
        first[i, 0, 0], first[i, 0, 1], first[i, 1, 0], first[i, 1, 1] = m_xx, m_xy, m_yx, m_yy
        if with_zeroth:
            zeroth[i, 0], zeroth[i, 1] = z_x, z_y


@numba.njit(cache=True, parallel=True)
def _kernel_moments_any_dim(x, mass, rho, table, geometry, zeroth, first):
    """`kernel_moments` in any dimension, with scratch arrays per chunk of particles."""
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n, dim = first.shape[0], first.shape[1]
    with_zeroth = zeroth.size > 0
    for chunk in numba.prange((n + CHUNK - 1) // CHUNK):  # scratch vectors once per chunk
        dx, M, z = np.empty(dim), np.empty((dim, dim)), np.empty(dim)
        for i in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            M[:] = 0.0
            z[:] = 0.0
            for k in range(count[i]):
                j = nb[i, k]
                r2 = pair_vector(x, i, j, dim, periodic, length, dx)
                if r2 == 0.0:
                    continue
                w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
                f = mass[j] / rho[j] * dw_r  # V_j grad_i w_ij = f (x_i - x_j), and x_j - x_i = -dx
                for a in range(dim):
                    z[a] += f * dx[a]
                    for b in range(dim):
                        M[a, b] -= f * dx[a] * dx[b]
            first[i] = M
            if with_zeroth:
                zeroth[i] = z


@numba.njit(cache=True, parallel=True)
def correction_matrices(first, L):
    """L_i = M_i^-1 from the first moments of `kernel_moments` (explicit inverses, D <= 3); the identity where
    |det M_i| < SINGULAR."""
    n, dim = L.shape[0], L.shape[1]
    for i in numba.prange(n):
        M = first[i]
        if dim == 1:
            det = M[0, 0]
        elif dim == 2:
            det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        else:
            det = (M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]) - M[0, 1] * (M[1, 0] * M[2, 2] - M[1, 2] * M[2, 0])
                   + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]))
        for a in range(dim):
            for b in range(dim):
                L[i, a, b] = 1.0 if a == b else 0.0
        if abs(det) < SINGULAR:
            continue
        if dim == 1:
            L[i, 0, 0] = 1.0 / det
        elif dim == 2:
            L[i, 0, 0], L[i, 0, 1] = M[1, 1] / det, -M[0, 1] / det
            L[i, 1, 0], L[i, 1, 1] = -M[1, 0] / det, M[0, 0] / det
        else:
            for a in range(3):  # cofactors: L_ab = C_ba / det
                for b in range(3):
                    r0, r1 = (b + 1) % 3, (b + 2) % 3
                    c0, c1 = (a + 1) % 3, (a + 2) % 3
                    L[i, a, b] = (M[r0, c0] * M[r1, c1] - M[r0, c1] * M[r1, c0]) / det
