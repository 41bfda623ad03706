"""The stationary-shock boundaries of book 7.9 (spam/effects/inflow_outflow.py): the held zones keep their
velocities, and a particle that leaves through the exit takes the next site of the lattice waiting upstream."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.core.scene.schema import SceneError

SCENE = "book-7.9-lucy-shockwave"
#: a box 6 wide, the entrance at 0, the exit at 30, no start-up piston: the outflow zone 27 < x < 30 from t = 0
TINY = {"domain.lower": [-10.0, 0.0], "domain.upper": [30.0, 6.0], "initial.counts": [40, 6],
        "initial.origin": [-9.5, 0.5], "effects.inflow_outflow.piston_start": 1.0e30, "time.t_end": 8.0}


@pytest.fixture(scope="module")
def run():
    scene = load_scene(SCENE, TINY)
    return scene, solver.run(scene, progress=False)


def test_the_zones_hold_their_velocities_and_the_particles_are_conserved(run):
    scene, r = run
    p, h = scene.effects.inflow_outflow, scene.resolution.h
    x, v = r.state[:, :2], r.state[:, 2:4]
    assert x.shape[0] == 40 * 6
    inflow = x[:, 0] < p.entrance + h
    outflow = x[:, 0] > scene.domain.upper[0] - h
    assert inflow.sum() > 6 * 10 and outflow.sum() > 0
    assert np.array_equal(v[inflow], np.tile([p.u_s, 0.0], (inflow.sum(), 1)))
    assert np.array_equal(v[outflow], np.tile([p.u_s - p.u_p, 0.0], (outflow.sum(), 1)))
    assert (x[:, 0] < scene.domain.upper[0]).all()


def test_leaving_particles_refill_the_reservoir_on_its_lattice(run):
    """Without refills the reservoir's last column would have moved from -9.5 to -9.5 + u_s t; the refilled
    columns stand on the moving lattice's sites (within the offsets) and fill the rows one by one."""
    scene, r = run
    p, t = scene.effects.inflow_outflow, r.series["time"][-1]
    x = r.state[:, :2]
    reservoir = x[x[:, 0] < p.entrance]
    assert reservoir[:, 0].min() < -9.5 + p.u_s * t - 2.0
    phase = -9.5 + p.u_s * t
    a = scene.initial.displacement
    off_site = np.abs((reservoir[:, 0] - phase) - np.round(reservoir[:, 0] - phase))
    assert off_site.max() <= a + 1e-9
    rows = np.floor(reservoir[:, 1]).astype(int)
    columns = np.round(reservoir[:, 0] - phase).astype(int)
    full = columns > columns.min()
    assert all(sorted(rows[full & (columns == c)]) == list(range(6)) for c in set(columns[full]))


def test_the_scene_checks():
    with pytest.raises(SceneError, match="u_p"):
        load_scene(SCENE, {**TINY, "effects.inflow_outflow.u_p": 2.0})
    with pytest.raises(SceneError, match="entrance"):
        load_scene(SCENE, {**TINY, "effects.inflow_outflow.entrance": -9.0})
    with pytest.raises(SceneError, match="rows"):
        load_scene(SCENE, {**TINY, "domain.upper": [30.0, 6.5]})
