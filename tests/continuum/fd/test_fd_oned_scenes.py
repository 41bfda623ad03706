"""The 1D scenes of book 2.10 and 2.11 run through the fd1d solver module (validated like any scene)."""

import pytest

from continuum.fd import oned
from spam.core.scene import SceneError, load_scene


def _scene(name, *overrides):
    """A 1D scene validated by the fd1d solver module."""
    return load_scene(name, overrides, solver=oned)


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
