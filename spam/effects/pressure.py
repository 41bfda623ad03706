"""The pressure force and the compression work [book 3.9], in the book's symmetric form or the difference form.

Symmetric (the book): dv_i/dt = -sum_j m_j [(P/rho^2)_i + (P/rho^2)_j] grad_i w_ij, summed with the other
stresses by spam/passes.py:forces. Difference: dv_i/dt = -sum_j (m_j / rho_i rho_j) (P_j - P_i) grad_i w_ij,
optionally with kernel-gradient-corrected gradients, by spam/pair_forms.py (why, and what each gives up, is in
that module's docstring).
"""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError
from spam.effects.base import Effect
from spam.gradient_correction import correction_matrices


class Pressure(Effect):
    """Pressure force and compression work: the book's symmetric (P/rho^2)_i + (P/rho^2)_j [book 3.9], or the
    difference form."""

    name = "pressure"
    schema = {
        "form": Key(str, "symmetric", "symmetric: the book's (P/rho^2)_i + (P/rho^2)_j, exactly conservative; "
                                      "difference: -(P_j - P_i)/(rho_i rho_j), free of the error proportional to "
                                      "P on a disordered arrangement (spam/pair_forms.py)",
                    choices=("symmetric", "difference")),
        "images": Key(str, "state", "pressure of mirror images: state, from the equation of state of the image's "
                                    "density and temperature (book 5.4, 5.10); hydrostatic, the twin's pressure "
                                    "continued by rho g . (x_image - x_twin) (Adami, Hu and Adams 2012), which a "
                                    "dynamic temperature image cannot push below zero",
                      choices=("state", "hydrostatic")),
        "correction": Key(str, "none", "kernel-gradient correction of the difference form: none; kernel, "
                                       "gradients multiplied by the inverse moment matrix so that a linear "
                                       "pressure (hydrostatic) pushes exactly on any arrangement (Bonet and Lok "
                                       "1999; spam/gradient_correction.py)",
                          choices=("none", "kernel")),
        "energy": Key(str, "galilean", "compression work of the difference form: galilean, -(P/rho) sum_j V_j "
                                       "v_ji . grad w, invariant under a uniform velocity; conservative, the "
                                       "force's adjoint -(P/rho) sum_j V_j (v_i + v_j) . grad w, total energy "
                                       "exact, frame-dependent through the zeroth moment (spam/pair_forms.py)",
                      choices=("galilean", "conservative")),
    }

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.difference = params.form == "difference"
        self.hydrostatic_images = params.images == "hydrostatic"
        self.corrected = params.correction == "kernel"
        self.conservative = params.energy == "conservative"
        self.needs = frozenset({"first_moments"}) if self.corrected and self.difference else frozenset()

    @classmethod
    def check(cls, scene):
        p = scene.effects.pressure
        kinds = [getattr(scene.boundaries, "xyz"[a]) for a in range(scene.domain.dimension)]
        if p.correction != "none" and p.form != "difference":
            raise SceneError(f"key 'effects.pressure.correction' = {p.correction!r}: corrects the difference "
                             f"form; needs effects.pressure.form = 'difference' (got {p.form!r})")
        if p.energy == "conservative" and (p.form != "difference" or p.correction != "none" or "sheared" in kinds):
            raise SceneError(f"key 'effects.pressure.energy' = 'conservative': the adjoint work of the uncorrected "
                             f"difference form in the lab frame; needs effects.pressure.form = 'difference', "
                             f"correction = 'none' and no sheared boundary (got form {p.form!r}, correction "
                             f"{p.correction!r}, boundaries {kinds!r})")

    def pressure(self, ev):
        rates = ev.rates
        if self.hydrostatic_images and rates.ghosts is not None and not ev.model.boundaries.sheared:
            ev.P = rates.ghosts.hydrostatic_pressure(ev.P[:ev.N], ev.rho, ev.x, ev.ghost_x, ev.model.gravity)
        ev.P_force = ev.P.copy()

    def fluxes(self, ev):
        if self.difference:  # the pressure acts through the pair forms, not the symmetric stress
            ev.P_pair, ev.P_force = ev.P_force, np.zeros(ev.P_force.size)

    def pair_terms(self, ev):
        if not self.difference:
            return
        form = ev.pair_form
        form.P, form.conservative = ev.P_pair, self.conservative
        if self.corrected:  # L_i = M_i^-1, first-order consistent pair gradients
            rates, N, D = ev.rates, ev.N, ev.D
            correction = rates.field("correction", (N, D, D))
            correction_matrices(ev.first_moments, correction)  # M_i from the gradient pass
            rates.calls["gradient_correction"] += 1
            form.correction = correction
