"""FiPy cross-checks of the FD solver (continuum/fv): steady temperature on the FD flow, and a decaying heat mode."""

from pathlib import Path

import numpy as np
import pytest

from continuum.fd import solver
from continuum.fv import heat2d
from continuum.fv.steady_temperature import compare
from comparisons.solvers import load_scene

SCENE = Path(__file__).resolve().parents[3] / "data" / "scenes" / "book-2.12-rayleigh-benard-periodic.toml"
D = 0.4


def test_fipy_steady_temperature_on_the_fd_flow_agrees_at_second_order():
    """Measured L2 differences 7.0e-3, 1.75e-3, 4.4e-4 on 20x10, 40x20, 80x40 (order 2.0)."""
    diffs = []
    for nx in (20, 40, 80):
        scene = load_scene(SCENE, [f"resolution.nx={nx}", f"resolution.ny={nx // 2}", "time.safety=1.0"])
        r = solver.run(scene, progress=False)
        assert r.final["kinetic_energy"] > 10.0  # a convecting two-roll state, not the rest state
        diffs.append(compare(r.model, r.state, 1.5, 0.5))
    for norm in ("l2", "max"):
        d = np.array([x[norm] for x in diffs])
        assert np.all(np.abs(np.log2(d[:-1] / d[1:]) - 2.0) < 0.15), (norm, d)
    assert diffs[-1]["l2"] < 1e-3 * diffs[-1]["temperature_range"]


@pytest.mark.parametrize("ny", [10, 20, 40])
def test_fd_conduction_operator_decays_at_its_discrete_rate(ny):
    assert heat2d.fd_rate(D, 2 * ny, ny) == pytest.approx(heat2d.fd_discrete_rate(D, 2 * ny, ny), rel=1e-7)


@pytest.mark.parametrize("method", [heat2d.fd_rate, heat2d.fipy_rate])
def test_heat_mode_decay_converges_to_the_analytic_rate_at_second_order(method):
    exact = heat2d.analytic_rate(D)
    errors = np.array([abs(method(D, 2 * ny, ny) / exact - 1.0) for ny in (10, 20, 40)])
    assert np.all(np.abs(np.log2(errors[:-1] / errors[1:]) - 2.0) < 0.05), errors
    assert errors[-1] < 3e-3
