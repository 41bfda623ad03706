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
from spam.scene import load_scene
from tests.conftest import SCENES

G = 0.02


def _rates_at_rest(kind):
    scene = load_scene(SCENES / f"book-5.10-rayleigh-benard-spam-{kind}.toml", ["initial.velocity_amplitude=0.0"])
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
