"""The wall treatments of book 5.10 on the conducting rest state (uniform density, linear T, g = Delta T/H,
which is exactly hydrostatic for P = rho T; SPEC B.6.4).

A dynamic mirror, (T, v)_image = 2 (T, v)_wall - (T, v)_particle, continues the linear temperature through the
wall, so every particle, wall rows included, stays in balance to the lattice-sum factor of the pressure
gradient (2.1e-3 g at h = 3) and the constant heat flux leaves every temperature unchanged. A static mirror
(images at the wall temperature) breaks both in the rows next to the walls; this is why the book moved on to
the dynamic mirror after the 1D heat-flow experience.
"""

import numpy as np
import pytest

from spam import solver
from comparisons.solvers import load_scene
from comparisons.walls import WALLS
from tests.conftest import SCENES

G = 0.02


def _rates_at_rest(kind):
    scene = load_scene(SCENES / f"book-5.10-rayleigh-benard-spam-{kind}.toml", {"initial.velocity_amplitude": 0.0})
    y, _, rates = solver.initial_state(scene)
    dy = rates(y, 0.0)
    return y[:, 1], dy[:, 2:4], dy[:, 4]


def test_dynamic_mirror_keeps_the_conducting_state():
    height, acc, e_dot = _rates_at_rest("dynamic")
    assert np.abs(acc[:, 1]).max() < 3e-3 * G
    assert np.abs(acc[:, 0]).max() < 1e-12
    assert np.abs(e_dot).max() < 1e-15


def test_static_mirror_disturbs_the_wall_rows():
    height, acc, e_dot = _rates_at_rest("static")
    wall_rows = (height < 3.0) | (height > 47.0)
    assert np.abs(acc[wall_rows, 1]).max() > 0.1 * G
    assert np.abs(e_dot[wall_rows]).max() > 1e-3
    interior = (height > 6.0) & (height < 44.0)
    assert np.abs(acc[interior, 1]).max() < 3e-3 * G
    assert np.abs(e_dot[interior]).max() == pytest.approx(0.0, abs=1e-15)


def test_fixed_wall_particles_hold_their_place_and_values():
    """Fig. 5.11's fixed boundary particles: 2 h deep layers (6 rows at h = 3) below and above the fluid, at rest,
    at the wall temperature, never moved by the integrator."""
    scene = load_scene(SCENES / "book-5.10-rayleigh-benard-spam-fixed.toml", {"time.t_end": 0, "time.steps": 4})
    result = solver.run(scene, progress=False)
    model, y = result.model, result.state
    assert model.frozen == 2 * 6 * 100 and model.n_mobile == 5000
    y0, _, _ = solver.initial_state(scene)
    wall = slice(model.n_mobile, None)
    assert np.array_equal(y[wall], y0[wall])
    T = y[wall, 4]
    assert set(np.round(T, 12)) == {1.5, 0.5}
    assert np.all((y[wall, 1] < 0.0) == (T == 1.5))
    assert result.resolution["N"] == 5000


@pytest.mark.parametrize("walls", WALLS)
def test_energy_budget_closes(walls):
    """Total energy (kinetic + internal + gravitational) changes by the heat and work of the walls [book 5.10]:
    sampled every step over 8 time units, the account closes to the trapezoid rule's error, below 3e-3 of the
    heat through the floor at dt = 0.2 and falling like dt^2; insulated side walls pass no heat at all."""
    from comparisons.rayleigh_benard import spam_scene
    from spam.diagnostics import energy_budget

    residual = []
    for dt in (0.2, 0.1):
        base = spam_scene(450, 3.0, walls)
        scene = base.replace({"time.t_end": 0, "time.steps": int(8 / dt), "output.every": 1, "time.dt": dt})
        budget = energy_budget(solver.run(scene, progress=False).series)
        residual.append(abs(budget["residual"]))
        assert budget["heat_y_lower"] > 0 > budget["heat_y_upper"]
        assert abs(budget["heat_x_lower"]) < 1e-12 and abs(budget["heat_x_upper"]) < 1e-12
    assert residual[0] < 3e-3 * abs(budget["heat_y_lower"])
    assert 3.5 < residual[0] / residual[1] < 4.5


@pytest.mark.parametrize("floor", [None, 0.0])
def test_image_temperature_floor(floor):
    """A dynamic mirror images fluid hotter than twice the wall temperature below zero (2 T_wall - T); the wall
    key T_floor keeps every image at or above the floor, and leaves the other images as they were."""
    from comparisons.rayleigh_benard import spam_scene
    from spam.interpolation import particles_and_images

    scene = spam_scene(450, 3.0, "dynamic", T_floor=floor)
    y, model, rates = solver.initial_state(scene)
    H = scene.domain.upper[1]
    hot = y[:, 1] > H - 1.0
    y[hot, 4] = 1.5  # three times the ceiling's 0.5
    X, V, T = particles_and_images(rates, y, 0.0)
    above = X[model.n:, 1] > H
    images = T[model.n:][above]
    if floor is None:
        assert images.min() == pytest.approx(-0.5)
    else:
        assert images.min() == 0.0 and np.all(T[model.n:][~above] == particles_and_images(
            solver.initial_state(spam_scene(450, 3.0, "dynamic"))[2], y, 0.0)[2][model.n:][~above])
