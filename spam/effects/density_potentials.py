"""The potentials of the density derivatives [book 8.2, 5.7, 9.6]: the surface potential
Phi = c sum_i |grad rho_i|^2 / 2 and the invariant-curvature strength potential
Phi = c sum_i [(rho_xx - rho_yy)^2 / 2 + 2 rho_xy^2]. Both come from one pass over the density derivatives
(spam/density_potentials.py), made once when both are listed."""

from __future__ import annotations

import numpy as np

from spam import density_potentials
from spam.core.scene.schema import Key, SceneError, positive
from spam.effects.base import EMPTY2, Effect


class _DensityPotential(Effect):
    """The shared pass: the derivatives each listed potential needs, its forces, and (with energies) its energy."""

    @classmethod
    def check(cls, scene):
        dim = scene.domain.dimension
        kinds = [getattr(scene.boundaries, "xyz"[a]) for a in range(dim)]
        if dim != 2 or any(k in ("mirror", "fixed", "sheared") for k in kinds):
            raise SceneError(f"effect '{cls.name}' is two-dimensional and has no image rule: it needs "
                             f"domain.dimension = 2 and periodic or open boundaries (got {dim}D, boundaries {kinds!r})")

    def passes(self, ev):
        if not ev.once("density_potentials"):
            return
        eff = {e.name: e for e in ev.model.effects}
        surface_c = eff["surface_tension"].coefficient if "surface_tension" in eff else 0.0
        curvature_c = eff["curvature"].coefficient if "curvature" in eff else 0.0
        N, D, rates = ev.N, ev.D, ev.rates
        grad_rho = rates.field("grad_rho", (N, D)) if surface_c else EMPTY2
        curvature = rates.field("curvature", (N, 2)) if curvature_c else EMPTY2
        args = (ev.X, ev.mass, (ev.nb, ev.count), ev.geometry)
        density_potentials.density_derivatives(*args, grad_rho, curvature)
        density_potentials.surface_and_curvature_forces(*args, (surface_c, curvature_c), (grad_rho, curvature), ev.acc)
        rates.calls["density_potentials"] += 1
        if ev.with_energies:
            energy = np.zeros(N)
            if surface_c:
                energy += density_potentials.surface_energy(grad_rho, surface_c)
            if curvature_c:
                energy += density_potentials.curvature_energy(curvature, curvature_c)
            ev.outputs["gradient_energy"] = energy


class SurfaceTension(_DensityPotential):
    """Density-gradient surface potential Phi = c sum_i |grad rho_i|^2 / 2 [book 8.2]; 2D, no images."""

    name = "surface_tension"
    schema = {"coefficient": Key(float, doc="c (book 8.2: 1; 9.6 and 9.12: 1/20)", check=positive)}

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.coefficient = params.coefficient


class Curvature(_DensityPotential):
    """Invariant-curvature strength potential Phi = c sum_i [(rho_xx - rho_yy)^2 / 2 + 2 rho_xy^2], a shear
    modulus for a lattice solid (w4 at h = 2.30: G = 0.5 c) [book 5.7, 9.6]; 2D, no images."""

    name = "curvature"
    schema = {"coefficient": Key(float, 1.0, "c (book: 1)", check=positive)}

    def __init__(self, params, setup):
        super().__init__(params, setup)
        self.coefficient = params.coefficient
