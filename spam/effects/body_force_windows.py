"""The body-force windows of the tension test [book 9.4, Fig. 9.2]: a_x = sign(x) dF(t) tri(x) at each particle's
reference position, the load shared with the finite elements (spam/core/loads.py)."""

from __future__ import annotations

from spam.core.loads import WINDOWS_SCHEMA, BodyForceWindows
from spam.effects.base import Effect


def windows_of(scene) -> BodyForceWindows:
    """The book 9.4 windows over the domain's x extent (the specimen's original length)."""
    w, d = scene.effects.body_force_windows, scene.domain
    return BodyForceWindows(d.upper[0] - d.lower[0], 0.5 * (d.upper[0] + d.lower[0]), w.peak, w.t_max, w.reading)


class BodyForceWindowsEffect(Effect):
    """Interior body-force windows pulling the two halves apart, a_x = sign(x) dF(t) tri(x), dF growing linearly
    in time, at the particles' reference positions [book 9.4, Fig. 9.2]; shared with the finite elements."""

    name = "body_force_windows"
    schema = WINDOWS_SCHEMA

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.windows = windows_of(setup.scene)

    def body(self, ev):
        ev.acc[:, 0] += self.windows.acceleration(ev.reference_x[:ev.N], ev.t)
