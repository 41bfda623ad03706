"""A relaxed, disordered start, beyond the book: the scene's initial arrangement moved down the gradient of its
particle concentration until it is evenly spread (a "glass").

A lattice under pressure is not a stable arrangement of a fluid (book 6.11): it rearranges in the first few
sound-crossing times and releases its rearrangement as particle-scale velocity noise. Started from an
arrangement that is already disordered and evenly spread, a fluid has no such rearrangement to make (the
"perturbed start" of PySPH's transport-velocity scheme; the particle packing of Colagrossi et al., Phys. Rev. E
85, 2012). The relaxation is purely geometric, and shares the shifting law of
spam/effects/particle_shifting.py and the scene's own walls and images:

    x_i <- x_i - a h^2 sum_j V_j [1 + 0.2 (w_ij / w(dp))^4] grad_i w_ij,     a = 0.05 per iteration,

for `initial.relax_iterations` iterations (100 by default) from the square lattice displaced at random by up
to 0.4 of its spacing (`initial.lattice = "glass"`; the seed is `initial.seed`). The displacement of one
iteration is a few hundredths of the spacing, so particles never tangle; the kernel moments it leaves are what
`spam.diagnostics:moment_errors` reports.
"""

from __future__ import annotations

import numpy as np

#: the step a of one iteration, in units of h^2 times the concentration gradient
STEP = 0.05


def relax(scene, x: np.ndarray, iterations: int) -> np.ndarray:
    """The arrangement x after `iterations` relaxation steps in the scene's box, walls and kernel."""
    from spam.model import model_from_scene
    from spam.rates import Rates

    shifted = scene.replace({"effects": False, "initial.lattice": "square", "time.unchecked_dt": True,
                             "effects.particle_shifting": {"convective_correction": False}})
    model = model_from_scene(shifted, x.shape[0])
    unit = model.effect("particle_shifting")
    unit.beta = STEP * model.h  # dr = -beta h c grad C dt with c dt = 1: a h^2 grad C
    rates = Rates(model)
    y = np.zeros((x.shape[0], rates.ncomp))
    y[:, :model.dim] = x
    if rates.col_e >= 0:
        y[:, rates.col_e] = 1.0 / ((model.gamma - 1.0) * model.gamma)  # c = 1
    for _ in range(iterations):
        f = rates.evaluate(y, 0.0)
        c = f["sound"][:, None]
        y[:, :model.dim] += np.divide(f["dy"][:, :model.dim], c, out=np.zeros_like(f["x"]), where=c > 0)
        y = rates.post_step(y, 0.0)
    return y[:, :model.dim].copy()
