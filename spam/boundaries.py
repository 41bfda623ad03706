"""Boundaries: periodic, sheared periodic [book 5.9], reflecting walls [book 5.2], mirror images [book 5.4, 5.10],
fixed wall particles [book 5.10, Fig. 5.11].

Fixed walls are layers of particles outside the wall that hold the wall's velocity and temperature and never move
(the solver adds them at the end of the state; `Model.frozen` counts them). They are ordinary particles for
every pass (summed density, gradients, pressure), so no rule here is needed for them.

Mirror and sheared-periodic boundaries work through ghosts: image points that take part in every pair sum as
ordinary neighbours j but are never integrated. Each ghost has a twin (the real particle it images), a
reflection sign per axis, and affine maps for the values it carries,

    v_ghost[b] = v_scale[b] * v_twin[b] + v_shift[b]        T_ghost = T_scale * T_twin + T_shift

so that one mechanism serves every wall rule [book 5.4, 5.10; SPEC A.14.3-4]:

=================  ===========================  ===============================================
rule               velocity image               temperature image
=================  ===========================  ===============================================
free_slip          normal reversed              --
no_slip/dynamic    2 U - v (U = wall velocity)  dynamic: 2 T_wall - T (wall value interpolates exactly)
static             U                            static: T_wall
insulated          --                           T (no heat flux through the wall)
=================  ===========================  ===============================================

Images are differentiated as if fixed (usual pair formulas, twin's properties), which is what conserves
energy; the book's "doubled" mirror forces describe the physics of a moving image, not an extra factor of
two in the formulas (SPEC A.14.3). A corner particle gets three images (reflections composed).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from spam.core.scene.schema import SceneError
from spam.neighbours import wrap

AXES = "xyz"
KINDS = ("periodic", "sheared", "mirror", "fixed", "reflecting", "open")
VELOCITY_RULES = ("free_slip", "no_slip", "static", "dynamic")
TEMPERATURE_RULES = ("insulated", "static", "dynamic")


@dataclass(frozen=True)
class Wall:
    """A plane x_axis = position with the value rules its images follow."""

    axis: int
    position: float
    velocity: str = "free_slip"
    wall_velocity: tuple = ()
    temperature: str = "insulated"
    T: float = 0.0
    T_floor: float = float("-inf")  # images never carry a lower temperature (none by default)

    def maps(self, dim: int):
        """(sign, v_scale, v_shift, T_scale, T_shift) of this wall's images."""
        sign = np.ones(dim)
        sign[self.axis] = -1.0
        U = np.zeros(dim) if not self.wall_velocity else np.asarray(self.wall_velocity, dtype=float)
        if self.velocity == "free_slip":
            v_scale, v_shift = sign.copy(), np.zeros(dim)
        elif self.velocity in ("no_slip", "dynamic"):
            v_scale, v_shift = -np.ones(dim), 2.0 * U
        else:  # static
            v_scale, v_shift = np.zeros(dim), U.copy()
        T_scale, T_shift = {"insulated": (1.0, 0.0), "static": (0.0, self.T), "dynamic": (-1.0, 2.0 * self.T)}[
            self.temperature
        ]
        return sign, v_scale, v_shift, T_scale, T_shift


@dataclass(frozen=True)
class Boundaries:
    """Per-axis boundary kinds of a box, its mirror walls, and the shear rate of a sheared-periodic box."""

    kinds: tuple
    lower: np.ndarray
    upper: np.ndarray
    walls: tuple = ()
    shear_rate: float = 0.0
    reflecting: tuple = field(default=())

    @property
    def dim(self) -> int:
        return len(self.kinds)

    @property
    def length(self) -> np.ndarray:
        return self.upper - self.lower

    @property
    def periodic(self) -> np.ndarray:
        """Axes on which the nearest-image convention applies (sheared y is handled by ghosts)."""
        return np.array([k == "periodic" for k in self.kinds], dtype=np.bool_)

    @property
    def sheared(self) -> bool:
        return "sheared" in self.kinds

    def boundary_class(self, X: np.ndarray, n_mobile: int, n_real: int) -> np.ndarray:
        """Per point of X (moving particles, fixed wall particles, images): -1 for a moving particle, else the
        wall it stands for, 2 a + (0 lower, 1 upper) along the last wall axis a on which it lies outside the box
        (a corner image counts for the y wall). Sheared-periodic images are -1: they are fluid, not wall."""
        source = np.full(X.shape[0], -1, dtype=np.int64)
        if self.sheared:
            return source
        boundary = np.zeros(X.shape[0], dtype=np.bool_)
        boundary[n_mobile:] = True
        for a, kind in enumerate(self.kinds):
            if kind in ("mirror", "fixed"):
                below, above = boundary & (X[:, a] < self.lower[a]), boundary & (X[:, a] > self.upper[a])
                source[below], source[above] = 2 * a, 2 * a + 1
        return source

    @property
    def has_ghosts(self) -> bool:
        return bool(self.walls) or self.sheared

    def in_box(self, x: np.ndarray, t: float) -> np.ndarray:
        """Positions x mapped into the box at time t (periodic wrap, sheared-box crossing), as a new array; the
        one rule of SPAM and molecular dynamics [book 1.9, 5.9]."""
        periodic = self.periodic
        out = wrap(x, self.lower, periodic, np.where(periodic, self.length, 1.0)) if periodic.any() else x.copy()
        if self.sheared:
            wrap_sheared(out, self.lower, self.upper, self.shear_rate * self.length[1] * t)
        return out

    def comoving(self, position_rate: np.ndarray, acc: np.ndarray, y_state: np.ndarray, v: np.ndarray):
        """The sheared box's comoving (SLLOD) terms, in place: x_dot = v_x + eps_dot (y - y_centre) and
        v_x_dot = a_x - eps_dot v_y, v the peculiar velocity [book 5.9; SPEC A.14.2 erratum].

        y is the state's own coordinate, not the one mapped into the box: within a step a Runge-Kutta stage may
        carry a particle across y = L, and its stream velocity must stay that of the frame its position is
        advanced in (the mapped one differs by eps_dot L, which would move it by a fraction of dt eps_dot L in x
        at every crossing and break the energy balance dE/dt = -eps_dot V P_xy)."""
        if self.sheared and self.shear_rate:
            position_rate[:, 0] += self.shear_rate * (y_state[:, 1] - 0.5 * (self.lower[1] + self.upper[1]))
            acc[:, 0] -= self.shear_rate * v[:, 1]


@numba.njit(cache=True, inline="always")
def _reflected_along(used, axes, g, a):
    """Whether ghost g was already reflected in a wall of axis a."""
    for u in range(axes.size):
        if used[g, u] and axes[u] == a:
            return True
    return False


@numba.njit(cache=True, inline="always")
def _image_exists(gx, twin, g, a, x_a, first, n):
    """Whether ghosts first..n-1 hold ghost g's point with coordinate a set to x_a: the same corner image
    reached through the walls in the other order."""
    for k in range(first, n):
        if twin[k] == twin[g]:
            same = True
            for b in range(gx.shape[1]):
                if gx[k, b] != (x_a if b == a else gx[g, b]):
                    same = False
            if same:
                return True
    return False


@numba.njit(cache=True)
def _mirror_ghosts(x, n_real, h, axes, positions, signs, v_scales, v_shifts, T_scales, T_shifts):
    """Images of points within h of each wall, then images of those images in the other walls (corners)."""
    dim = x.shape[1]
    nw = axes.size
    cap = 4 * n_real + 8
    gx = np.empty((cap, dim))
    twin = np.empty(cap, dtype=np.int64)
    sign = np.ones((cap, dim))
    vs = np.ones((cap, dim))
    vb = np.zeros((cap, dim))
    ts = np.ones(cap)
    tb = np.zeros(cap)
    used = np.zeros((cap, nw), dtype=np.bool_)  # walls already applied to this ghost
    n = 0
    # first generation
    for w in range(nw):
        a = axes[w]
        for i in range(n_real):
            if abs(x[i, a] - positions[w]) < h:
                if n == cap:
                    return gx[:0], twin[:0], sign[:0], vs[:0], vb[:0], ts[:0], tb[:0], False
                for b in range(dim):
                    gx[n, b] = x[i, b]
                    vs[n, b] = v_scales[w, b]
                    vb[n, b] = v_shifts[w, b]
                    sign[n, b] = signs[w, b]
                gx[n, a] = 2.0 * positions[w] - x[i, a]
                twin[n] = i
                ts[n] = T_scales[w]
                tb[n] = T_shifts[w]
                used[n, w] = True
                n += 1
    # later generations: reflect images in walls of other axes (corners)
    start = 0
    while start < n:
        stop = n
        for g in range(start, stop):
            for w in range(nw):
                a = axes[w]
                if _reflected_along(used, axes, g, a) or abs(gx[g, a] - positions[w]) >= h:
                    continue
                if _image_exists(gx, twin, g, a, 2.0 * positions[w] - gx[g, a], stop, n):
                    continue
                if n == cap:
                    return gx[:0], twin[:0], sign[:0], vs[:0], vb[:0], ts[:0], tb[:0], False
                for b in range(dim):
                    gx[n, b] = gx[g, b]
                    sign[n, b] = sign[g, b] * signs[w, b]
                    vs[n, b] = v_scales[w, b] * vs[g, b]
                    vb[n, b] = v_scales[w, b] * vb[g, b] + v_shifts[w, b]
                for u in range(nw):
                    used[n, u] = used[g, u]
                used[n, w] = True
                gx[n, a] = 2.0 * positions[w] - gx[g, a]
                twin[n] = twin[g]
                ts[n] = T_scales[w] * ts[g]
                tb[n] = T_scales[w] * tb[g] + T_shifts[w]
                n += 1
        start = stop
    return gx[:n], twin[:n], sign[:n], vs[:n], vb[:n], ts[:n], tb[:n], True


@numba.njit(cache=True)
def _sheared_ghosts(x, n_real, h, lower, upper, offset):
    """Images above and below a sheared-periodic box: y +- L with x shifted by +-offset (mod L) [book 5.9]."""
    dim = x.shape[1]
    Lx = upper[0] - lower[0]
    Ly = upper[1] - lower[1]
    n = 0
    for i in range(n_real):
        if x[i, 1] - lower[1] < h:
            n += 1
        if upper[1] - x[i, 1] < h:
            n += 1
    gx = np.empty((n, dim))
    twin = np.empty(n, dtype=np.int64)
    k = 0
    for i in range(n_real):
        for side in (1.0, -1.0):
            near = x[i, 1] - lower[1] < h if side > 0 else upper[1] - x[i, 1] < h
            if near:
                for b in range(dim):
                    gx[k, b] = x[i, b]
                gx[k, 1] = x[i, 1] + side * Ly
                s = x[i, 0] + side * offset - lower[0]
                gx[k, 0] = lower[0] + s - Lx * np.floor(s / Lx)
                twin[k] = i
                k += 1
    return gx, twin


@numba.njit(cache=True)
def wrap_sheared(x, lower, upper, offset):
    """Map y back into the sheared box: crossing the top (bottom) moves x by -offset (+offset) [book 5.9].

    The peculiar velocity is unchanged by the crossing."""
    Lx = upper[0] - lower[0]
    Ly = upper[1] - lower[1]
    for p in range(x.shape[0]):
        s = x[p, 1] - lower[1]
        if s < 0.0 or s >= Ly:
            k = np.floor(s / Ly)
            x[p, 1] -= k * Ly
            u = x[p, 0] - k * offset - lower[0]
            x[p, 0] = lower[0] + u - Lx * np.floor(u / Lx)


@numba.njit(cache=True)
def reflect_walls(x, v, axes, lower, upper):
    """Rigid energy-absorbing walls: a particle past a wall is put on it with zero normal velocity [book 5.2]."""
    for p in range(x.shape[0]):
        for k in range(axes.size):
            a = axes[k]
            if x[p, a] < lower[a]:
                x[p, a] = lower[a]
                v[p, a] = 0.0
            elif x[p, a] > upper[a]:
                x[p, a] = upper[a]
                v[p, a] = 0.0


@numba.njit(cache=True)
def bounce_off_mirrors(x, v, axes, positions, lower_side, v_shifts, specular):
    """A particle that crossed a mirror during the step changes place with its image: reflected position, and
    the normal velocity reversed (free slip) or v -> 2U - v (no-slip walls), which keeps the kinetic energy
    of a resting wall [book 5.4; SPEC A.14.6]."""
    for p in range(x.shape[0]):
        for w in range(axes.size):
            a = axes[w]
            crossed = x[p, a] < positions[w] if lower_side[w] else x[p, a] > positions[w]
            if crossed:
                x[p, a] = 2.0 * positions[w] - x[p, a]
                if specular[w]:
                    v[p, a] = -v[p, a]
                else:
                    for b in range(x.shape[1]):
                        v[p, b] = -v[p, b] + v_shifts[w, b]


class Ghosts:
    """The current set of images: positions, twins and value maps; extends per-particle arrays to them."""

    def __init__(self, boundaries: Boundaries, h: float):
        self.b = boundaries
        self.h = h
        dim = boundaries.dim
        walls = boundaries.walls
        self.axes = np.array([w.axis for w in walls], dtype=np.int64)
        self.positions = np.array([w.position for w in walls], dtype=np.float64)
        maps = [w.maps(dim) for w in walls]
        self.signs = np.array([m[0] for m in maps]).reshape(len(walls), dim)
        self.v_scales = np.array([m[1] for m in maps]).reshape(len(walls), dim)
        self.v_shifts = np.array([m[2] for m in maps]).reshape(len(walls), dim)
        self.T_scales = np.array([m[3] for m in maps], dtype=np.float64)
        self.T_shifts = np.array([m[4] for m in maps], dtype=np.float64)
        mid = 0.5 * (boundaries.lower + boundaries.upper)
        self.lower_side = np.array([w.position < mid[w.axis] for w in walls], dtype=np.bool_)
        self.specular = np.array([w.velocity == "free_slip" for w in walls], dtype=np.bool_)
        self.floored = [w for w in walls if np.isfinite(w.T_floor)]
        self.count = 0

    def build(self, x: np.ndarray, t: float) -> np.ndarray:
        """Image positions for real positions x at time t (periodic coordinates already wrapped)."""
        n = x.shape[0]
        dim = x.shape[1]
        if self.b.sheared:
            offset = self.b.shear_rate * self.b.length[1] * t
            gx, twin = _sheared_ghosts(x, n, self.h, self.b.lower, self.b.upper, offset)
            m = twin.size
            self.twin = twin
            self.sign = np.ones((m, dim))
            self.v_scale = np.ones((m, dim))
            self.v_shift = np.zeros((m, dim))
            self.T_scale = np.ones(m)
            self.T_shift = np.zeros(m)
        else:
            out = _mirror_ghosts(x, n, self.h, self.axes, self.positions, self.signs, self.v_scales,
                                 self.v_shifts, self.T_scales, self.T_shifts)
            gx, self.twin, self.sign, self.v_scale, self.v_shift, self.T_scale, self.T_shift, ok = out
            if not ok:
                raise RuntimeError("more mirror images than 4 N: a wall lies inside the particle cloud")
        self.count = self.twin.size
        self.reflected = self.sign < 0.0
        self.doubled = np.zeros_like(gx)  # 2 x the position of the wall each image was reflected in, per axis
        mid = 0.5 * (self.b.lower + self.b.upper)
        for w, position in zip(self.b.walls, self.positions):
            beyond = self.reflected[:, w.axis] & ((gx[:, w.axis] < mid[w.axis]) == (position < mid[w.axis]))
            self.doubled[beyond, w.axis] = 2.0 * position
        self.is_mirror = np.full(self.count, not self.b.sheared)
        self.T_floor = None
        if self.floored:
            self.T_floor = np.full(self.count, -np.inf)
            mid = 0.5 * (self.b.lower + self.b.upper)
            for w in self.floored:
                beyond = gx[:, w.axis] < w.position if w.position < mid[w.axis] else gx[:, w.axis] > w.position
                self.T_floor[beyond] = np.maximum(self.T_floor[beyond], w.T_floor)
        return gx

    def move(self, x: np.ndarray) -> np.ndarray:
        """Positions of the current mirror images for new real positions x (the same arithmetic as `build`)."""
        xt = x[self.twin]
        return np.where(self.reflected, self.doubled - xt, xt)

    def bounce(self, x: np.ndarray, v: np.ndarray):
        """Put particles that crossed a mirror back inside (in place)."""
        if self.axes.size and not self.b.sheared:
            bounce_off_mirrors(x, v, self.axes, self.positions, self.lower_side, self.v_shifts, self.specular)

    # value extension to the images --------------------------------------------------------------
    def scalar(self, values: np.ndarray) -> np.ndarray:
        """Copy a scalar (density, mass, pressure) to the images."""
        return np.concatenate([values, values[self.twin]])

    def velocity(self, v: np.ndarray) -> np.ndarray:
        return np.concatenate([v, self.v_scale * v[self.twin] + self.v_shift])

    def hydrostatic_pressure(self, P: np.ndarray, rho: np.ndarray, x: np.ndarray, gx: np.ndarray, g) -> np.ndarray:
        """Image pressures P_twin + rho_twin g . (x_image - x_twin): the twin's pressure continued through the wall
        by the hydrostatic gradient (Adami, Hu and Adams, J. Comput. Phys. 231, 2012), for the n = P.size points
        and their images."""
        images = P[self.twin]
        if g is not None:
            images = images + rho[self.twin] * ((gx - x[self.twin]) @ np.asarray(g))
        return np.concatenate([P, images])

    def temperature(self, T: np.ndarray) -> np.ndarray:
        images = self.T_scale * T[self.twin] + self.T_shift
        if self.T_floor is not None:
            images = np.maximum(images, self.T_floor)
        return np.concatenate([T, images])

    def velocity_gradient(self, grad_v: np.ndarray) -> np.ndarray:
        """(grad v)[a, b] = d v_b / d x_a of an image: sign_a * v_scale_b * twin's."""
        g = grad_v[self.twin] * self.sign[:, :, None] * self.v_scale[:, None, :]
        return np.concatenate([grad_v, g])

    def deviator(self, s: np.ndarray) -> np.ndarray:
        """2D stress deviators (s_xx, s_xy) of the images [book 9.7]."""
        from spam.core.solids.stress import mirror_deviator

        return mirror_deviator(s, self.twin, self.sign)

    def scalar_gradient(self, grad: np.ndarray) -> np.ndarray:
        """The gradient of a scalar copied to the images (density): the twin's, reflected."""
        return np.concatenate([grad, grad[self.twin] * self.sign])

    def temperature_gradient(self, grad_T: np.ndarray) -> np.ndarray:
        g = grad_T[self.twin] * self.sign * self.T_scale[:, None]
        return np.concatenate([grad_T, g])


def check_boundaries(scene) -> None:
    """The box and its boundaries against the rest of the scene, before any computation: the corners, the
    kernel's reach in a periodic box, the kinds that combine, and each wall's rules."""
    dom, b, res = scene.domain, scene.boundaries, scene.resolution
    dim = dom.dimension
    for key in ("lower", "upper"):
        if len(getattr(dom, key)) != dim:
            raise SceneError(f"key 'domain.{key}' = {getattr(dom, key)!r}: expected {dim} numbers")
    lower, upper = np.asarray(dom.lower), np.asarray(dom.upper)
    for a in range(dim):
        if upper[a] <= lower[a]:
            raise SceneError(f"key 'domain.upper' = {dom.upper!r}: each must exceed domain.lower = {dom.lower!r}")
        kind = getattr(b, AXES[a])
        if kind in ("periodic", "sheared") and res.h > 0.5 * (upper[a] - lower[a]):
            raise SceneError(f"key 'resolution.h' = {res.h!r}: must not exceed half the periodic box along "
                             f"{AXES[a]}, {float(0.5 * (upper[a] - lower[a]))!r}")
    for a in range(dim, 3):
        if getattr(b, AXES[a]) != "open":
            raise SceneError(f"key 'boundaries.{AXES[a]}' = {getattr(b, AXES[a])!r}: the scene has {dim} dimensions")
    kinds = [getattr(b, AXES[a]) for a in range(dim)]
    check_sheared(kinds, b.shear_rate)
    if "sheared" in kinds and ("mirror" in kinds or "fixed" in kinds):
        raise SceneError("boundaries: sheared-periodic and mirror or fixed boundaries cannot be combined")
    if "fixed" in kinds and scene.initial.lattice != "square":
        raise SceneError(f"key 'initial.lattice' = {scene.initial.lattice!r}: fixed wall particles continue a "
                         f"'square' lattice (boundaries {kinds!r})")
    gas = scene.material.eos == "ideal_gas"
    for a in range(dim):
        for side in ("lower", "upper"):
            wall = getattr(b, f"{AXES[a]}_{side}")
            if wall.temperature != "insulated" and not gas:
                raise SceneError(f"key 'boundaries.{AXES[a]}_{side}.temperature' = {wall.temperature!r}: needs a "
                                 f"temperature, which material.eos = {scene.material.eos!r} does not provide")
            if kinds[a] == "fixed" and (wall.temperature != "static" and gas or wall.velocity not in
                                        ("static", "no_slip")):
                raise SceneError(f"key 'boundaries.{AXES[a]}_{side}': fixed wall particles hold the wall's values, "
                                 f"so they need velocity = 'static' or 'no_slip' (got {wall.velocity!r}) and, for "
                                 f"an ideal gas, temperature = 'static' with T (got {wall.temperature!r})")
            if wall.wall_velocity and len(wall.wall_velocity) != dim:
                raise SceneError(f"key 'boundaries.{AXES[a]}_{side}.wall_velocity' = {wall.wall_velocity!r}: "
                                 f"expected {dim} numbers")


def check_sheared(kinds: list, shear_rate: float) -> None:
    """A sheared-periodic box is periodic in x and sheared in y, and a shear rate needs one [book 5.9]."""
    if "sheared" in kinds and (len(kinds) < 2 or kinds[1] != "sheared" or kinds[0] != "periodic"
                               or kinds.count("sheared") != 1):
        raise SceneError(f"key 'boundaries.y' = 'sheared' (boundaries {kinds!r}): a sheared-periodic box needs "
                         f"x = 'periodic' and y = 'sheared' (shear flow along x, gradient along y)")
    if shear_rate and "sheared" not in kinds:
        raise SceneError(f"key 'boundaries.shear_rate' = {shear_rate!r}: needs boundaries.y = 'sheared'")
