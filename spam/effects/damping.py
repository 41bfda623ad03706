"""Relaxation drag [book 2.3, 3.14]: dv/dt -= v/tau, or -(v - <v>)/tau relative to the local stream (book 9.7),
from a start time on (an undamped phase first, book 5.3) and until a stop time (a damped equilibration before a
free flow, book 7.7)."""

from __future__ import annotations

import math

from spam.core.scene.schema import Key, SceneError, non_negative, positive
from spam.effects.base import Effect


class Damping(Effect):
    """Relaxation drag -v/tau [book 2.3, 3.14]."""

    name = "damping"
    schema = {
        "tau": Key(float, doc="relaxation time", check=positive),
        "start": Key(float, 0.0, "time from which the damping acts (an undamped phase first, book 5.3)",
                     check=non_negative),
        "frame": Key(str, "lab", "drag relative to the lab, -v/tau, or to the local stream velocity, "
                                 "-(v - <v>)/tau (book 9.7)", choices=("lab", "stream")),
        "stop": Key(float, math.inf, "time from which the damping no longer acts (a free flow after a damped "
                                     "equilibration, book 7.7; default: never)"),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.tau, self.start, self.stream = params.tau, params.start, params.frame == "stream"
        self.stop = params.stop
        self.needs = frozenset({"v_average"}) if self.stream else frozenset()

    @classmethod
    def check(cls, scene):
        p = scene.effects.damping
        if not p.stop > p.start:
            raise SceneError(f"key 'effects.damping.stop' = {p.stop!r}: must exceed effects.damping.start = "
                             f"{p.start!r}")

    def body(self, ev):
        if self.start <= ev.t < self.stop:
            ev.acc -= (ev.v - ev.v_avg if self.stream else ev.v) / self.tau
