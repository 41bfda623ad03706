"""Von Neumann-Richtmyer artificial viscosity [book 2.6, 3.13]: an extra pressure in compression,
DeltaP = alpha rho h c |div v| + beta rho h^2 (div v)^2, per particle from div v, or per approaching pair in the
force pass (spam/passes.py:forces)."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, non_negative
from spam.effects.base import Effect


class ArtificialViscosity(Effect):
    """Von Neumann-Richtmyer viscosity in compression, DeltaP = alpha rho h c |div v| + beta rho h^2 (div v)^2
    [book 2.6, 3.13]."""

    name = "artificial_viscosity"
    schema = {
        "form": Key(str, "pair", "per particle from div v, or per approaching pair", choices=("particle", "pair")),
        "linear": Key(float, 1.0, "coefficient alpha of the linear term (book: 1)", check=non_negative),
        "quadratic": Key(float, 1.0, "coefficient beta of the quadratic term (book: 1)", check=non_negative),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.per_particle = params.form == "particle"
        self.linear, self.quadratic, self.h = params.linear, params.quadratic, setup.h
        self.needs = frozenset({"div_v"}) if self.per_particle else frozenset()

    def pressure(self, ev):
        if self.per_particle:
            div_v = ev.extend("scalar", -ev.rho_dot / ev.rho)
            compress = np.minimum(div_v, 0.0)
            ev.P_force += ev.rho_all * (self.linear * self.h * ev.sound * (-compress) +
                                        self.quadratic * self.h ** 2 * compress ** 2)

    def pair_terms(self, ev):
        if not self.per_particle:
            ev.forces_terms.av_linear, ev.forces_terms.av_quadratic = self.linear, self.quadratic
