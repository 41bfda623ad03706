"""Each result samples itself: `curve(name)` for a series, `on_grid(points)` for the final fields through the
solver's own sampler (SPAM: the f0 kernel average over particles and images; the grid: its interpolation)."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from continuum.fd import solver as fd
from spam import solver as spam
from tests.spam.scenes import fluid


@pytest.fixture(scope="module")
def spam_result():
    return spam.run(load_scene(fluid(steps=10)), progress=False)


def test_a_curve_is_time_and_values(spam_result):
    t, ke = spam_result.curve("kinetic_energy")
    assert t.shape == ke.shape == (len(spam_result.series["time"]),) and t[-1] == pytest.approx(0.2)
    assert np.all(ke > 0)


def test_an_unknown_curve_names_those_there_are(spam_result):
    with pytest.raises(KeyError, match="no series 'kinetic'.*kinetic_energy"):
        spam_result.curve("kinetic")


def test_spam_samples_its_particles_kernel_average(spam_result):
    """The f0 average of a uniform temperature is that temperature wherever a particle is in reach; the
    velocity is the mass-weighted kernel average of the particles', so it lies within theirs."""
    points = np.random.default_rng(1).uniform(0.5, 9.5, (50, 2))
    f = spam_result.on_grid(points)
    assert set(f) == {"velocity_x", "velocity_y", "temperature"} and f["temperature"].shape == (50,)
    T = (spam_result.model.gamma - 1.0) * spam_result.state[:, 4]
    assert np.all((f["temperature"] >= T.min() - 1e-12) & (f["temperature"] <= T.max() + 1e-12))
    v = spam_result.state[:, 2]
    assert np.all((f["velocity_x"] >= v.min()) & (f["velocity_x"] <= v.max()))
    assert np.std(f["velocity_x"]) < np.std(v)  # smoothed


def test_the_grid_samples_its_nodes_exactly_and_bilinearly_between():
    scene = load_scene("book-5.10-grid-rigid", {"resolution.nx": 20, "resolution.ny": 10, "time.t_end": 2.0})
    result = fd.run(scene, progress=False)
    model = result.model
    gx, gy = model.grid.node_coordinates()
    _, vx, vy, e, _ = model.split(result.state)
    at_nodes = result.on_grid(np.column_stack([gx.ravel(), gy.ravel()]))
    assert np.array_equal(at_nodes["temperature"].reshape(gx.shape), e)
    assert np.array_equal(at_nodes["velocity_x"].reshape(gx.shape), vx)
    half = result.on_grid(np.array([[0.5 * (gx[3, 4] + gx[3, 5]), gy[3, 4]]]))["velocity_y"][0]
    assert half == pytest.approx(0.5 * (vy[3, 4] + vy[3, 5]), rel=1e-12)


def test_a_result_without_a_sampler_says_so():
    from spam.core.result import Result

    with pytest.raises(ValueError, match="no field sampler"):
        Result("fd1d").on_grid(np.zeros((1, 2)))
