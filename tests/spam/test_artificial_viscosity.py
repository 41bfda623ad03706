"""von Neumann-Richtmyer artificial viscosity [book 2.6, 3.13]: it conserves energy, acts only in
compression, and makes the colliding-stream dynamics irreversible (kinetic energy turns into heat that stays).

Two 1D ideal-gas streams collide at relative speed 2 (sound speed 1.7). Without artificial viscosity SPAM
is time-reversible: running forward, reversing every velocity and running back returns the initial state to
the integration error (1e-6 here: RK4 is not exactly reversible). With either form of the viscosity the
collision heats the gas irreversibly: 38 % (per-particle form) and 23 % (pair form) of the kinetic energy
stay as heat after the round trip; the tests ask for more than 15 %.
"""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.integrators import rk4


def _streams(effects):
    n = 120
    return load_scene({
        "scene": {"name": "colliding-streams", "solver": "spam"},
        "domain": {"dimension": 1, "lower": [0.0], "upper": [float(n)]},
        "boundaries": {"x": "periodic"},
        "material": {"eos": "ideal_gas"},
        "initial": {"lattice": "square", "counts": [n], "spacing": 1.0, "e": 0.5},
        "resolution": {"kernel": "lucy", "h": 3.0},
        "time": {"dt": 0.02, "steps": 1},
        "effects": effects,
    })


def _collide_and_return(effects, steps=600, dt=0.02):
    y0, model, rates = solver.initial_state(_streams(effects))
    y0[:, 1] = np.where(y0[:, 0] < 60.0, 1.0, -1.0)  # two streams meeting at x = 60 (and at the periodic seam)
    fields0 = rates.evaluate(y0, 0.0)
    y = y0.copy()
    for k in range(steps):
        y = rk4(rates, y, k * dt, dt)
    y[:, 1] *= -1.0
    for k in range(steps):
        y = rk4(rates, y, k * dt, dt)
    y[:, 1] *= -1.0
    return y0, y, fields0, rates


def test_without_artificial_viscosity_the_collision_is_reversible():
    y0, y, _, _ = _collide_and_return({"pressure": {}})
    assert np.abs(y - y0).max() < 1e-4


@pytest.mark.parametrize("form", ["particle", "pair"])
def test_artificial_viscosity_heats_irreversibly_and_conserves_energy(form):
    effects = {"pressure": {}, "artificial_viscosity": {"form": form}}
    y0, y, f0, rates = _collide_and_return(effects)
    f1 = rates.evaluate(y, 0.0)
    energy = lambda y, f: 0.5 * (y[:, 1] ** 2).sum() + f["e"].sum()
    assert energy(y, f1) == pytest.approx(energy(y0, f0), rel=1e-6)
    assert np.abs(y - y0).max() > 0.1
    assert (y[:, 1] ** 2).sum() < 0.85 * (y0[:, 1] ** 2).sum()
    assert f1["e"].mean() > f0["e"].mean() + 0.075  # the 15 % of the kinetic energy 1/2 per particle


def test_artificial_viscosity_is_inactive_in_expansion():
    """Streams moving apart: both forms leave the rates exactly as without viscosity at the start."""
    base = solver.initial_state(_streams({"pressure": {}}))
    y = base[0]
    y[:, 1] = np.where(np.abs(y[:, 0] - 60.0) < 30.0, (y[:, 0] - 60.0) / 30.0, 0.0)  # div v = 1/30 in the middle
    ref = base[2](y, 0.0)
    for form in ("particle", "pair"):
        rates = solver.initial_state(_streams({"pressure": {}, "artificial_viscosity": {"form": form}}))[2]
        diverging = np.abs(y[:, 0] - 60.0) < 25.0  # well inside the expanding region
        assert np.allclose(rates(y, 0.0)[diverging], ref[diverging], rtol=0, atol=1e-15)
