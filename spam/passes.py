"""The pair passes of the SPAM right-hand side, as race-free gathers over each particle's neighbours.

Points 0..N-1 are real particles, N..M-1 images (ghosts); neighbour tables list j for i < N only. Every
pass loops over i in parallel (`prange` over particles, or over chunks of CHUNK consecutive particles) and
writes only row i, so no two threads touch the same memory and the result does not depend on the thread count.
Arrays for outputs that no listed effect needs are passed with zero length and their branch is skipped.

The arrays a pass writes are separate arguments, never packed in tuples: numba 0.68.1 loses the writes of a
`prange` loop to an array unpacked from a tuple argument (`acc, e = out` then `e[i] += 1.0` leaves `e`
unchanged; measured while trying the packed form, and it silently dropped the difference pressure's work).
Read-only inputs may come in tuples (fields, the neighbour table, the geometry of `Evaluation.geometry`), unpacked
once at the top of the kernel: the inlined per-pair helpers take plain arrays, since unpacking a tuple of arrays
inside the pair loop costs reference counting on every pair (30% of `forces`, measured).
`spam/rates.py` gathers the arguments from the effects' ForceTerms and PairForm (spam/effects/base.py).
"""

from __future__ import annotations

import numba
import numpy as np

from spam.kernels import kernel, weight_power
from spam.neighbours import pair_vector, separation, squared_distance

#: particles per parallel work item: scratch vectors are allocated once per chunk, not once per particle
CHUNK = 64


@numba.njit(cache=True, parallel=True)
def density(x, mass, volume, nb, count, geometry, rho):
    """rho_i = sum_j m_j w_ij, self term included [book 3.6, 3.7]; where `volume` has rows, the Shepard-normalised
    sum rho_i = sum_j m_j w_ij / sum_j V_j w_ij with the volumes V_j = m_j / rho_j of a first sum (Randles and
    Libersky 1996), which takes out the part of the arrangement's density error that varies from particle to
    particle. geometry = (kernel, norm, h, periodic, length)."""
    kind, norm, h, periodic, length = geometry
    dim = x.shape[1]
    w0 = kernel(kind, norm, h, 0.0)[0]
    normalised = volume.size > 0
    for i in numba.prange(rho.size):
        s = mass[i] * w0
        shepard = volume[i] * w0 if normalised else 1.0
        for k in range(count[i]):
            j = nb[i, k]
            w = kernel(kind, norm, h, np.sqrt(squared_distance(x, i, j, dim, periodic, length)))[0]
            s += mass[j] * w
            if normalised:
                shepard += volume[j] * w
        rho[i] = s / shepard


#: the concentration law (clump, power, w_dp) of `gradients` when it computes no concentration gradient
NO_LAW = (0.0, 4.0, 1.0)


@numba.njit(cache=True)
def gradients(fields, table, geometry, terms, grad_v, grad_T, rho_dot, v_average, first, grad_C):
    """Difference-form gradients and rates [book 3.12, 3.7, 8.4], fields = (x, v, T, mass, rho):

    (d v_b/d x_a)_i = sum_j (m_ij/rho_ij) (v_j - v_i)_b (grad_i w_ij)_a,   likewise grad T,
    rho_dot_i = sum_j m_j (v_i - v_j) . grad_i w_ij,   <v>_i = v_i + sum_j (m_ij/rho_ij) (v_j - v_i) w_ij,
    with rho_ij = (rho_i + rho_j)/2, m_ij = (m_i + m_j)/2; terms = (shear_rate, law): a sheared box adds the
    stream velocity difference. On the same pairs, for the remedies beyond the book: the first kernel moments M_i
    of the gradient correction (`first`, as spam/gradient_correction.py:kernel_moments) and the shifting's
    concentration gradient with law = (clump, power, w_dp) (`grad_C`, as
    spam/effects/particle_shifting.py:concentration_gradient), to the bit what their own passes give
    (tests/benchmarks/test_specialised_passes.py). Outputs with zero length are skipped; 2D runs the scalar form
    `_gradients_2d`.
    """
    if fields[0].shape[1] == 2:
        _gradients_2d(fields, table, geometry, terms, grad_v, grad_T, rho_dot, v_average, first, grad_C)
    else:
        _gradients_any_dim(fields, table, geometry, terms, grad_v, grad_T, rho_dot, v_average, first, grad_C)


@numba.njit(cache=True, inline="always")
def clumping_factor(w, law):
    """The anti-clumping factor 1 + R (w / w(dp))^n of the shifting's concentration gradient, law = (R, n, w(dp))."""
    clump, power, w_dp = law
    return 1.0 + clump * weight_power(w / w_dp, power)


@numba.njit(cache=True, inline="always")
def _remedy_sums(i, v_dw, dx, r2, w, law, first, grad_C):
    """Add the pair's terms of the first moments and of the concentration gradient (`gradients`), where asked
    for; v_dw = V_j w'_ij / r_ij, so that V_j grad_i w_ij = v_dw (x_i - x_j)."""
    dim = dx.size
    if first.size and r2 != 0.0:
        for a in range(dim):
            for b in range(dim):
                first[i, a, b] -= v_dw * dx[a] * dx[b]
    if grad_C.size:
        c = v_dw
        if law[0] != 0.0:
            c *= clumping_factor(w, law)
        for a in range(dim):
            grad_C[i, a] += c * dx[a]


@numba.njit(cache=True, inline="always")
def _remedy_sums_2d(sums, v_dw, d_x, d_y, r2, w, law, do_M, do_C):
    """`_remedy_sums` in 2D on the scalar sums (m_xx, m_xy, m_yx, m_yy, c_x, c_y): the same operations."""
    m_xx, m_xy, m_yx, m_yy, c_x, c_y = sums
    if do_M and r2 != 0.0:
        m_xx -= v_dw * d_x * d_x
        m_xy -= v_dw * d_x * d_y
        m_yx -= v_dw * d_y * d_x
        m_yy -= v_dw * d_y * d_y
    if do_C:
        c = v_dw
        if law[0] != 0.0:
            c *= clumping_factor(w, law)
        c_x += c * d_x
        c_y += c * d_y
    return m_xx, m_xy, m_yx, m_yy, c_x, c_y


@numba.njit(cache=True, parallel=True)
def _gradients_any_dim(fields, table, geometry, terms, grad_v, grad_T, rho_dot, v_average, first, grad_C):
    """`gradients` in any dimension, with scratch vectors per chunk of particles."""
    x, v, T, mass, rho = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    shear_rate, law = terms
    n, dim = count.size, x.shape[1]
    do_v, do_T, do_rho, do_avg = grad_v.size > 0, grad_T.size > 0, rho_dot.size > 0, v_average.size > 0
    need_dv, remedies = do_v or do_rho or do_avg, first.size > 0 or grad_C.size > 0
    for chunk in numba.prange((n + CHUNK - 1) // CHUNK):
        dx = np.empty(dim)
        dv = np.empty(dim)
        for i in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            if do_v:
                grad_v[i, :, :] = 0.0
            if do_T:
                grad_T[i, :] = 0.0
            if first.size:
                first[i, :, :] = 0.0
            if grad_C.size:
                grad_C[i, :] = 0.0
            if do_avg:
                v_average[i, :] = v[i, :]
            rdot = 0.0
            for k in range(count[i]):
                j = nb[i, k]
                r2 = pair_vector(x, i, j, dim, periodic, length, dx)
                w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
                if remedies:
                    _remedy_sums(i, mass[j] / rho[j] * dw_r, dx, r2, w, law, first, grad_C)
                if need_dv:
                    for a in range(dim):
                        dv[a] = v[j, a] - v[i, a]
                    if dim > 1:
                        dv[0] -= shear_rate * dx[1]
                f = 0.5 * (mass[i] + mass[j]) / (0.5 * (rho[i] + rho[j]))
                if do_v:
                    for a in range(dim):
                        for b in range(dim):
                            grad_v[i, a, b] += f * dv[b] * dw_r * dx[a]
                if do_T:
                    dT = T[j] - T[i]
                    for a in range(dim):
                        grad_T[i, a] += f * dT * dw_r * dx[a]
                if do_rho:
                    for a in range(dim):
                        rdot -= mass[j] * dv[a] * dw_r * dx[a]
                if do_avg:
                    for a in range(dim):
                        v_average[i, a] += f * dv[a] * w
            if do_rho:
                rho_dot[i] = rdot


@numba.njit(cache=True, parallel=True)
def _gradients_2d(fields, table, geometry, terms, grad_v, grad_T, rho_dot, v_average, first, grad_C):
    """`gradients` in 2D with scalar sums, which the compiler keeps in registers: the same operations in the same
    order as `_gradients_any_dim`, so identical to the bit (tests/benchmarks/test_specialised_passes.py)."""
    x, v, T, mass, rho = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    shear_rate, law = terms
    do_v, do_T, do_rho, do_avg = grad_v.size > 0, grad_T.size > 0, rho_dot.size > 0, v_average.size > 0
    do_M, do_C = first.size > 0, grad_C.size > 0
    for i in numba.prange(count.size):
        g_xx, g_xy, g_yx, g_yy = 0.0, 0.0, 0.0, 0.0  # g_ab = d v_b / d x_a
        t_x, t_y = 0.0, 0.0
        rdot = 0.0
        avg_x, avg_y = v[i, 0], v[i, 1]
        sums = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # the remedies' (m_xx, m_xy, m_yx, m_yy, c_x, c_y)
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            r2 = 0.0 + d_x * d_x + d_y * d_y
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
            if do_M or do_C:
                sums = _remedy_sums_2d(sums, mass[j] / rho[j] * dw_r, d_x, d_y, r2, w, law, do_M, do_C)
            dv_x = v[j, 0] - v[i, 0] - shear_rate * d_y
            dv_y = v[j, 1] - v[i, 1]
            f = 0.5 * (mass[i] + mass[j]) / (0.5 * (rho[i] + rho[j]))
            if do_v:
                g_xx += f * dv_x * dw_r * d_x
                g_xy += f * dv_y * dw_r * d_x
                g_yx += f * dv_x * dw_r * d_y
                g_yy += f * dv_y * dw_r * d_y
            if do_T:
                dT = T[j] - T[i]
                t_x += f * dT * dw_r * d_x
                t_y += f * dT * dw_r * d_y
            if do_rho:
                rdot -= mass[j] * dv_x * dw_r * d_x
                rdot -= mass[j] * dv_y * dw_r * d_y
            if do_avg:
                avg_x += f * dv_x * w
                avg_y += f * dv_y * w
        if do_v:
            grad_v[i, 0, 0], grad_v[i, 0, 1], grad_v[i, 1, 0], grad_v[i, 1, 1] = g_xx, g_xy, g_yx, g_yy
        if do_T:
            grad_T[i, 0], grad_T[i, 1] = t_x, t_y
        if do_rho:
            rho_dot[i] = rdot
        if do_avg:
            v_average[i, 0], v_average[i, 1] = avg_x, avg_y
        if do_M:
            first[i, 0, 0], first[i, 0, 1], first[i, 1, 0], first[i, 1, 1] = sums[0], sums[1], sums[2], sums[3]
        if do_C:
            grad_C[i, 0], grad_C[i, 1] = sums[4], sums[5]


@numba.njit(cache=True, inline="always")
def _artificial_viscosity(i, j, v, mass, rho, sound, coefficients, stream, dx, dw_r):
    """2 DeltaP_ij / rho_ij^2 of the pair artificial viscosity [book 3.13], coefficients = (linear, quadratic, h),
    for an approaching pair (zero otherwise); `stream` is the stream velocity difference of a sheared box."""
    av_linear, av_quadratic, h = coefficients
    vr = 0.0
    for a in range(dx.size):  # (v_i - v_j) . r_ij
        dva = v[i, a] - v[j, a]
        if a == 0 and dx.size > 1:
            dva += stream
        vr += dva * dx[a]
    if vr >= 0.0:
        return 0.0
    m_ij = 0.5 * (mass[i] + mass[j])
    rho_ij = 0.5 * (rho[i] + rho[j])
    c_ij = 0.5 * (sound[i] + sound[j])
    u = vr * dw_r
    dP = av_linear * m_ij * h * c_ij * u + av_quadratic * m_ij * m_ij * h * h / rho_ij * u * u
    return 2.0 * dP / (rho_ij * rho_ij)


@numba.njit(cache=True, inline="always")
def _pair_acceleration(i, j, mass, s_tensor, s_pair, grad, pair):
    """pair = m_j [s_pair I + (sigma/rho^2)_i + (sigma/rho^2)_j] . grad_i w_ij (the tensor when it has rows)."""
    dim = grad.size
    for a in range(dim):
        t = s_pair * grad[a]
        if s_tensor.size > 0:
            for b in range(dim):
                t += (s_tensor[i, a, b] + s_tensor[j, a, b]) * grad[b]
        pair[a] = mass[j] * t


@numba.njit(cache=True, inline="always")
def _pair_energy_rate(edot, i, j, v, mass, s_tensor, q, stream, grad, s_pair):
    """edot plus the pair's 1/2 m_j [s_pair I + (sigma/rho^2)_i + (sigma/rho^2)_j] : (v_j - v_i) grad_i w_ij (less
    the stream velocity difference of a sheared box) and, with a heat flux, - m_j [(Q/rho^2)_i + (Q/rho^2)_j] .
    grad_i w_ij."""
    dim = grad.size
    work = 0.0
    for a in range(dim):
        dva = v[j, a] - v[i, a]
        if a == 0 and dim > 1:
            dva -= stream
        if s_tensor.size > 0:
            for b in range(dim):
                work += (s_tensor[i, a, b] + s_tensor[j, a, b]) * dva * grad[b]
        work += s_pair * dva * grad[a]
    edot += 0.5 * mass[j] * work
    if q.size > 0:
        for a in range(dim):
            edot -= mass[j] * (q[i, a] + q[j, a]) * grad[a]
    return edot


@numba.njit(cache=True, inline="always")
def _core_repulsion(r2, dx, core_eps, core_sigma, m_i, pair):
    """Add to the pair acceleration the repulsion of the core potential eps (1 - r^2/sigma^2)^4 [book 3.14];
    return half the pair's core energy."""
    sig2 = core_sigma * core_sigma
    u = 1.0 - r2 / sig2
    f = 8.0 * core_eps / sig2 * u * u * u / m_i
    for a in range(dx.size):
        pair[a] += f * dx[a]
    return 0.5 * core_eps * u * u * u * u


@numba.njit(cache=True, parallel=True)
def forces(fields, table, geometry, shear_rate, terms, acc, e_dot, core_energy, mirror_energy, virial):
    """Motion and energy equations [book 3.9], fields = (x, v, mass, rho, s_iso, s_tensor, q, sound):

    dv_i/dt = sum_j m_j [(sigma/rho^2)_i + (sigma/rho^2)_j] . grad_i w_ij                      (sigma = -P)
    de_i/dt = 1/2 sum_j m_j [(sigma/rho^2)_i + (sigma/rho^2)_j] : (v_j - v_i) grad_i w_ij
              - sum_j m_j [(Q/rho^2)_i + (Q/rho^2)_j] . grad_i w_ij

    s_iso = -P/rho^2 for an isotropic stress, s_tensor = sigma/rho^2 otherwise (the other has zero length). `terms`
    add the pair artificial viscosity, Monaghan's artificial stress -(R_i + R_j) (w_ij / w(dp))^n (2000; book 8.3;
    R_i = epsilon |P_i| / rho_i^2 where P_i < 0, art_w = w(dp)) and the core potential; core energies (half of
    each pair, images apart) and the virial 1/2 sum_j r_ij (x) F_ij (P V = sum m v v + virial) where asked for."""
    x, v, mass, rho, s_iso, s_tensor, q, sound = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    av_linear, av_quadratic, core_eps, core_sigma, is_ghost_mirror, art_R, art_n, art_w = terms
    n, dim = acc.shape
    iso, pair_av, art, core = s_iso.size > 0, av_linear != 0.0 or av_quadratic != 0.0, art_R.size > 0, core_eps != 0.0
    energy, want_core_energy, want_virial = e_dot.size > 0, core_energy.size > 0, virial.size > 0
    if dim == 2 and not (pair_av or core or want_core_energy or want_virial or art):
        _stress_forces_2d(fields, table, geometry, shear_rate, acc, e_dot)
        return
    virial[:] = 0.0
    for chunk in numba.prange((n + CHUNK - 1) // CHUNK):
        dx, grad, pair, a_i = np.empty(dim), np.empty(dim), np.empty(dim), np.empty(dim)
        for i in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            a_i[:] = 0.0
            edot, ecore, emirror = 0.0, 0.0, 0.0
            for k in range(count[i]):
                j = nb[i, k]
                r2 = pair_vector(x, i, j, dim, periodic, length, dx)
                w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
                for a in range(dim):
                    grad[a] = dw_r * dx[a]
                stream = shear_rate * dx[1] if dim > 1 else 0.0
                s_pair = s_iso[i] + s_iso[j] if iso else 0.0
                if pair_av:
                    s_pair -= _artificial_viscosity(i, j, v, mass, rho, sound, (av_linear, av_quadratic, h), stream,
                                                    dx, dw_r)
                if art:
                    s_pair -= (art_R[i] + art_R[j]) * weight_power(w / art_w, art_n)
                _pair_acceleration(i, j, mass, s_tensor, s_pair, grad, pair)
                if energy:
                    edot = _pair_energy_rate(edot, i, j, v, mass, s_tensor, q, stream, grad, s_pair)
                if core and r2 < core_sigma * core_sigma:
                    half = _core_repulsion(r2, dx, core_eps, core_sigma, mass[i], pair)
                    if want_core_energy and j >= n and is_ghost_mirror[j - n]:
                        emirror += half
                    elif want_core_energy:
                        ecore += half
                for a in range(dim):
                    a_i[a] += pair[a]
                    if want_virial:
                        for b in range(dim):
                            virial[i, a, b] += 0.5 * mass[i] * dx[a] * pair[b]
            acc[i, :] = a_i
            if energy:
                e_dot[i] = edot
            if want_core_energy:
                core_energy[i] = ecore
                mirror_energy[i] = emirror


@numba.njit(cache=True, parallel=True)
def _stress_forces_2d(fields, table, geometry, shear_rate, acc, e_dot):
    """`forces` for the commonest cases, specialised: 2D, an isotropic stress s = -P/rho^2 or a tensor one
    sigma/rho^2, an optional heat flux q, nothing else. Same operations in the same order as the general loop
    (less its isotropic term, zero beside a tensor), so the results are identical to the bit
    (tests/benchmarks/test_specialised_passes.py); written with scalars so that the compiler keeps the pair vectors
    and the stress sums in registers."""
    x, v, mass, rho, s_iso, s_tensor, q, sound = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n = acc.shape[0]
    tensor = s_tensor.size > 0
    heat = q.size > 0
    energy = e_dot.size > 0
    for i in numba.prange(n):
        a_x = 0.0
        a_y = 0.0
        edot = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            d_x = separation(x, i, j, 0, periodic, length)
            d_y = separation(x, i, j, 1, periodic, length)
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(0.0 + d_x * d_x + d_y * d_y))
            g_x = dw_r * d_x
            g_y = dw_r * d_y
            dv_x = v[j, 0] - v[i, 0] - shear_rate * d_y
            dv_y = v[j, 1] - v[i, 1]
            if tensor:
                s_xx = s_tensor[i, 0, 0] + s_tensor[j, 0, 0]
                s_xy = s_tensor[i, 0, 1] + s_tensor[j, 0, 1]
                s_yx = s_tensor[i, 1, 0] + s_tensor[j, 1, 0]
                s_yy = s_tensor[i, 1, 1] + s_tensor[j, 1, 1]
                a_x += mass[j] * (s_xx * g_x + s_xy * g_y)
                a_y += mass[j] * (s_yx * g_x + s_yy * g_y)
                work = 0.0 + s_xx * dv_x * g_x + s_xy * dv_x * g_y + s_yx * dv_y * g_x + s_yy * dv_y * g_y
            else:
                s_pair = s_iso[i] + s_iso[j]
                a_x += mass[j] * (s_pair * g_x)
                a_y += mass[j] * (s_pair * g_y)
                work = 0.0 + s_pair * dv_x * g_x + s_pair * dv_y * g_y
            if energy:
                edot += 0.5 * mass[j] * work
                if heat:
                    edot -= mass[j] * (q[i, 0] + q[j, 0]) * g_x
                    edot -= mass[j] * (q[i, 1] + q[j, 1]) * g_y
        acc[i, 0] = a_x
        acc[i, 1] = a_y
        if energy:
            e_dot[i] = edot


@numba.njit(cache=True, parallel=True)
def boundary_exchange(fields, table, geometry, source, heat, work):
    """Energy that boundary points (mirror images, fixed wall particles) pass to the moving particles, per
    boundary class c = source[j] >= 0 (source[j] < 0: an ordinary particle) [book 5.10 energy budget],
    fields = (x, v, mass, s_iso, s_tensor, q):

    heat[i, c] = -m_i sum_{j in c} m_j [(Q/rho^2)_i + (Q/rho^2)_j] . grad_i w_ij
    work[i, c] =  m_i sum_{j in c} m_j [v_i . (sigma_i/rho_i^2 + sigma_j/rho_j^2) . grad_i w_ij
                                         + 1/2 (sigma_i/rho_i^2 + sigma_j/rho_j^2) : (v_j - v_i) grad_i w_ij]

    These are the pair terms of `forces` that particle-particle pairs cancel exactly, so the total energy
    changes by the sum over classes of heat + work (plus the work of body forces). Stress and heat flux only:
    the pair artificial viscosity and the core potential are not boundary terms of any shipped scene.
    """
    x, v, mass, s_iso, s_tensor, q = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n, n_class = heat.shape
    dim = x.shape[1]
    tensor = s_tensor.size > 0
    has_heat = q.size > 0
    for i in numba.prange(n):
        dx = np.empty(dim)
        grad = np.empty(dim)
        for c in range(n_class):
            heat[i, c] = 0.0
            work[i, c] = 0.0
        if source[i] >= 0:
            continue
        for k in range(count[i]):
            j = nb[i, k]
            c = source[j]
            if c < 0:
                continue
            r2 = pair_vector(x, i, j, dim, periodic, length, dx)
            w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
            for a in range(dim):
                grad[a] = dw_r * dx[a]
            p = 0.0
            for a in range(dim):
                force_a = 0.0
                for b in range(dim):
                    s_ab = (s_tensor[i, a, b] + s_tensor[j, a, b]) if tensor else \
                        ((s_iso[i] + s_iso[j]) if a == b else 0.0)
                    force_a += s_ab * grad[b]
                    p += 0.5 * s_ab * (v[j, a] - v[i, a]) * grad[b]
                p += v[i, a] * force_a
            work[i, c] += mass[i] * mass[j] * p
            if has_heat:
                qq = 0.0
                for a in range(dim):
                    qq += (q[i, a] + q[j, a]) * grad[a]
                heat[i, c] -= mass[i] * mass[j] * qq


@numba.njit(cache=True, inline="always")
def _pair_torque(x, i, j, mass, s_tensor, kind, norm, h, periodic, length):
    """(tau_ij, x_ij, y_ij, r_ij^2): the torque (r_ij x F_ij)_z of the 2D SPAM pair force
    F_ij = m_i m_j [(sigma/rho^2)_i + (sigma/rho^2)_j] . grad_i w_ij [book 8.9]."""
    d0 = separation(x, i, j, 0, periodic, length)
    d1 = separation(x, i, j, 1, periodic, length)
    r2 = d0 * d0 + d1 * d1
    w, dw_r, _ = kernel(kind, norm, h, np.sqrt(r2))
    g0, g1 = dw_r * d0, dw_r * d1
    f0 = (s_tensor[i, 0, 0] + s_tensor[j, 0, 0]) * g0 + (s_tensor[i, 0, 1] + s_tensor[j, 0, 1]) * g1
    f1 = (s_tensor[i, 1, 0] + s_tensor[j, 1, 0]) * g0 + (s_tensor[i, 1, 1] + s_tensor[j, 1, 1]) * g1
    return mass[i] * mass[j] * (d0 * f1 - d1 * f0), d0, d1, r2


@numba.njit(cache=True, parallel=True)
def pair_torques(fields, table, geometry, torque, magnitude):
    """2D, particle pairs only: torque[i] = 1/2 sum_j tau_ij and magnitude[i] = 1/2 sum_j |tau_ij| (`_pair_torque`:
    the torque of the non-central SPAM pair force). The sum of `torque` is the rate of change of angular
    momentum the pair forces cause [book 8.9]. fields = (x, mass, s_tensor)."""
    x, mass, s_tensor = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n = torque.size
    for i in numba.prange(n):
        t_sum = 0.0
        t_abs = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            if j >= n:
                continue
            tau = _pair_torque(x, i, j, mass, s_tensor, kind, norm, h, periodic, length)[0]
            t_sum += 0.5 * tau
            t_abs += 0.5 * abs(tau)
        torque[i] = t_sum
        magnitude[i] = t_abs


@numba.njit(cache=True, parallel=True)
def torque_correction(fields, table, geometry, scale, acc):
    """Add to each pair the tangential force pair +-g_ij, g_ij = -scale |tau_ij| (z x r_ij) / r_ij^2, whose torque
    is -scale |tau_ij|: with scale = (sum tau) / (sum |tau|) the corrections cancel the pair forces' total torque
    exactly, each pair in proportion to its own (Hoover, Hoover and Merritt 2004; book 8.9). Linear momentum
    is untouched (equal and opposite forces). fields = (x, mass, s_tensor)."""
    x, mass, s_tensor = fields
    nb, count = table
    kind, norm, h, periodic, length = geometry
    n = acc.shape[0]
    for i in numba.prange(n):
        c0 = 0.0
        c1 = 0.0
        for k in range(count[i]):
            j = nb[i, k]
            if j >= n:
                continue
            tau, d0, d1, r2 = _pair_torque(x, i, j, mass, s_tensor, kind, norm, h, periodic, length)
            c = -scale * abs(tau) / r2
            c0 += -c * d1
            c1 += c * d0
        acc[i, 0] += c0 / mass[i]
        acc[i, 1] += c1 / mass[i]
