"""Fourier heat conduction, Q = -kappa grad T [book 2.5, 5.8]: by the book's two passes (grad T, then the
symmetric (Q/rho^2) divergence in spam/passes.py:forces [book 3.9]) or the pair difference of Cleary and
Monaghan (spam/pair_forms.py)."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError, non_negative
from spam.effects.base import Effect
from spam.effects.transport import exactly_one, transport_form


class HeatConduction(Effect):
    """Fourier heat flux Q = -kappa grad T, by the book's symmetric (Q/rho^2) divergence [book 2.5, 3.9, 5.8] or
    the pair difference."""

    name = "heat_conduction"
    schema = {
        "D_T": Key(float, 0.0, "thermal diffusivity (kappa = rho c_v D_T); give D_T or kappa", check=non_negative),
        "kappa": Key(float, 0.0, "thermal conductivity", check=non_negative),
        "form": transport_form("grad T then div Q [book 5.8]", "Cleary and Monaghan (1999)"),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.kappa, self.D_T = params.kappa, params.D_T
        self.pair = params.form == "pair"
        self.needs = frozenset() if self.pair else frozenset({"grad_T", "temperature"})

    @classmethod
    def check(cls, scene):
        if scene.material.eos != "ideal_gas":
            raise SceneError(f"effect 'heat_conduction' needs a temperature field; material.eos = "
                             f"{scene.material.eos!r} provides none (use 'ideal_gas')")
        exactly_one(scene, "heat_conduction", "D_T", "kappa")

    def conductivity(self, rho, cv: float):
        """kappa at every point (kappa, or rho c_v D_T)."""
        return np.ascontiguousarray(np.broadcast_to(self.kappa if self.kappa > 0 else self.D_T * cv * rho, rho.shape))

    def fluxes(self, ev):
        if self.pair:
            return
        gT = ev.extend("temperature_gradient", ev.grad_T)
        Q = -self.conductivity(ev.rho_all, ev.model.cv)[:, None] * gT
        ev.q = np.ascontiguousarray(Q * ev.inv_rho2[:, None])
        ev.rates.allocated.add("heat_flux")

    def pair_terms(self, ev):
        if self.pair:
            ev.pair_form.kappa = self.conductivity(ev.rho_all, ev.model.cv)
