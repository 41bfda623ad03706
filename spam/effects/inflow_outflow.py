"""The stationary-shockwave boundaries of book 7.9 (Kum, Hoover and Hoover, PRE 56, 462, 1997): cold lattice
enters at u_s, hot fluid leaves at u_s - u_p, the shock stands still between them.

Along x (an open axis; y periodic), with the entrance at x_in and the exit at the box's upper x:

* inflow: the cold square lattice (the scene's initial lattice, density rho_0) moves rigidly at (u_s, 0) until it
  is h past the entrance, x < x_in + h: there its acceleration is zero and its velocity is reset to (u_s, 0)
  [book 7.9: "the new particles are allowed to accelerate once they reach a distance h beyond the entrance"];
* outflow: within h of the exit, x > x_out - h, the motion relative to the stream is zeroed: velocity
  (u_s - u_p, 0), no acceleration [book 7.9: "the relative particle motions ... are set to zero, with the
  particles leaving the system at the fixed speed u_s - u_p"];
* the particles are conserved: one that leaves through the exit takes the next free site of the lattice
  waiting upstream of the entrance (the reservoir, x < x_in), which the inflow draws on, so new cold slabs enter
  periodically at the lattice's own rate u_s / spacing while the arrays keep their size. The reservoir is never
  seen by a free particle (it lies more than h from x_in + h). Each recycled particle is displaced from its site
  by a fixed random offset of the initial lattice's amplitude (initial.displacement), which breaks the lattice's
  symmetry as the initial offsets do [book 7.8]: a perfect lattice stays one-dimensional (no v_y) forever.
* start-up: the outflow zone's face starts at `piston_start` and moves downstream with the outflow speed until it
  is h from the exit, so at first the zone is a rigid piston (the material beyond the face, at u_s - u_p) that
  drives the shock into the incoming lattice; that is the book's outflow once the face stops.

Positions in the reservoir are exact lattice sites because everything there moves at the same u_s.
"""

from __future__ import annotations

import numba
import numpy as np

from spam.core.scene.schema import Key, SceneError, positive
from spam.effects.base import Effect


@numba.njit(cache=True)
def hold_zones(x, acc, x_hold_in, x_hold_out):
    """No acceleration in the inflow zone x < x_hold_in and the outflow zone x > x_hold_out."""
    for p in range(x.shape[0]):
        if x[p, 0] < x_hold_in or x[p, 0] > x_hold_out:
            for a in range(acc.shape[1]):
                acc[p, a] = 0.0


@numba.njit(cache=True)
def convey(x, v, zones, speeds, reservoir):
    """After a step: reset the zone velocities, and move every particle past the exit to the next free site of
    the reservoir lattice's last column (or a new column one spacing upstream) at velocity (u_in, 0), displaced
    from the site by its own `offsets` row. The lattice's columns stand at phase + k spacing. Returns the x of the
    reservoir's last column afterwards. zones = (x_hold_in, x_hold_out, x_exit), speeds = (u_in, u_out),
    reservoir = (spacing, y_lower, rows, phase, offsets)."""
    x_hold_in, x_hold_out, x_exit = zones
    u_in, u_out = speeds
    spacing, y_lower, rows, phase, offsets = reservoir
    n, dim = x.shape
    lowest = np.inf
    for p in range(n):
        if x[p, 0] < lowest:
            lowest = x[p, 0]
    tail = phase + spacing * np.floor((lowest - phase) / spacing + 0.5)  # the site of the last column
    taken = np.zeros(rows, dtype=np.bool_)
    for p in range(n):
        if x[p, 0] < tail + 0.5 * spacing:
            r = int(np.floor((x[p, 1] - y_lower) / spacing))
            if 0 <= r < rows:
                taken[r] = True
    for p in range(n):
        if x[p, 0] >= x_exit:
            r = 0
            while r < rows and taken[r]:
                r += 1
            if r == rows:
                tail -= spacing
                taken[:] = False
                r = 0
            taken[r] = True
            x[p, 0] = tail + offsets[p, 0]
            x[p, 1] = y_lower + (r + 0.5) * spacing + offsets[p, 1]
            v[p, 0] = u_in
            for a in range(1, dim):
                v[p, a] = 0.0
        elif x[p, 0] < x_hold_in:
            v[p, 0] = u_in
            for a in range(1, dim):
                v[p, a] = 0.0
        elif x[p, 0] > x_hold_out:
            v[p, 0] = u_out
            for a in range(1, dim):
                v[p, a] = 0.0
    return tail


class InflowOutflow(Effect):
    """Cold lattice in at u_s, relative motion zeroed and out at u_s - u_p, particles recycled through an upstream
    reservoir: the stationary shockwave's boundaries [book 7.9]."""

    name = "inflow_outflow"
    schema = {
        "u_s": Key(float, doc="inflow speed of the cold lattice, the shock speed u_s [book 7.9]", check=positive),
        "u_p": Key(float, doc="particle-velocity jump u_p: the hot fluid leaves at u_s - u_p [book 7.9]",
                   check=positive),
        "entrance": Key(float, doc="x of the entrance; the reservoir lattice waits below it"),
        "piston_start": Key(float, 1.0e30, "x of the outflow zone's face at t = 0, moving at u_s - u_p until it "
                                           "is h from the exit (the default, beyond the exit: there from the start)"),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        scene = setup.scene
        self.h = setup.h
        self.u_in, self.u_out = params.u_s, params.u_s - params.u_p
        self.x_hold_in = params.entrance + setup.h
        self.x_exit = float(scene.domain.upper[0])
        self.x_face = self.x_exit - setup.h
        self.start = min(params.piston_start, self.x_face)
        self.spacing = setup.initial_spacing()
        self.y_lower = float(scene.domain.lower[1])
        self.rows = int(round((scene.domain.upper[1] - scene.domain.lower[1]) / self.spacing))
        self.entrance = params.entrance
        self.tail = -np.inf
        ini = scene.initial
        # the reservoir continues the initial lattice: its sites' phase, and its small random offsets, which break
        # the lattice's symmetry [book 7.8] (one fixed offset per particle, so that a resumed run repeats)
        self.origin_x = ini.origin[0] if ini.origin else scene.domain.lower[0] + 0.5 * self.spacing
        self.displacement, self.seed = ini.displacement, ini.seed
        self.offsets = np.zeros((0, 2))

    @classmethod
    def check(cls, scene):
        p, dom, b = scene.effects.inflow_outflow, scene.domain, scene.boundaries
        if dom.dimension != 2 or b.x != "open" or b.y != "periodic":
            raise SceneError(f"effects.inflow_outflow: a 2D box open along x and periodic along y (got dimension "
                             f"{dom.dimension}, boundaries x = {b.x!r}, y = {b.y!r})")
        if p.u_p >= p.u_s:
            raise SceneError(f"key 'effects.inflow_outflow.u_p' = {p.u_p!r}: must be below u_s = {p.u_s!r}")
        if scene.initial.lattice != "square":
            raise SceneError(f"key 'initial.lattice' = {scene.initial.lattice!r}: the reservoir continues a "
                             f"'square' lattice")
        h, lo, hi = scene.resolution.h, dom.lower[0], dom.upper[0]
        if not lo + 2.0 * h < p.entrance < hi - 3.0 * h:
            raise SceneError(f"key 'effects.inflow_outflow.entrance' = {p.entrance!r}: needs a reservoir of at "
                             f"least 2 h below it and room for both zones above it, in ({lo + 2 * h!r}, "
                             f"{hi - 3 * h!r})")
        if p.piston_start <= p.entrance + h:
            raise SceneError(f"key 'effects.inflow_outflow.piston_start' = {p.piston_start!r}: must lie beyond the "
                             f"inflow zone, x > {p.entrance + h!r}")
        d = scene.initial.spacing or scene.initial.density ** -0.5
        if scene.initial.displacement >= 0.25 * d:
            raise SceneError(f"key 'initial.displacement' = {scene.initial.displacement!r}: the reservoir's sites are "
                             f"found from its particles, so the offsets must stay below a quarter spacing, {d / 4!r}")
        rows = (dom.upper[1] - dom.lower[1]) / d
        if abs(rows - round(rows)) > 1e-9:
            raise SceneError(f"domain y length {dom.upper[1] - dom.lower[1]!r}: must hold a whole number of lattice "
                             f"rows of spacing {d!r}")

    def face(self, t: float) -> float:
        """x of the outflow zone's face at time t."""
        return min(self.x_face, self.start + self.u_out * t)

    def body(self, ev):
        hold_zones(ev.x, ev.acc, self.x_hold_in, self.face(ev.t))

    def after_step(self, y, rates):
        D = rates.D
        x, v = np.ascontiguousarray(y[:, :D]), np.ascontiguousarray(y[:, D:2 * D])
        if self.offsets.shape[0] != y.shape[0]:
            uniform = np.random.default_rng(self.seed + 1).random((y.shape[0], 2))
            self.offsets = self.displacement * (2.0 * uniform - 1.0)
        t = rates.step_time
        self.tail = convey(x, v, (self.x_hold_in, self.face(t), self.x_exit), (self.u_in, self.u_out),
                           (self.spacing, self.y_lower, self.rows, self.origin_x + self.u_in * t, self.offsets))
        if self.tail > self.entrance - self.spacing:
            raise RuntimeError(f"inflow_outflow: the reservoir is used up (its last column at x = {self.tail:.3f} "
                               f"has reached the entrance {self.entrance!r}): lower domain.lower or start the "
                               f"piston nearer the exit")
        y[:, :D], y[:, D:2 * D] = x, v
