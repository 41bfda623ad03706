"""delta-SPH density diffusion (spam/effects/density_diffusion.py): its rate on a smooth mode against
delta h c lap(rho), the renormalised form's exactness for a linear (hydrostatic) density, and what it is for,
the removal of continuity-density noise that the arrangement does not carry."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.core.scene.schema import SceneError
from spam.solver import initial_state
from tests.spam.scenes import fluid


def _scene(effects, n=32, displacement=0.0, density="continuity", **kw):
    s = fluid(n=n, eos="isothermal", effects=effects, displacement=displacement, velocity="zero", **kw)
    s["resolution"]["density"] = density
    return load_scene(s)


def test_the_rate_of_a_smooth_density_mode_is_delta_h_c_times_its_laplacian():
    """Molteni-Colagrossi: drho/dt = delta h c lap(rho) to leading order; measured 0.8 % off at k h = 0.59 on a
    32^2 lattice (the kernel's second-order error); the renormalised form removes the Laplacian's leading part
    (2.3 % of it is left on this mode)."""
    n, eps = 32, 1e-3
    k = 2 * np.pi / n
    rates_of = {}
    for form in ("molteni", "antuono"):
        y, model, rates = initial_state(_scene({"density_diffusion": {"form": form}}, n=n))
        y[:, rates.col_rho] = 1.0 + eps * np.sin(k * y[:, 0])
        f = rates.evaluate(y, 0.0)
        rates_of[form] = f["dy"][:, rates.col_rho]
        expected = -0.1 * model.h * f["sound"][0] * k * k * eps * np.sin(k * y[:, 0])
    assert np.abs(rates_of["molteni"] - expected).max() < 0.02 * np.abs(expected).max()
    assert np.abs(rates_of["antuono"]).max() < 0.05 * np.abs(expected).max()


def test_the_renormalised_form_leaves_a_linear_density_alone_on_a_disordered_arrangement():
    """A hydrostatic column's density is linear: Antuono's form vanishes for it on any arrangement, Molteni's
    feels the arrangement's zeroth-moment error (open box, interior particles)."""
    rate = {}
    for form in ("molteni", "antuono"):
        y, _, rates = initial_state(_scene({"density_diffusion": {"form": form}}, n=24, displacement=0.2,
                                           boundaries={"x": "open", "y": "open"}))
        y[:, rates.col_rho] = 1.0 + 0.01 * y[:, 1]
        inner = (np.abs(y[:, 0] - 12) < 6) & (np.abs(y[:, 1] - 12) < 6)
        rate[form] = np.abs(rates.evaluate(y, 0.0)["dy"][inner, rates.col_rho]).max()
    assert rate["antuono"] < 1e-13
    assert rate["molteni"] > 1e-4


def test_it_removes_continuity_density_noise_that_the_arrangement_does_not_carry():
    """A lattice at rest whose continuity density carries 1 % random noise: after 10 time units (200 steps) the
    noise (evolved minus summed density) is 0.0099 without the diffusion and 0.0014 with it (delta = 0.1)."""
    noise = {}
    for name, effects in (("none", {"pressure": {}}), ("delta", {"pressure": {}, "density_diffusion": {}})):
        scene = _scene(effects, n=24, steps=200, dt=0.05)
        y0, model, rates = initial_state(scene)
        y0[:, rates.col_rho] *= 1.0 + 0.01 * np.random.default_rng(3).standard_normal(y0.shape[0])
        r = solver.run(scene, progress=False, state_factory=lambda _: (y0.copy(), model, rates))
        evolved = r.rates.evaluate(r.state, 0.0)["rho"]
        summed = r.rates.evaluate(r.state, 0.0, summed_density=True)["rho"]
        noise[name] = (evolved - summed).std()
        assert r.counters["passes"].get("density_diffusion", 0) == (r.counters["passes"]["forces"] if name == "delta"
                                                                    else 0)
    assert noise["none"] > 0.008
    assert noise["delta"] < 0.3 * noise["none"]


def test_a_summed_density_is_refused_with_the_key_and_what_is_allowed():
    with pytest.raises(SceneError, match="resolution.density = 'summation'.*allowed: 'continuity'"):
        _scene({"pressure": {}, "density_diffusion": {}}, density="summation")
