"""The SPAM solid [book 8.6, 9.7, 9.13]: a hypoelastic stress deviator integrated as a particle variable, its
Jaumann rotation, perfectly plastic yield, and tensile failure. The rules themselves are shared with the finite
elements (spam/core/solids/); these units carry them into the particle right-hand side."""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError, non_negative, positive
from spam.core.solids.plasticity import RULES
from spam.core.solids.stress import deviator_rate, yield_and_fail
from spam.effects.base import EMPTY1, Effect


def _needs_elasticity(name: str, scene) -> None:
    if "elasticity" not in scene.effects:
        raise SceneError(f"effect '{name}' acts on the elastic stress deviator: list effect 'elasticity' too")


class Elasticity(Effect):
    """Hypoelastic stress deviator s, s_dot = 2 eta (eps_dot - tr(eps_dot) I / 2), sigma = -P I + s; 2D
    [book 8.6, 9.7]."""

    name = "elasticity"
    schema = {"shear_modulus": Key(float, doc="shear modulus eta (Lame constant; book 9.7: 1/2)", check=positive)}
    needs = frozenset({"grad_v"})

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.shear_modulus = params.shear_modulus
        eff = setup.scene.effects
        self.jaumann = "jaumann" in eff
        self.yield_stress = eff.plasticity.yield_stress if "plasticity" in eff else 0.0
        self.yield_rule = RULES[eff.plasticity.rule] if "plasticity" in eff else 1

    @classmethod
    def check(cls, scene):
        if scene.domain.dimension != 2:
            raise SceneError(f"effect 'elasticity' is two-dimensional (domain.dimension = {scene.domain.dimension})")

    def fluxes(self, ev):
        """The elastic-plastic deviator in the stress, zero where the material failed [book 9.7, 9.13]."""
        col = ev.rates.col_s
        s_all = ev.extend("deviator", np.ascontiguousarray(ev.y[:, col:col + 2]))
        if ev.broken is not None:
            s_all[ev.broken] = 0.0
        sigma = ev.tensor_stress()
        sigma[:, 0, 0] += s_all[:, 0]
        sigma[:, 1, 1] -= s_all[:, 0]
        sigma[:, 0, 1] += s_all[:, 1]
        sigma[:, 1, 0] += s_all[:, 1]

    def state_rates(self, ev):
        col = ev.rates.col_s
        deviator_rate(ev.grad_v, np.ascontiguousarray(ev.y[:, col:col + 2]), self.shear_modulus, self.jaumann,
                      ev.dy[:, col:col + 2])

    def after_step(self, y, rates):
        """Perfectly plastic yield and tensile failure of the deviator after a full step [book 9.7, 9.13]."""
        col, col_ep = rates.col_s, rates.col_ep
        s = np.ascontiguousarray(y[:, col:col + 2])
        failed = rates.failed if rates.failed.size == y.shape[0] else np.zeros(y.shape[0], dtype=np.bool_)
        eps_p = y[:, col_ep].copy() if col_ep >= 0 else EMPTY1
        yield_and_fail(s, failed, self.yield_stress, self.yield_rule, self.shear_modulus, eps_p)
        y[:, col:col + 2] = s
        if col_ep >= 0:
            y[:, col_ep] = eps_p


class Jaumann(Effect):
    """Jaumann rotation of the stress deviator, (-2 omega s_xy, 2 omega s_xx) [book 8.6, 8.8]; needs elasticity
    (which applies it in its deviator rate)."""

    name = "jaumann"
    schema = {}
    needs = frozenset({"grad_v"})

    @classmethod
    def check(cls, scene):
        _needs_elasticity(cls.name, scene)


class Plasticity(Effect):
    """Perfectly plastic yield by radial return of the deviator, the rule shared with the finite elements
    [book 2.9, 9.7, 9.13]; needs elasticity (which applies it after each step)."""

    name = "plasticity"
    schema = {
        "yield_stress": Key(float, doc="yield strength Y", check=positive),
        "rule": Key(str, "shear", "yield invariant: shear (book 9.13, sigma_xx = 2 Y in tension) or "
                                  "longitudinal_2d (book 2.9)", choices=("shear", "longitudinal_2d")),
    }

    @classmethod
    def check(cls, scene):
        _needs_elasticity(cls.name, scene)

    def state_rates(self, ev):
        ev.dy[:, ev.rates.col_ep] = 0.0  # the plastic strain changes only by the radial return


class TensileFailure(Effect):
    """Tensile failure: where the mean stress -P exceeds the limit, the particle carries no stress and its deviator
    (and continuity density) is reset [book 9.13]."""

    name = "tensile_failure"
    reorderable = False  # rates.failed, set in an evaluation, is read by the next step's yield rule
    schema = {
        "stress": Key(float, doc="tensile strength sigma_tensile", check=positive),
        "plastic_strain": Key(float, 0.0, "also fail where the equivalent plastic strain exceeds this (0: never; "
                                          "the finite elements' second rule, book 9.10; needs plasticity)",
                              check=non_negative),
        "density": Key(float, 0.0, "stress-free density to reset a continuity density to (0: material.rho0)",
                       check=non_negative),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.stress, self.plastic_strain = params.stress, params.plastic_strain
        self.density = params.density or setup.scene.material.rho0

    @classmethod
    def check(cls, scene):
        eff = scene.effects
        if eff.tensile_failure.plastic_strain > 0 and "plasticity" not in eff:
            raise SceneError(f"key 'effects.tensile_failure.plastic_strain' = {eff.tensile_failure.plastic_strain!r}: "
                             "needs effect 'plasticity' (no plastic strain without it)")
        if "pressure" not in eff:
            raise SceneError("effect 'tensile_failure' tests the mean stress -P: list effect 'pressure' too")

    def pressure(self, ev):
        """No stress where the mean stress -P exceeds the strength, or the plastic strain its limit (permanent)."""
        broken = -ev.P > self.stress
        if self.plastic_strain > 0:
            broken |= ev.extend("scalar", ev.y[:, ev.rates.col_ep]) > self.plastic_strain
        ev.P_force[broken] = 0.0
        ev.broken = broken
        ev.rates.failed = broken[:ev.N]

    def after_step(self, y, rates):
        if rates.col_s >= 0 and rates.col_rho >= 0:  # a failed particle's continuity density is stress-free
            failed = rates.failed if rates.failed.size == y.shape[0] else np.zeros(y.shape[0], dtype=np.bool_)
            y[failed, rates.col_rho] = self.density
