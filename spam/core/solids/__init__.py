"""Solid-mechanics rules shared by the particle (SPAM) and finite-element solvers: yield and stress rotation."""

from spam.core.solids.jaumann import jaumann_rate, rotate_stress
from spam.core.solids.plasticity import (
    LONGITUDINAL_2D, SHEAR, VON_MISES_PLANE_STRAIN, RULES, radial_return, yield_ratio,
)

__all__ = ["jaumann_rate", "rotate_stress", "radial_return", "yield_ratio",
           "LONGITUDINAL_2D", "SHEAR", "VON_MISES_PLANE_STRAIN", "RULES"]
