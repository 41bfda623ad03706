"""A rigid ball hitting a particle body: the penetration problems of book 9.11-9.13.

The ball is a rigid translating disc of radius R and mass M, carried as the last row of the state (x, v only).
Each particle at distance r from its centre feels phi = epsilon [1 - (dr/sigma)^2]^4 for 0 < dr = r - R < sigma
[book 9.11], and the ball feels the sum of the reactions, so momentum is exchanged exactly. A particle that
reaches the ball's surface (dr <= 0, where the repulsion has fallen back to zero) has passed the barrier: the run
stops there and says which particle, like any other blow-up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spam.core.scene.schema import Key, SceneError, positive

SCHEMA = {
    "present": Key(bool, False, "a rigid ball hits the body (book 9.11-9.13)"),
    "radius": Key(float, 1.0, "ball radius R", check=positive),
    "density": Key(float, 1.0, "ball density (mass = density pi R^2; book: the plate's)", check=positive),
    "centre": Key(list, [0.0, 0.0], "initial centre", item=float),
    "velocity": Key(list, [0.0, 0.0], "initial velocity", item=float),
    "epsilon": Key(float, 100.0, "contact energy scale (book 9.11: 100)", check=positive),
    "sigma": Key(float, 1.0, "contact range beyond the surface (not stated in the book; about a spacing)",
                 check=positive),
    "zero_momentum": Key(bool, True, "give the body the velocity that makes the total momentum zero (book 9.9)"),
}


@dataclass(frozen=True)
class Ball:
    radius: float
    mass: float
    epsilon: float
    sigma: float

    def contact(self, x: np.ndarray, centre: np.ndarray):
        """(forces on the particles (N, D), contact energy, index of a particle at the surface or -1)."""
        d = x - centre
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        q = (r - self.radius) / self.sigma
        near = q < 1.0
        force = np.zeros_like(x)
        if not near.any():
            return force, 0.0, -1
        qn = q[near]
        inside = np.flatnonzero(near)[qn <= 0.0]
        u = 1.0 - qn * qn
        magnitude = 8.0 * self.epsilon * qn * u ** 3 / self.sigma  # -d phi / d r, outward
        force[near] = (magnitude / r[near])[:, None] * d[near]
        return force, float(self.epsilon * (u ** 4).sum()), int(inside[0]) if inside.size else -1


class BallRates:
    """A body's right-hand side (SPAM `Rates` or MD `PairRates`) with the ball as the state's last row."""

    def __init__(self, body, ball: Ball, mass: np.ndarray, dim: int, x0: np.ndarray, direction: float):
        self.body, self.ball, self.mass, self.D = body, ball, mass, dim
        self.ncomp, self.calls, self.allocated = body.ncomp, body.calls, body.allocated
        self.x0, self.direction = x0, direction  # reference positions and the ball's initial y direction
        self.count0 = None  # the body's initial neighbour counts (debris has lost most of its neighbours)

    def deflection(self, x, count):
        """Largest displacement along the ball's initial direction of a particle still in the plate, relative to
        the plate's centre of mass; a particle is in the plate while it keeps half its initial neighbours."""
        if self.count0 is None:
            self.count0 = count.copy()
        u = x[:, 1] - self.x0[:, 1]
        com = float((self.mass * u).sum() / self.mass.sum())
        attached = count >= 0.5 * self.count0
        return float(np.max(self.direction * (u[attached] - com))) if attached.any() else 0.0

    def body_shift(self, x) -> float:
        """Displacement along y of the body's centre of mass (debris included)."""
        return float((self.mass * (x[:, 1] - self.x0[:, 1])).sum() / self.mass.sum())

    def evaluate(self, y, t, with_energies=False, **kwargs):
        D = self.D
        fields = dict(self.body.evaluate(y[:-1], t, with_energies, **kwargs))
        centre, velocity = y[-1, :D].copy(), y[-1, D:2 * D].copy()
        force, energy, inside = self.ball.contact(fields["x"], centre)
        dy = np.zeros_like(y)
        dy[:-1] = fields["dy"]
        dy[:-1, D:2 * D] += force / self.mass[:, None]
        dy[-1, :D] = velocity
        dy[-1, D:2 * D] = -force.sum(axis=0) / self.ball.mass
        fields["dy"] = dy
        fields["ball"] = {"x": centre, "v": velocity, "mass": self.ball.mass, "contact_energy": energy,
                          "inside": inside}
        if with_energies:
            fields["ball"]["deflection"] = self.deflection(fields["x"], fields["count"])
            fields["ball"]["body_shift"] = self.body_shift(fields["x"])
        return fields

    def __call__(self, y, t):
        return self.evaluate(y, t)["dy"]

    def post_step(self, y, t):
        y[:-1] = self.body.post_step(y[:-1].copy(), t)
        return y


def attach(scene, y, model, rates, mass):
    """Append the scene's ball to the state (y, model, rates) of its body; unchanged without a ball."""
    p = scene.get("projectile")
    if p is None or not p.present:
        return y, model, rates
    D = scene.domain.dimension
    for key in ("centre", "velocity"):
        if len(getattr(p, key)) != D:
            raise SceneError(f"key 'projectile.{key}' = {getattr(p, key)!r}: expected {D} numbers")
    ball = Ball(p.radius, p.density * np.pi * p.radius ** 2, p.epsilon, p.sigma)
    row = np.zeros((1, y.shape[1]))
    row[0, :D], row[0, D:2 * D] = p.centre, p.velocity
    if p.zero_momentum:
        y[:, D:2 * D] -= ball.mass * np.asarray(p.velocity) / mass.sum()
    return np.concatenate([y, row]), model, BallRates(rates, ball, mass, D, y[:, :D].copy(),
                                                         -1.0 if p.velocity[1] <= 0.0 else 1.0)
