"""The relaxed, disordered start (initial.lattice = "glass", spam/relaxation.py) and the transport-velocity law
of particle shifting (Adami, Hu and Adams 2013): both spread a disordered arrangement evenly."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.core.scene.schema import SceneError
from spam.diagnostics import moment_errors
from spam.remedies import remedy_overrides
from tests.spam.scenes import fluid


def _moments(lattice, **initial):
    scene = load_scene(fluid(n=32, eos="isothermal", velocity="zero", displacement=0.0, lattice=lattice, **initial))
    y, _, rates = solver.initial_state(scene)
    return y, moment_errors(rates, y, 0.0)


def test_a_glass_is_disordered_but_evenly_spread():
    """Relaxed from the lattice displaced by up to 0.4 spacings, the glass keeps its disorder (no particle is back
    on its site) while its kernel moments fall to those of a shifted flow: zeroth-moment error 0.150 after one
    iteration, 0.012 after the default 100 (first moment 0.095 -> 0.013; measured)."""
    lattice, _ = _moments("square")
    y1, rough = _moments("glass", relax_iterations=1)
    y, glass = _moments("glass")
    assert rough["zeroth_moment"] > 0.1
    assert glass["zeroth_moment"] < 0.1 * rough["zeroth_moment"]
    assert glass["first_moment"] < 0.2 * rough["first_moment"]
    offsets = np.abs(y[:, :2] - lattice[:, :2])
    assert np.median(offsets.max(axis=1)) > 0.1  # disordered, not relaxed back onto the lattice


def test_a_glass_keeps_the_box_and_the_seed():
    y, _ = _moments("glass", seed=7)
    again, _ = _moments("glass", seed=7)
    other, _ = _moments("glass", seed=8)
    assert np.array_equal(y, again) and not np.array_equal(y, other)
    assert y[:, :2].min() >= 0.0 and y[:, :2].max() <= 32.0


def test_a_glass_needs_images_or_periodic_copies():
    with pytest.raises(SceneError, match="'initial.lattice' = 'glass'.*allowed: periodic, mirror, reflecting"):
        load_scene(fluid(n=8, lattice="glass", boundaries={"x": "open", "y": "periodic"}))


def test_the_transport_velocity_spreads_a_disordered_arrangement():
    """The tvf law's shift -(p_b dt / m_i) sum_j (V_i^2 + V_j^2) grad_i w_ij, alone on a jittered lattice, evens
    out the summed density, as the delta+ law does (tests/spam/test_noise_remedies.py)."""
    d = fluid(n=16, effects={"particle_shifting": {"law": "tvf", "background_pressure": 1.0}}, eos="isothermal",
              velocity="zero", displacement=0.3, dt=0.3, steps=20)
    scene = load_scene(d)
    y0, _, rates = solver.initial_state(scene)
    spread0 = rates.evaluate(y0, 0.0)["rho"].std()
    result = solver.run(scene, progress=False)
    assert result.rates.evaluate(result.state, 0.0)["rho"].std() < 0.6 * spread0


def test_the_transport_velocity_needs_its_background_pressure():
    with pytest.raises(SceneError, match="background_pressure' = 0.0: the tvf law needs one > 0"):
        load_scene(fluid(n=8, effects={"pressure": {}, "particle_shifting": {"law": "tvf"}}))


def test_shifting_refuses_an_integrated_density_it_would_not_carry():
    """Without its convective corrections the shift moves particles without a dv . grad rho correction of an
    integrated density: at N = 5000 the Rayleigh-Benard rolls lost 36 % of their KE that way (README), so the
    combination is refused, naming the key; with the corrections it is a scene."""
    d = fluid(n=8, effects={"pressure": {}, "particle_shifting": {"convective_correction": False}})
    d["resolution"]["density"] = "continuity"
    with pytest.raises(SceneError, match="'resolution.density' = 'continuity' with effect 'particle_shifting' and "
                                         "convective_correction = false"):
        load_scene(d)
    d["effects"]["particle_shifting"]["convective_correction"] = True
    assert load_scene(d).resolution.density == "continuity"


def test_the_new_remedies_are_scene_settings():
    assert remedy_overrides("relaxed-start", ["pressure"]) == ['initial.lattice="glass"']
    assert remedy_overrides("tvf", ["pressure"])[-1] == "effects.particle_shifting.background_pressure=1.0"
    assert remedy_overrides("delta-sph", ["pressure"]) == ['resolution.density="continuity"',
                                                           "effects.density_diffusion={}"]
