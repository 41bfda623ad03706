"""The integrators beside the book's RK4: their order on a SPAM sound wave, the leapfrog's bounded energy, and the
scene key that selects them."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam.core.scene.schema import SceneError
from spam.diagnostics import diagnostics
from spam.integrators import INTEGRATORS
from spam.solver import initial_state
from tests.spam.scenes import fluid


def _sound_wave(name, dt, t_end=4.0, n=16, amplitude=0.01):
    """Velocities and energies after t_end of a standing sound wave v_x = A sin(2 pi x / L) on a 16 x 16 periodic
    lattice (h = 2.5 spacings: no pair near the kernel's edge, so the right-hand side is smooth in time)."""
    y, _, rates = initial_state(load_scene(fluid(n=n, h=2.5, displacement=0.0, velocity="zero")))
    y[:, 2] = amplitude * np.sin(2.0 * np.pi * y[:, 0] / n)
    step, t = INTEGRATORS[name], 0.0
    for _ in range(int(round(t_end / dt))):
        y = step(rates, y, t, dt)
        t += dt
    return y[:, 2:]


@pytest.mark.parametrize("name, order", [("rk4", 4.0), ("leapfrog", 2.0), ("predictor-corrector", 2.0)])
def test_integrator_converges_at_its_order(name, order):
    """Observed order log2(|y_dt - y_dt/2| / |y_dt/2 - y_dt/4|) at dt = 0.2, 0.1, 0.05, fixed particles."""
    a, b, c = (_sound_wave(name, dt) for dt in (0.2, 0.1, 0.05))
    observed = np.log2(np.abs(a - b).max() / np.abs(b - c).max())
    assert observed == pytest.approx(order, abs=0.15)


def test_leapfrog_energy_bounded_without_drift():
    """A barotropic (Hamiltonian) fluid, 2000 leapfrog steps of 0.1: the energy error oscillates within 1e-4 and
    its mean moves by less than a twentieth of that amplitude from the first quarter of the run to the last."""
    y, model, rates = initial_state(load_scene(fluid(n=10, eos="polytropic")))
    energy = lambda y, t: diagnostics(model, rates.evaluate(y, t, with_energies=True))["total_energy"]
    e0, t, errors = energy(y, 0.0), 0.0, []
    for k in range(2000):
        y = rates.post_step(INTEGRATORS["leapfrog"](rates, y, t, 0.1), t + 0.1)
        t += 0.1
        if k % 20 == 0:
            errors.append(energy(y, t) / e0 - 1.0)
    errors = np.array(errors)
    quarter = errors.size // 4
    assert np.abs(errors).max() < 1e-4
    assert abs(errors[-quarter:].mean() - errors[:quarter].mean()) < 0.05 * np.abs(errors).max()
    # one evaluation a step, one more at the start, and the observations (e0 and every 20th step)
    assert rates.calls["forces"] == 2000 + 1 + 1 + errors.size


def test_integrator_key_names_what_is_allowed():
    with pytest.raises(SceneError, match=r"time.integrator.*'euler'.*'rk4'.*'leapfrog'.*'predictor-corrector'"):
        load_scene({**fluid(), "time": {"dt": 0.1, "steps": 1, "integrator": "euler"}})


@pytest.mark.parametrize("name", ["leapfrog", "predictor-corrector"])
def test_solver_runs_each_integrator(name):
    scene = load_scene({**fluid(n=8), "time": {"dt": 0.05, "steps": 20, "integrator": name}})
    from spam.solver import run

    result = run(scene, progress=False)
    assert abs(result.final["total_energy"] / result.series["total_energy"][0] - 1.0) < 1e-3


def test_leapfrog_reuses_its_last_evaluation_unless_the_state_changed():
    """One evaluation a step; a fresh one when something outside the step changed a velocity (a mirror bounce)."""

    class Oscillator:
        D, calls = 1, 0

        def __call__(self, y, t):
            self.calls += 1
            return np.column_stack([y[:, 1], -y[:, 0]])

    f, y, dt = Oscillator(), np.array([[1.0, 0.0]]), 0.1
    y = INTEGRATORS["leapfrog"](f, y, 0.0, dt)
    assert f.calls == 2  # the first step evaluates at its start too
    y = INTEGRATORS["leapfrog"](f, y, dt, dt)
    assert f.calls == 3
    y[:, 1] = -y[:, 1]  # a bounce reverses the velocity
    INTEGRATORS["leapfrog"](f, y, 2 * dt, dt)
    assert f.calls == 5
