"""The removable plane walls of book 7.7 (spam/effects/walls.py): they hold a column under gravity with the total
energy (walls' potential included) conserved and the momentum balanced by gravity and the walls' impulse; the
released walls stop acting at their time; the scene checks name the key, the value and what is allowed."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.core.scene.schema import SceneError
from tests.conftest import interrupted_and_resumed

SCENE = "book-7.7-falling-water"
#: a 6 x 6 block at unit density between walls at -+3 on the floor, g = 0.1, undamped, walls released at t = 10
TINY = {"domain.lower": [-12.0, 0.0], "domain.upper": [12.0, 12.0], "initial.counts": [6, 6],
        "initial.origin": [-2.5, 0.5], "effects.gravity.g": [0.0, -0.1], "effects.damping": False,
        "effects.walls.x_lower": -3.0, "effects.walls.x_upper": 3.0, "effects.walls.release": 10.0,
        "time.dt": 0.0625, "time.t_end": 20.0, "output.every": 16}


@pytest.fixture(scope="module")
def run():
    scene = load_scene(SCENE, TINY)
    return scene, solver.run(scene, progress=False)


def test_the_walls_conserve_energy_and_balance_momentum(run):
    """Before and after the release: E = K + internal + gravitational + core + surface + walls is constant to the
    RK4 truncation error (this violently settling block: 2.5e-3 of E at dt = 0.125, 8.6e-5 at dt = 0.0625, a
    factor 29 ~ 2^5, so no leak), and p(t) - p(0) = M g t + wall impulse to round-off (the impulse takes the RK4
    stage weights)."""
    scene, r = run
    s = {k: np.asarray(v) for k, v in r.series.items()}
    M, g = s["mass"][0], scene.effects.gravity.g[1]
    before, after = s["time"] < 10.0 - 1e-9, s["time"] >= 10.0 - 1e-9
    for part in (before, after):
        E = s["total_energy"][part]
        assert np.abs(E - E[0]).max() < 2e-4 * np.abs(E).max()
    assert s["wall_energy"][0] > 0.0  # the block's edge particles sit within sigma of the walls
    scale = abs(M * g * s["time"][-1])
    assert np.abs(s["momentum_y"] - M * g * s["time"] - s["wall_impulse_y"]).max() < 1e-12 * scale
    assert np.abs(s["momentum_x"] - s["wall_impulse_x"]).max() < 1e-12 * scale
    assert s["wall_impulse_y"][-1] > 0.0  # the floor holds the block up


def test_released_walls_stop_acting(run):
    """After t = 10 only the floor acts: no sideways impulse, and the block spreads beyond the old walls."""
    _, r = run
    s = {k: np.asarray(v) for k, v in r.series.items()}
    after = s["time"] >= 10.0 - 1e-9
    assert np.ptp(s["wall_impulse_x"][after]) == 0.0
    assert s["released_wall_energy"][-1] > 0.0
    x = r.state[:, :2]
    assert np.abs(x[:, 0]).max() > 4.0 and x[:, 1].min() > -1.0


def test_the_scene_checks():
    unwalled = {k: v for k, v in TINY.items() if not k.startswith("effects.walls")}
    with pytest.raises(SceneError, match="no wall set; give at least one of x_lower, x_upper, y_lower, y_upper"):
        load_scene(SCENE, {**unwalled, "effects.walls": {"released": []}})
    with pytest.raises(SceneError, match=r"effects.walls.x_lower.*boundaries.x = 'open' \(got 'periodic'\)"):
        load_scene(SCENE, {**TINY, "boundaries.x": "periodic"})
    with pytest.raises(SceneError, match=r"'effects.walls.released' = \['y_upper'\]: 'y_upper' is not a wall.*"
                                         r"allowed: x_lower, x_upper, y_lower"):
        load_scene(SCENE, {**TINY, "effects.walls.released": ["y_upper"]})
    with pytest.raises(SceneError, match=r"'effects.walls.x_upper' = -4.0: must exceed x_lower = -3.0"):
        load_scene(SCENE, {**TINY, "effects.walls.x_upper": -4.0})
    with pytest.raises(SceneError, match=r"'time.integrator' = 'leapfrog'.*allowed: 'rk4'"):
        load_scene(SCENE, {**TINY, "time.integrator": "leapfrog"})
    with pytest.raises(SceneError, match=r"'effects.damping.stop' = 1.0: must exceed effects.damping.start = 2.0"):
        load_scene(SCENE, {**TINY, "effects.damping": {"tau": 1.0, "start": 2.0, "stop": 1.0}})


def test_a_run_stopped_after_the_release_resumes_with_the_walls_account(tmp_path, monkeypatch):
    """The walls' running impulse and released energy are in the checkpoint: a run interrupted after the release
    and resumed keeps p(t) - p(0) = M g t + wall impulse to round-off and the released walls' energy, as the
    uninterrupted run has them (without them a resumed run restarted its account at zero)."""
    scene = load_scene(SCENE, TINY)
    whole = solver.run(scene, progress=False)
    resumed = interrupted_and_resumed(scene, tmp_path, monkeypatch, at_call=200)  # t = 12.5, after the release
    assert resumed.provenance["resumed"]["step"] == 199
    s = {k: np.asarray(v) for k, v in resumed.series.items()}
    M, g = s["mass"][0], scene.effects.gravity.g[1]
    scale = abs(M * g * s["time"][-1])
    assert np.abs(s["momentum_y"] - M * g * s["time"] - s["wall_impulse_y"]).max() < 1e-12 * scale
    assert s["released_wall_energy"][-1] == pytest.approx(whole.series["released_wall_energy"][-1], rel=1e-12)
    assert s["released_wall_energy"][-1] > 0.0
