"""Bad scenes fail before any computation, naming the key, the value and what is allowed."""

import pytest

from comparisons.solvers import load_scene
from spam.core.scene import SceneError
from tests.conftest import SCENES
from tests.spam.scenes import fluid


def _fails(d, *needles, overrides=()):
    with pytest.raises(SceneError) as err:
        load_scene(d, overrides)
    for needle in needles:
        assert needle in str(err.value), str(err.value)


def test_unknown_key():
    d = fluid()
    d["resolution"]["hh"] = 3.0
    _fails(d, "resolution.hh", "allowed here", "h")


def test_unknown_effect():
    _fails(fluid(effects={"pressure": {}, "magnetism": {}}), "effects.magnetism", "heat_conduction")


def test_wrong_type():
    d = fluid()
    d["resolution"]["h"] = "three"
    _fails(d, "resolution.h", "'three'", "a number")


@pytest.mark.parametrize("key,value", [("resolution.h", -1.0), ("resolution.h", 0.0), ("time.dt", 0.0),
                                       ("time.dt", -0.1), ("material.mass", 0.0), ("initial.N", -5)])
def test_non_positive_values(key, value):
    d = fluid()
    if key == "initial.N":
        d["initial"]["lattice"] = "random"
    _fails(d, key, repr(value), "> 0" if key != "initial.N" else ">= 0", overrides=[f"{key}={value}"])


def test_random_needs_a_positive_count():
    d = fluid()
    d["initial"]["lattice"] = "random"
    _fails(d, "initial.N", "positive")


def test_h_larger_than_half_a_periodic_box():
    _fails(fluid(n=10, h=6.0), "resolution.h", "6.0", "half the periodic box", "5.0")


def test_particles_outside_the_domain():
    d = fluid(n=10, boundaries={"x": "mirror", "y": "periodic"})
    d["initial"]["origin"] = [-0.5, 0.5]
    _fails(d, "particle 0", "outside the domain", "initial.counts")


def test_effect_needs_a_field_the_scene_does_not_provide():
    _fails(fluid(eos="polytropic", effects={"pressure": {}, "heat_conduction": {"D_T": 0.1}}),
           "heat_conduction", "temperature", "polytropic")


def test_bad_choice_lists_the_allowed_values():
    _fails(fluid(), "resolution.kernel", "'gauss'", "lucy", overrides=["resolution.kernel=gauss"])


def test_override_goes_through_the_same_validation():
    s = load_scene(fluid(), overrides=["resolution.h=2.5"])
    assert s.resolution.h == 2.5


def test_override_removes_or_adds_an_effect_table():
    """'effects.NAME=false' switches a listed effect off; 'effects.NAME={}' lists one with its defaults."""
    s = load_scene(fluid(), overrides=["effects.pressure=false", "effects.xsph={}"])
    assert "pressure" not in s.effects and "xsph" in s.effects


def test_every_shipped_scene_is_valid():
    for path in sorted(SCENES.glob("*.toml")):
        load_scene(path)
