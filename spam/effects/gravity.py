"""Uniform gravity [book 2.2, 3.14]: dv/dt += g for every particle; potential energy -m g . r
(spam/diagnostics.py)."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError
from spam.effects.base import Effect


class Gravity(Effect):
    """Uniform gravitational acceleration, potential energy -m g.r [book 2.2, 3.14]."""

    name = "gravity"
    schema = {"g": Key(list, doc="acceleration vector, e.g. [0.0, -0.05]", item=float)}

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.g = np.asarray(params.g, dtype=float)

    @classmethod
    def check(cls, scene):
        g, dim = scene.effects.gravity.g, scene.domain.dimension
        if len(g) != dim:
            raise SceneError(f"key 'effects.gravity.g' = {g!r}: expected {dim} numbers")

    def body(self, ev):
        ev.acc += self.g
