"""The 1D scenes of book 2.10 and 2.11 run through the fd1d solver module (validated like any scene)."""

import tomllib
from pathlib import Path

import pytest

from continuum.fd import oned
from spam.core.scene import SceneError, validate
from spam.core.scene.load import Scene, apply_overrides

SCENES = Path(__file__).resolve().parents[3] / "data" / "scenes"


def _scene(name, *overrides):
    """Load through oned.SCHEMA directly (the loader's SOLVERS table does not list fd1d yet)."""
    path = SCENES / f"{name}.toml"
    raw = apply_overrides(tomllib.loads(path.read_text()), overrides)
    scene = Scene("fd1d", validate(raw, oned.SCHEMA), str(path), path.read_text(), tuple(overrides), raw)
    oned.check(scene)
    return scene


def test_heat_scene_stable_at_0_6_unstable_at_0_7():
    assert oned.run(_scene("book-2.10-heat-1d"), progress=False).final["stable"]
    assert not oned.run(_scene("book-2.10-heat-1d", "time.dt=0.7"), progress=False).final["stable"]


def test_sound_scene_stable_small_and_broken_large():
    assert oned.run(_scene("book-2.11-sound-1d"), progress=False).final["stable"]
    big = oned.run(_scene("book-2.11-sound-1d", "initial.amplitude=0.3"), progress=False).final
    assert not big["stable"] and big["breakdown_time"] == pytest.approx(89.85, abs=0.2)
    damped = oned.run(_scene("book-2.11-sound-1d", "initial.amplitude=0.3",
                             "effects.artificial_viscosity={form = 'pairwise'}"), progress=False)
    assert damped.final["stable"]


def test_heat_conduction_with_a_gas_is_refused():
    with pytest.raises(SceneError, match="material.eos"):
        _scene("book-2.10-heat-1d", "material.eos='rho_squared_half'")
