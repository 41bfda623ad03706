"""Bad scene values are refused before any computation, naming key, value and what is allowed."""

from pathlib import Path

import pytest

from comparisons.solvers import load_scene
from spam.core.scene import SceneError

SCENE = Path(__file__).resolve().parents[3] / "data" / "scenes" / "book-2.12-rayleigh-benard-periodic.toml"


@pytest.mark.parametrize("override, words", [
    ("effects.viscosity={nu = 0.4, eta = 0.4}", ["effects.viscosity", "exactly one of 'nu', 'eta'"]),
    ("effects.heat_conduction={}", ["effects.heat_conduction", "exactly one of 'D_T', 'kappa'"]),
    ("resolution.nx=50", ["resolution.nx", "square zones"]),
    ("time.dt='fast'", ["time.dt", "'auto' or a number"]),
    ("boundaries.sides.type='open'", ["boundaries.sides.type", "'periodic'"]),
    ("boundaries.top.temperature=-1.0", ["boundaries.top.temperature", "> 0"]),
    ("initial.velocity='six_roll'", ["initial.velocity", "'two_roll'"]),
])
def test_bad_values_name_key_and_allowed(override, words):
    with pytest.raises(SceneError) as err:
        load_scene(SCENE, [override])
    for w in words:
        assert w in str(err.value)


def test_a_grid_too_big_for_the_machine_is_refused():
    with pytest.raises(SceneError, match="200000 x 100000 zones.*available memory"):
        load_scene(SCENE, ["resolution.nx=200000", "resolution.ny=100000"])
