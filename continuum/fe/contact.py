"""Rigid disc projectile with penalty contact on the plate nodes, momentum exchanged exactly (book 9.10).

A node inside the disc, at depth delta = R - |x - X| > 0, is pushed outward by f = k delta n; the disc receives
-sum f at the same instant, so total momentum is conserved to round-off. The penalty energy is (k/2) sum delta^2.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class RigidDisc:
    radius: float
    mass: float
    stiffness: float
    centre: np.ndarray
    velocity: np.ndarray
    force: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def contact_forces(self, x: np.ndarray) -> tuple[np.ndarray, float]:
        """Penalty forces on every node (nn, 2) and the stored penalty energy; sets self.force = -sum."""
        d = x - self.centre
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        depth = self.radius - r
        inside = depth > 0.0
        f = np.zeros_like(x)
        if inside.any():
            n = d[inside] / np.maximum(r[inside], 1e-300)[:, None]
            f[inside] = self.stiffness * depth[inside][:, None] * n
        self.force = -f.sum(axis=0)
        return f, 0.5 * self.stiffness * float(np.sum(depth[inside] ** 2))

    def kinetic_energy(self) -> float:
        return 0.5 * self.mass * float(self.velocity @ self.velocity)
