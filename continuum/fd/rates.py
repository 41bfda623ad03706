"""Right-hand side of the Eulerian Navier-Stokes-Fourier equations on the staggered mesh (book 2.12, SPEC B.6.5).

    d rho/dt = - div(rho v)                                   at zone centres
    d v/dt   = - v.grad v + div(sigma)/rho + g                at nodes
    d e/dt   = - v.grad e + [grad v : sigma - div Q]/rho       at nodes      (ideal gas, e = T, c_v = 1)

sigma = -rho e I + eta [grad v + grad v^T - (div v) I] (2D, lambda = -eta), Q = -kappa grad T. Three steps per
evaluation: (1) continuity from face-midpoint rho and v_perp (two-point averages); (2) zone-centred gradients as first
differences of face-midpoint (two-node) averages, giving zone stress and heat flux; (3) node divergences from the four
surrounding zones, node density the four-zone average. Top and bottom nodes are held (no slip, fixed T); rigid side
nodes are held at v = 0 and either held at their temperature (conducting) or insulated (mirror zones: Q_x odd, Q_y even).
"""

from __future__ import annotations

import numba

#: rows of the zone work array
SXX, SXY, SYY, QX, QY, WORK, VXX, VXY, VYX, VYY, TX, TY = range(12)
ZONE_FIELDS = 12


@numba.njit(cache=True, inline="always")
def _corners(f, j, i, ip):
    """Node field f at the SW (j, i), SE (j, ip), NW (j+1, i) and NE (j+1, ip) corners of zone (j, i)."""
    return f[j, i], f[j, ip], f[j + 1, i], f[j + 1, ip]


@numba.njit(cache=True, inline="always")
def _gradient(corners, dx, dy):
    """Zone-centred (d/dx, d/dy) of a node field as first differences of its face-midpoint (two-node) averages."""
    sw, se, nw, ne = corners
    return ((ne + se) - (nw + sw)) / (2.0 * dx), ((ne + nw) - (se + sw)) / (2.0 * dy)


@numba.njit(cache=True, inline="always")
def _continuity(rho, cx, cy, j, i, im, iz_e, dx, dy):
    """Step 1: d rho/dt = -div(rho v) of zone (j, i) from face fluxes rho v_perp (wall faces carry v = 0)."""
    ny = rho.shape[0]
    r = rho[j, i]
    f_east = 0.5 * (r + rho[j, iz_e]) * 0.5 * (cx[1] + cx[3])
    f_west = 0.5 * (rho[j, im] + r) * 0.5 * (cx[0] + cx[2])
    f_north = 0.5 * (r + rho[min(j + 1, ny - 1), i]) * 0.5 * (cy[2] + cy[3])
    f_south = 0.5 * (rho[max(j - 1, 0), i] + r) * 0.5 * (cy[0] + cy[1])
    return -(f_east - f_west) / dx - (f_north - f_south) / dy


@numba.njit(cache=True, inline="always")
def _stress(r, ce, vxx, vxy, vyx, vyy, viscous, eta_per_rho, eta):
    """Zone stress sigma = -rho e I + h [grad v + grad v^T - (div v) I], h = eta (or eta rho): (sxx, sxy, syy)."""
    pressure = r * 0.25 * (ce[0] + ce[1] + ce[2] + ce[3])
    sxx = -pressure
    syy = -pressure
    sxy = 0.0
    if viscous:
        h = eta * r if eta_per_rho else eta
        sxx += h * (vxx - vyy)
        syy += h * (vyy - vxx)
        sxy = h * (vxy + vyx)
    return sxx, sxy, syy


@numba.njit(cache=True, inline="always")
def _heat_flux(r, tx, ty, conducting, kappa_per_rho, kappa):
    """Fourier heat flux Q = -k grad T of a zone, k = kappa (or kappa rho)."""
    if not conducting:
        return 0.0, 0.0
    k = kappa * r if kappa_per_rho else kappa
    return -k * tx, -k * ty


def zone_pass(rho, vx, vy, e, grid, viscosity, conduction, gravity, zone, drho):
    """Steps 1 and 2: zone continuity rate, zone gradients, stress, heat flux and work grad v : sigma.

    grid = (dx, dy, periodic, side_conducting), viscosity = (viscous, eta_per_rho, eta), conduction =
    (conducting, kappa_per_rho, kappa), gravity = (gx, gy); the arrays written, zone and drho, are flat arguments
    (numba loses prange writes to arrays unpacked from a tuple, tests/test_architecture.py).
    Returns the energy-budget rates: the heat entering the fluid through the floor, the ceiling, the left and the
    right wall (the first and last zone rows' Q_y dx, the first and last columns' Q_x dy when the sides conduct,
    each signed into the fluid; the names `heat_y_lower` ... of every solver's series) and the power of gravity,
    sum over zones of rho g . v dx dy (v the four-node average).
    """
    dx, dy, periodic, side_conducting = grid
    viscous, eta_per_rho, eta = viscosity
    conducting, kappa_per_rho, kappa = conduction
    gx, gy = gravity
    ny, nx = rho.shape
    heat_y_lower = 0.0
    heat_y_upper = 0.0
    heat_x_lower = 0.0
    heat_x_upper = 0.0
    gravity_power = 0.0
    for j in numba.prange(ny):
        for i in range(nx):
            ip = (i + 1) % nx if periodic else i + 1
            im = (i - 1) % nx if periodic else max(i - 1, 0)
            iz_e = (i + 1) % nx if periodic else min(i + 1, nx - 1)
            cx, cy, ce = _corners(vx, j, i, ip), _corners(vy, j, i, ip), _corners(e, j, i, ip)
            drho[j, i] = _continuity(rho, cx, cy, j, i, im, iz_e, dx, dy)
            vxx, vxy = _gradient(cx, dx, dy)
            vyx, vyy = _gradient(cy, dx, dy)
            tx, ty = _gradient(ce, dx, dy)
            r = rho[j, i]
            sxx, sxy, syy = _stress(r, ce, vxx, vxy, vyx, vyy, viscous, eta_per_rho, eta)
            qx, qy = _heat_flux(r, tx, ty, conducting, kappa_per_rho, kappa)
            zone[SXX, j, i] = sxx
            zone[SXY, j, i] = sxy
            zone[SYY, j, i] = syy
            zone[QX, j, i] = qx
            zone[QY, j, i] = qy
            zone[WORK, j, i] = vxx * sxx + (vxy + vyx) * sxy + vyy * syy
            zone[VXX, j, i] = vxx
            zone[VXY, j, i] = vxy
            zone[VYX, j, i] = vyx
            zone[VYY, j, i] = vyy
            zone[TX, j, i] = tx
            zone[TY, j, i] = ty
            gravity_power += r * (gx * (cx[0] + cx[1] + cx[2] + cx[3]) + gy * (cy[0] + cy[1] + cy[2] + cy[3])) \
                * 0.25 * dx * dy
            if j == 0:
                heat_y_lower += qy * dx
            if j == ny - 1:
                heat_y_upper -= qy * dx
            if side_conducting and not periodic:
                if i == 0:
                    heat_x_lower += qx * dy
                if i == nx - 1:
                    heat_x_upper -= qx * dy
    return heat_y_lower, heat_y_upper, heat_x_lower, heat_x_upper, gravity_power


@numba.njit(cache=True, inline="always")
def _ddx(zone, f, j, ie, iw, dx):
    """x-difference at node (j, .) of zone field f between its east and west zone pairs."""
    return ((zone[f, j, ie] + zone[f, j - 1, ie]) - (zone[f, j, iw] + zone[f, j - 1, iw])) / (2.0 * dx)


@numba.njit(cache=True, inline="always")
def _ddy(zone, f, j, ie, iw, dy):
    """y-difference at node (j, .) of zone field f between its north and south zone pairs."""
    return ((zone[f, j, ie] + zone[f, j, iw]) - (zone[f, j - 1, ie] + zone[f, j - 1, iw])) / (2.0 * dy)


@numba.njit(cache=True, inline="always")
def _avg(zone, f, j, ie, iw):
    """Four-zone average of zone field f at node (j, .)."""
    return 0.25 * (zone[f, j, ie] + zone[f, j, iw] + zone[f, j - 1, ie] + zone[f, j - 1, iw])


def node_pass(rho, vx, vy, zone, grid, gravity, dvx, dvy, de):
    """Step 3: node divergences of stress and heat flux, advection and work from the four surrounding zones;
    grid and gravity as for zone_pass."""
    dx, dy, periodic, side_conducting = grid
    gx, gy = gravity
    ny, nx = rho.shape
    ncol = vx.shape[1]
    for i in range(ncol):
        dvx[0, i] = 0.0
        dvy[0, i] = 0.0
        de[0, i] = 0.0
        dvx[ny, i] = 0.0
        dvy[ny, i] = 0.0
        de[ny, i] = 0.0
    for j in numba.prange(1, ny):
        for i in range(ncol):
            if not periodic and (i == 0 or i == nx):
                dvx[j, i] = 0.0
                dvy[j, i] = 0.0
                if side_conducting:
                    de[j, i] = 0.0
                    continue
                # insulated rigid wall: the mirror zone has Q_x reversed, Q_y and rho equal; v = 0 here
                iz = 0 if i == 0 else nx - 1
                inward = 1.0 if i == 0 else -1.0
                rho_n = 0.5 * (rho[j, iz] + rho[j - 1, iz])
                div_q = inward * (zone[QX, j, iz] + zone[QX, j - 1, iz]) / dx \
                    + (zone[QY, j, iz] - zone[QY, j - 1, iz]) / dy
                work = 0.5 * (zone[WORK, j, iz] + zone[WORK, j - 1, iz])
                de[j, i] = (work - div_q) / rho_n
                continue
            ie = i % nx
            iw = (i - 1) % nx
            # zones around node (j, i): NE (j, ie), NW (j, iw), SE (j-1, ie), SW (j-1, iw)
            rho_n = 0.25 * (rho[j, ie] + rho[j, iw] + rho[j - 1, ie] + rho[j - 1, iw])

            u = vx[j, i]
            w = vy[j, i]
            div_sx = _ddx(zone, SXX, j, ie, iw, dx) + _ddy(zone, SXY, j, ie, iw, dy)
            div_sy = _ddx(zone, SXY, j, ie, iw, dx) + _ddy(zone, SYY, j, ie, iw, dy)
            dvx[j, i] = -(u * _avg(zone, VXX, j, ie, iw) + w * _avg(zone, VXY, j, ie, iw)) + div_sx / rho_n + gx
            dvy[j, i] = -(u * _avg(zone, VYX, j, ie, iw) + w * _avg(zone, VYY, j, ie, iw)) + div_sy / rho_n + gy
            div_q = _ddx(zone, QX, j, ie, iw, dx) + _ddy(zone, QY, j, ie, iw, dy)
            de[j, i] = -(u * _avg(zone, TX, j, ie, iw) + w * _avg(zone, TY, j, ie, iw)) + (_avg(zone, WORK, j, ie, iw) - div_q) / rho_n


#: zones from which the row-parallel kernels pay for their thread start-up (smaller grids run serial, as do all
#: grids when numba has one thread)
PARALLEL_ZONES = 10_000
_zone_parallel = numba.njit(cache=True, parallel=True)(zone_pass)
_node_parallel = numba.njit(cache=True, parallel=True)(node_pass)
_zone_serial = numba.njit(cache=True)(zone_pass)
_node_serial = numba.njit(cache=True)(node_pass)


def kernels_for(zones: int):
    """(zone_pass, node_pass) compiled serial or row-parallel for a grid of `zones` zones."""
    if zones >= PARALLEL_ZONES and numba.get_num_threads() > 1:
        return _zone_parallel, _node_parallel
    return _zone_serial, _node_serial
