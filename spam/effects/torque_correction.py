"""Corrective torques [book 8.9; Hoover, Hoover and Merritt 2004]: the non-central SPAM pair forces of a tensor
stress change the angular momentum; pairwise tangential forces, each in proportion to its pair's torque,
cancel that change exactly without touching the linear momentum (spam/passes.py:pair_torques,
torque_correction)."""

from __future__ import annotations

import numpy as np

from spam import passes
from spam.core.scene.schema import SceneError
from spam.effects.base import Effect


class TorqueCorrection(Effect):
    """Pairwise corrective torques that cancel the angular-momentum change of the non-central SPAM pair forces,
    each pair in proportion to its own torque (Hoover, Hoover and Merritt 2004) [book 8.9]; 2D, tensor stress."""

    name = "torque_correction"
    schema = {}

    @classmethod
    def check(cls, scene):
        if scene.domain.dimension != 2 or not ({"viscosity", "elasticity"} & set(scene.effects.keys())):
            raise SceneError("effect 'torque_correction' acts on non-central (tensor-stress) pair forces in 2D: it "
                             "needs domain.dimension = 2 and effect 'viscosity' or 'elasticity'")

    def passes(self, ev):
        if not ev.s_tensor.size:
            return
        N = ev.N
        torque, magnitude = np.empty(N), np.empty(N)
        args = ((ev.X, ev.mass, ev.s_tensor), (ev.nb, ev.count), ev.geometry)
        passes.pair_torques(*args, torque, magnitude)
        total = magnitude.sum()
        if total > 0.0:
            passes.torque_correction(*args, torque.sum() / total, ev.acc)
        ev.rates.calls["torque_correction"] += 1
