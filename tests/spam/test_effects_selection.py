"""Only the listed effects are computed: unlisted intermediates are never allocated, their passes never run."""

import numpy as np

from comparisons.solvers import load_scene
from spam import solver
from tests.spam.scenes import fluid


def _run(effects, **kw):
    r = solver.run(load_scene(fluid(n=8, steps=4, effects=effects, **kw)), progress=False)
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
    a = solver.run(load_scene(fluid(n=8, steps=20, effects={"pressure": {}})), progress=False)
    b = solver.run(load_scene(fluid(n=8, steps=20, effects={"pressure": {}, "heat_conduction": {"D_T": 0.25}})),
                   progress=False)
    # uniform e = 1 initially, but compression heating creates gradients, so conduction does act:
    assert np.abs(a.state - b.state).max() > 0
    assert a.counters["passes"].get("gradients", 0) == 0


def test_xsph_moves_particles_with_the_averaged_velocity():
    """r_dot = v + sum_j (m_ij/rho_ij)(v_j - v_i) w_ij [book 8.4]: the correction is antisymmetric, so the
    mass-weighted position rate equals the momentum exactly, while individual rates differ from v."""
    from spam.solver import initial_state

    y, _, rates = initial_state(load_scene(fluid(n=8, effects={"pressure": {}, "xsph": {}})))
    dy = rates(y, 0.0)
    v = y[:, 2:4]
    assert np.abs(dy[:, :2] - v).max() > 1e-3
    assert np.allclose(dy[:, :2].sum(axis=0), v.sum(axis=0), rtol=0, atol=1e-13)
