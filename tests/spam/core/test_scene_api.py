"""The typed scene API: a scene from a path, a name in data/scenes/ or a dict; `replace` returns a new validated
scene and leaves the old one as it was."""

import pytest

from comparisons.solvers import load_scene
from continuum.fd import oned
from spam.core.paths import SCENES
from spam.core.scene import SceneError, load_scene as core_load_scene
from tests.spam.scenes import fluid

NAME = "book-5.9-periodic-shear-flow"


def test_a_name_a_path_and_a_dict_give_the_same_scene():
    by_name, by_path = load_scene(NAME), load_scene(SCENES / f"{NAME}.toml")
    by_dict = load_scene(by_path.raw)
    assert by_name.values.raw() == by_path.values.raw() == by_dict.values.raw()
    assert by_name.path == by_path.path and by_dict.path == "<dict>"


def test_an_unknown_name_is_refused():
    with pytest.raises(SceneError, match="no-such-scene"):
        load_scene("no-such-scene")


def test_replace_takes_a_mapping_or_keywords_and_keeps_the_original():
    scene = load_scene(fluid())
    a = scene.replace({"time.dt": 0.01, "resolution.h": 2})
    b = scene.replace(**{"time.dt": 0.01, "resolution.h": 2})
    assert a.time.dt == b.time.dt == 0.01 and a.resolution.h == 2.0 and isinstance(a.resolution.h, float)
    assert scene.time.dt == 0.02 and scene.resolution.h == 3.0
    assert a.overrides == ("time.dt=0.01", "resolution.h=2")


def test_replace_validates_and_switches_effects():
    scene = load_scene(fluid())
    with pytest.raises(SceneError, match="time.dt"):
        scene.replace({"time.dt": -1.0})
    switched = scene.replace({"effects.pressure": False, "effects.xsph": {}})
    assert "pressure" not in switched.effects and "xsph" in switched.effects


def test_the_core_loader_takes_the_solver_it_is_handed():
    scene = core_load_scene("book-2.10-heat-1d", ["time.dt=0.5"], solver=oned)
    assert scene.solver == "fd1d" and scene.time.dt == 0.5 and scene.replace({"time.dt": 0.4}).time.dt == 0.4
    with pytest.raises(SceneError, match="scene.solver"):
        core_load_scene(NAME, solver=oned)
