"""The pair core potential phi = epsilon (1 - r^2/sigma^2)^4 for r < sigma [book 3.14, 3.15, 5.3], summed in the
force pass (spam/passes.py:forces), with its energy split into particle pairs and mirror-image pairs."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError, positive
from spam.effects.base import Effect


class CoreRepulsion(Effect):
    """Pair core repulsion phi = epsilon (1 - r^2/sigma^2)^4 for r < sigma [book 3.14, 3.15, 5.3]."""

    name = "core"
    schema = {"epsilon": Key(float, doc="core energy scale", check=positive),
              "sigma": Key(float, doc="core range (<= h)", check=positive)}

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.epsilon, self.sigma = params.epsilon, params.sigma

    @classmethod
    def check(cls, scene):
        sigma, h = scene.effects.core.sigma, scene.resolution.h
        if sigma > h:
            raise SceneError(f"key 'effects.core.sigma' = {sigma!r}: must not exceed resolution.h = {h!r}")

    def pair_terms(self, ev):
        terms = ev.forces_terms
        terms.core_eps, terms.core_sigma = self.epsilon, self.sigma
        if ev.with_energies:
            terms.core_energy, terms.mirror_energy = np.empty(ev.N), np.empty(ev.N)
