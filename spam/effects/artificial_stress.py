"""Monaghan's (2000) artificial stress against the tensile instability, beyond the book (cited in 8.3): the pair
stress gains -(R_i + R_j) (w_ij / w(dp))^n, R_i = epsilon |P_i| / rho_i^2 where P_i < 0 (spam/passes.py:forces)."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError, non_negative, positive
from spam.effects.base import Effect


class ArtificialStress(Effect):
    """Monaghan's (2000) artificial stress against the tensile instability, beyond the book (cited in 8.3):
    R_ij (w_ij / w(dp))^n added to the pair pressure, R_i = epsilon |P_i| / rho_i^2 where P_i < 0."""

    name = "artificial_stress"
    schema = {
        "epsilon": Key(float, 0.2, "strength epsilon (Monaghan: 0.2)", check=positive),
        "n": Key(float, 4.0, "exponent n (Monaghan: 4)", check=positive),
        "spacing": Key(float, 0.0, "particle spacing dp (0: the initial lattice's)", check=non_negative),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.epsilon, self.n = params.epsilon, params.n
        self.w_dp = setup.weight(params.spacing or setup.initial_spacing())

    @classmethod
    def check(cls, scene):
        if "pressure" not in scene.effects:
            raise SceneError("effect 'artificial_stress' corrects the pressure force: list effect 'pressure' too")

    def pair_terms(self, ev):
        terms = ev.forces_terms
        terms.art_R = self.epsilon * np.maximum(-ev.P, 0.0) * ev.inv_rho2
        terms.art_n, terms.art_w = self.n, self.w_dp
