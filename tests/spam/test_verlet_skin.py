"""The Verlet skin (spam/verlet.py): a table reused across stages and steps gives the results of one rebuilt at
every evaluation, to round-off, with mirror images, fixed wall particles and periodic wrapping."""

import numpy as np
import pytest

from comparisons import rayleigh_benard as rb
from comparisons.solvers import load_scene
from spam.integrators import INTEGRATORS
from spam.solver import initial_state
from tests.spam.scenes import fluid


def _run(scene, skin, steps, dt, integrator="rk4"):
    y, _, rates = initial_state(scene.replace({"resolution.skin": skin}))
    t = 0.0
    for _ in range(steps):
        y = rates.post_step(INTEGRATORS[integrator](rates, y, t, dt), t + dt)
        t += dt
    return y, rates.evaluate(y, t, with_energies=True), rates.calls


@pytest.mark.parametrize("walls", ["dynamic", "fixed"])
def test_skin_equals_rebuilding_every_evaluation_with_walls(walls):
    """Rayleigh-Benard, N = 450, mirror images or fixed wall particles: 20 RK4 steps agree to 1e-12 of the state's
    scale, the neighbour counts (within h) exactly, with a handful of builds instead of one per evaluation."""
    scene = rb.spam_scene(450, 3.0, walls)
    y0, f0, calls0 = _run(scene, 0.0, 20, 0.2)
    y1, f1, calls1 = _run(scene, 0.2, 20, 0.2)
    assert np.abs(y1 - y0).max() < 1e-12 * np.abs(y0).max()
    assert np.array_equal(f1["count"], f0["count"])
    assert calls0["neighbours"] == calls0["forces"] and calls1["neighbours"] < calls1["forces"] / 10


def test_skin_follows_moving_particles_in_a_periodic_box():
    """A hot disordered periodic fluid that moves far enough to force rebuilds (leapfrog, 60 steps): round-off
    agreement, and more than one build."""
    scene = load_scene(fluid(n=12, velocity_amplitude=1.0))
    y0, f0, _ = _run(scene, 0.0, 60, 0.05, "leapfrog")
    y1, f1, calls = _run(scene, 0.1, 60, 0.05, "leapfrog")
    assert np.abs(y1 - y0).max() < 1e-11 * np.abs(y0).max()
    assert np.array_equal(f1["count"], f0["count"])
    assert 2 < calls["neighbours"] < calls["forces"]
