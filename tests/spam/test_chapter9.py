"""The particle side of book chapter 9: shared loads and bodies, the rigid ball, plastic-strain failure, the
logarithmic equation of state and the density-derivative potentials as effects."""

import numpy as np
import pytest

from continuum.fe import eos as fe_eos
from spam import eos
from spam.core.loads import taper_half_width
from spam.core.perforation import perforated
from spam.core.result import SimulationError
from comparisons.solvers import load_scene, solver_module
from spam.core.solids.plasticity import RULES
from spam.core.solids.stress import yield_and_fail
from spam.solver import initial_state
from spam.core.paths import SCENES



def _scene(name, *overrides):
    return load_scene(SCENES / name, list(overrides))


def test_logarithmic_eos_is_the_fe_linear_law_and_thermodynamically_consistent():
    """P = B ln(rho/rho0) as the FE's hypoelastic law; de/drho = P/rho^2 and c^2 = dP/drho (book 8.6)."""
    kind, params = eos.eos_parameters("logarithmic", 2, B0=2.0, rho0=1.0)
    rho = np.array([0.8, 0.95, 1.0, 1.1, 1.3])
    P, e, c = np.empty(5), np.empty(5), np.empty(5)
    eos.evaluate(kind, params, rho, np.zeros(5), P, e, c)
    fe_P = [fe_eos.pressure(r, 1.0, 2.0, fe_eos.LINEAR, 4.0, 8.0) for r in rho]
    np.testing.assert_allclose(P, fe_P, rtol=1e-14)
    d = 1e-6
    for i, r in enumerate(rho):
        Pp, ep, cp = np.empty(1), np.empty(1), np.empty(1)
        Pm, em, cm = np.empty(1), np.empty(1), np.empty(1)
        eos.evaluate(kind, params, np.array([r + d]), np.zeros(1), Pp, ep, cp)
        eos.evaluate(kind, params, np.array([r - d]), np.zeros(1), Pm, em, cm)
        assert (ep[0] - em[0]) / (2 * d) == pytest.approx(P[i] / r**2, rel=1e-7, abs=1e-9)
        assert (Pp[0] - Pm[0]) / (2 * d) == pytest.approx(c[i] ** 2, rel=1e-7)
    assert e[2] == 0.0 and P[2] == 0.0  # stress-free at rho0


def test_tapered_bar_and_window_loads_match_the_finite_elements():
    """Book 9.4-9.5: the particle bar fills the FE taper with the FE's mass, and the window loads on both bodies
    agree: equal and opposite, the same total per window (both carry unit density)."""
    from continuum.fe.solver import build_body

    spam = _scene("book-9.4-spam-tension-windows.toml")
    y, model, rates = initial_state(spam)
    x = y[:, :2]
    assert x.shape[0] == 96 * 24
    assert np.all(np.abs(x[:, 1]) < taper_half_width(x[:, 0], 96.0, 24.0) + 1e-12)
    t = 1000.0
    f = rates.evaluate(y, t)
    acc = f["dy"][:, 2:4]
    load_particles = model.mass * acc[:, 0]
    assert abs(load_particles.sum()) < 1e-12 * np.abs(load_particles).sum()
    fe = build_body(_scene("book-9.4-fe-tension-windows.toml"))
    load_nodes = fe.mass * fe.windows.acceleration(fe.x0[:, 0], t)
    right_p, right_n = load_particles[x[:, 0] > 0].sum(), load_nodes[fe.x0[:, 0] > 0].sum()
    assert model.mass.sum() == pytest.approx(fe.mass.sum(), rel=1e-3)
    assert right_p == pytest.approx(right_n, rel=1e-3)


def test_ball_exchanges_momentum_exactly_and_conserves_energy():
    """Book 9.11: ball and MD plate, total momentum zero throughout and energy constant (RK4, dt = 0.0025)."""
    scene = _scene("book-9.11-md-penetration.toml", "time.t_end=3.0", "output.every=100", "output.snapshots=0",
                   "projectile.velocity=[0.0, -2.0]")
    r = solver_module("md").run(scene, None, progress=False)
    s = r.series
    assert max(abs(v) for v in s["momentum_y"]) < 1e-9 * r.model.mass.sum()
    assert max(abs(v) for v in s["momentum_x"]) < 1e-9 * r.model.mass.sum()
    assert max(s["contact_energy"]) > 1.0  # the ball did hit the plate
    drift = np.ptp(s["total_energy"]) / abs(s["ball_kinetic_energy"][0])
    assert drift < 1e-6
    assert s["ball_vy"][-1] > -2.0 + 0.05  # and was slowed by it


def test_particle_reaching_the_ball_stops_the_run_with_a_message():
    """A particle that passes the contact barrier is a blow-up, named with its position and the ball's."""
    scene = _scene("book-9.11-md-penetration.toml", "time.t_end=2.0", "output.every=20", "output.snapshots=0",
                   "projectile.epsilon=0.001", "projectile.velocity=[0.0, -4.0]")
    with pytest.raises(SimulationError, match="passed the contact barrier into the ball"):
        solver_module("md").run(scene, None, progress=False)


def test_perforation_is_judged_in_the_plate_frame():
    """The far surface moves with the plate's centre of mass (zero-momentum frame of book 9.9)."""
    assert perforated(-12.5, 6.0, -1.0, -6.0, 0.0)
    assert not perforated(-12.5, 6.0, -1.0, -6.0, -1.0)  # the plate moved down 1 with the ball: still inside
    assert not perforated(-11.5, 6.0, -1.0, -6.0, 0.0)


def test_plastic_strain_grows_as_the_finite_elements_measure_it():
    """Radial return from a trial shear stress 2Y (shear rule): s_xy -> Y and eps_p += s:(t - s)/(2 eta Y) = Y/eta
    (the FE's increment, continuum.fe.forces)."""
    Y, eta = 0.01, 0.5
    s = np.array([[0.0, 2.0 * Y], [0.0, 0.5 * Y]])
    eps = np.zeros(2)
    yield_and_fail(s, np.zeros(2, dtype=np.bool_), Y, RULES["shear"], eta, eps)
    assert s[0, 1] == pytest.approx(Y, rel=1e-14) and s[1, 1] == 0.5 * Y
    assert eps[0] == pytest.approx(2 * Y * Y / (2 * eta * Y), rel=1e-14) and eps[1] == 0.0


def test_plastic_strain_failure_removes_the_stress():
    """Book 9.10 second failure rule: a particle past the plastic-strain limit carries no stress."""
    scene = _scene("book-9.10-spam-penetration.toml", "projectile.present=false")
    y, model, rates = initial_state(scene)
    y[:, 2:4] = 0.0
    y[:, rates.col_rho] = 1.05  # compressed everywhere
    y[5, rates.col_ep] = 1.5
    f = rates.evaluate(y, 0.0)
    assert np.all(f["stress"][5] == 0.0)
    assert f["stress"][6, 0, 0] < 0.0
    rates.post_step(y, 0.1)
    assert y[5, rates.col_rho] == 1.0  # reset to the stress-free density


def test_spamlike_md_conserves_energy_and_momenta():
    """Book 8.2, 9.6: with H = K + Phi_EA + Phi_surface + Phi_curvature + Phi_core and no damping, the energy is
    constant up to the RK4 error (falls like dt^4: the forces are the exact gradient); the potentials are pair
    sums of invariants, so the momentum is constant to round-off and the angular momentum to the RK4 error (the
    exact zero torque sum is tested in test_density_potentials)."""
    drift = {}
    for dt in (0.01, 0.005):
        scene = _scene("book-9.12-spamlike-md-penetration.toml", "projectile.present=false", "time.t_end=2.0",
                       f"time.dt={dt}", "output.every=20", "output.snapshots=0", "initial.velocity=random",
                       "initial.velocity_amplitude=0.05")
        r = solver_module("spam").run(scene, None, progress=False)
        s = r.series
        assert s["gradient_energy"][-1] > 0.0  # the surface and curvature terms are live
        drift[dt] = np.ptp(s["total_energy"]) / abs(s["total_energy"][0])
        assert max(abs(v) for v in s["momentum_x"] + s["momentum_y"]) < 1e-11
        assert np.ptp(s["angular_momentum"]) < 1e-7 * abs(s["angular_momentum"][0])
    assert drift[0.005] < 1e-7
    assert np.log2(drift[0.01] / drift[0.005]) > 3.0


def test_md_tension_loads_are_calibrated_to_the_reported_total():
    """Book 9.3 / SPEC B.25: at t = 618 the windows pull each half of the phi_{4,8} crystal with about 130."""
    scene = _scene("book-9.3-md-tension.toml")
    module = solver_module("md")
    y, model, rates = module.initial_state(scene)
    f = rates.evaluate(y, 618.0)
    load = model.mass * f["dy"][:, 2]
    x = y[:, 0]
    assert load[x > 0].sum() == pytest.approx(130.0, rel=0.03)
    assert load[x < 0].sum() == pytest.approx(-130.0, rel=0.03)


def test_figure_outcomes():
    """Perforation (beyond the far surface, or coasting out of contact through the hole), bounce, embedded."""
    from types import SimpleNamespace

    from comparisons.figures.solids import outcome

    scene = _scene("book-9.11-md-penetration.toml")
    t = list(np.linspace(0.0, 10.0, 20))

    def run(ball_y, ball_vy, contact, shift=0.0):
        return SimpleNamespace(series={"time": t, "ball_y": [ball_y] * 20, "ball_vy": [ball_vy] * 20,
                                       "contact_energy": [contact] * 20, "body_shift": [shift] * 20})
    assert outcome(scene, run(-11.0, -0.5, 0.0)) == "perforation"
    assert outcome(scene, run(0.0, -0.2, 0.0)) == "perforation"  # coasting through its hole
    assert outcome(scene, run(0.0, -0.2, 3.0)) == "embedded"  # still pushing
    assert outcome(scene, run(8.0, 0.3, 0.0)) == "bounce"
