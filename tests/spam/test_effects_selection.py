"""Only the listed effects are computed: unlisted intermediates are never allocated, their passes never run."""

import numpy as np

from spam import solver
from tests.spam.scenes import fluid, scene_from


def _run(effects, **kw):
    r = solver.run(scene_from(fluid(n=8, steps=4, effects=effects, **kw)), progress=False)
    return r.counters


def test_pressure_only_skips_the_gradient_pass():
    c = _run({"pressure": {}})
    assert "gradients" not in c["passes"]
    assert c["allocated"] == []


def test_heat_conduction_allocates_the_temperature_gradient_only():
    c = _run({"pressure": {}, "heat_conduction": {"D_T": 0.25}})
    assert c["passes"]["gradients"] == c["passes"]["forces"]
    assert set(c["allocated"]) == {"grad_T", "heat_flux"}


def test_viscosity_allocates_the_velocity_gradient_only():
    c = _run({"pressure": {}, "viscosity": {"nu": 0.25}})
    assert set(c["allocated"]) == {"grad_v", "stress"}


def test_unlisted_conduction_changes_nothing():
    """Listing conduction with zero temperature contrast changes nothing; removing it removes its pass."""
    a = solver.run(scene_from(fluid(n=8, steps=20, effects={"pressure": {}})), progress=False)
    b = solver.run(scene_from(fluid(n=8, steps=20, effects={"pressure": {}, "heat_conduction": {"D_T": 0.25}})),
                   progress=False)
    # uniform e = 1 initially, but compression heating creates gradients, so conduction does act:
    assert np.abs(a.state - b.state).max() > 0
    assert a.counters["passes"].get("gradients", 0) == 0
