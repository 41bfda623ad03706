"""The tensile instability of book 8.3 (Fig. 8.3) and its remedies, as runs of one scene.

A lattice under tension has P < 0, and the SPAM pair forces are then those of an attractive pair potential
(Swegle, Hicks and Attaway): a tiny seed velocity grows exponentially after about one Einstein period. The
remedies the book lists (core potential, artificial viscosity, Monaghan's averaged velocities) and Monaghan's
artificial stress (2000, beyond the book) are effects added to the same scene.
"""

from __future__ import annotations

import numpy as np

SCENE = "book-8.3-tensile-instability"

#: remedy -> scene changes (the core as in book 9.5: 100 (1 - r^2/0.8^2)^4; the others at their defaults)
REMEDIES = {
    "none": {},
    "core": {"effects.core.epsilon": 100.0, "effects.core.sigma": 0.8},
    "artificial_viscosity": {"effects.artificial_viscosity.form": "pair"},
    "xsph": {"effects.xsph": {}},
    "artificial_stress": {"effects.artificial_stress.epsilon": 0.2},
}


def growth_rate(t, ke, decades: float = 2.0) -> float:
    """Exponential rate d ln KE / dt, fitted where ln KE has left its start by `decades` decades and is still as
    far below its largest value (the induction time and the saturation excluded); over the second half of the
    run when KE never grew that much (a bounded run: its slow drift)."""
    t, lk = np.asarray(t, float), np.log(np.asarray(ke, float))
    base = lk[: max(2, lk.size // 10)].max()
    window = (lk > base + decades * np.log(10)) & (lk < lk.max() - decades * np.log(10))
    if window.sum() < 3:
        window = t >= 0.5 * t[-1]
    return float(np.polyfit(t[window], lk[window], 1)[0])


def run(remedy: str = "none", seed: float = 1.6e-5, changes=None, progress=False):
    """One run of the Fig. 8.3 scene with a remedy and the seed velocity of particle 0; `changes` {dotted key:
    value} last."""
    from spam import solver
    from spam.core.scene import load_scene

    if remedy not in REMEDIES:
        raise ValueError(f"remedy = {remedy!r}: expected one of {', '.join(REMEDIES)}")
    scene = load_scene(SCENE, {**REMEDIES[remedy], "initial.kick": [0, seed, 0.0], **(changes or {})}, solver=solver)
    result = solver.run(scene, progress=progress)
    t, ke = np.asarray(result.series["time"]), np.asarray(result.series["kinetic_energy"])
    return {"remedy": remedy, "seed": seed, "time": t, "kinetic_energy": ke, "growth_rate": growth_rate(t, ke),
            "growth": float(ke.max() / ke[0]), "final_growth": float(ke[-1] / ke[0]),
            "wall_seconds": result.wall_seconds, "result": result}
