"""Relaxation drag [book 2.3, 3.14]: dv/dt -= v/tau, or -(v - <v>)/tau relative to the local stream (book 9.7),
from a start time on (an undamped phase first, book 5.3)."""

from __future__ import annotations

from spam.core.scene.schema import Key, non_negative, positive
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
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.tau, self.start, self.stream = params.tau, params.start, params.frame == "stream"
        self.needs = frozenset({"v_average"}) if self.stream else frozenset()

    def body(self, ev):
        if ev.t >= self.start:
            ev.acc -= (ev.v - ev.v_avg if self.stream else ev.v) / self.tau
