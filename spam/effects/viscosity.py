"""Newtonian viscosity [book 2.5]: sigma = lambda (div v) I + eta (grad v + grad v^T), by the book's two passes
(grad v, then the stress in the symmetric force sum [book 3.12]) or the direct pair difference
(spam/pair_forms.py)."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, non_negative
from spam.effects.base import Effect
from spam.effects.transport import exactly_one, transport_form


class Viscosity(Effect):
    """Newtonian viscous stress sigma = lambda div(v) I + eta (grad v + grad v^T), lambda = -eta (2D) [book 2.5]."""

    name = "viscosity"
    schema = {
        "nu": Key(float, 0.0, "kinematic viscosity (eta = rho nu); give nu or eta", check=non_negative),
        "eta": Key(float, 0.0, "shear viscosity", check=non_negative),
        "lambda_": Key(float, float("nan"), "second viscosity; default -eta in 2D, -2 eta/3 in 3D (no bulk viscosity)"),
        "form": transport_form("grad v then div sigma [book 3.12]", "Morris (1997) and Espanol-Revenga (2003)"),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.eta, self.nu, self.dim = params.eta, params.nu, setup.dim
        self.lambda_ = None if params.lambda_ != params.lambda_ else params.lambda_
        self.pair = params.form == "pair"
        self.needs = frozenset() if self.pair else frozenset({"grad_v"})

    @classmethod
    def check(cls, scene):
        exactly_one(scene, "viscosity", "nu", "eta")

    def coefficients(self, rho):
        """(eta, lambda) at every point: lambda = -eta in 2D and -2 eta/3 in 3D unless given, 0 in 1D [book 2.5]."""
        eta = np.ascontiguousarray(np.broadcast_to(self.eta if self.eta > 0 else self.nu * rho, rho.shape))
        if self.dim == 1:
            return eta, np.zeros(rho.size)
        lam = np.full(rho.size, self.lambda_) if self.lambda_ is not None else \
            (-eta if self.dim == 2 else -2.0 * eta / 3.0)
        return eta, lam

    def fluxes(self, ev):
        if self.pair:
            return
        gv = ev.extend("velocity_gradient", ev.grad_v)
        eta, lam = self.coefficients(ev.rho_all)
        sigma = ev.tensor_stress()  # in place: sigma + lambda div(v) I + eta (grad v + grad v^T)
        bulk = lam * np.trace(gv, axis1=1, axis2=2)
        for a in range(ev.D):
            sigma[:, a, a] += bulk
        sigma += eta[:, None, None] * (gv + gv.transpose(0, 2, 1))

    def pair_terms(self, ev):
        if self.pair:  # A = eta - lambda, B = (D + 2)(lambda + eta) of the pair form
            eta, lam = self.coefficients(ev.rho_all)
            ev.pair_form.shear, ev.pair_form.normal = eta - lam, (ev.D + 2) * (lam + eta)
