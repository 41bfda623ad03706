"""Book 2.10: 10 periodic nodes, T = sin(2 pi x/10), RK4; stability limit and decay-time error scale as dx^2."""

import json
from pathlib import Path

import numpy as np
import pytest

from continuum.fd import heat1d

REF = json.loads((Path(__file__).resolve().parents[3] / "data" / "reference" / "book-2.12.json").read_text())["heat_1d"]
RK4_LIMIT = REF["rk4_real_axis_limit"]["value"]


def test_book_timesteps_stable_and_unstable():
    assert heat1d.is_stable(10, "between", REF["dt_stable"]["value"])
    assert not heat1d.is_stable(10, "between", REF["dt_unstable"]["value"])


def test_critical_dt_scales_as_dx_squared():
    """dt_c / dx^2 is the same at three spacings and equals the RK4 limit over the largest eigenvalue 4 D/dx^2."""
    ratios = np.array([heat1d.critical_dt(n) / (heat1d.LENGTH / n) ** 2 for n in (10, 20, 40)])
    assert np.ptp(ratios) < 1e-3 * ratios.mean()
    assert ratios.mean() == pytest.approx(RK4_LIMIT / 4.0, rel=2e-3)


def test_decay_time_error_scales_as_dx_squared_and_at_nodes_is_four_times_worse():
    tau = heat1d.continuum_decay_time()
    between = np.array([heat1d.decay_time(n) - tau for n in (10, 20, 40)])
    at_nodes = np.array([heat1d.decay_time(n, "at_nodes") - tau for n in (10, 20, 40)])
    assert np.all(np.abs(np.log2(between[:-1] / between[1:]) - 2.0) < 0.05)  # measured 2.021, 2.005
    # the flux-at-nodes stencil is the flux-between stencil on a mesh twice as coarse: 4x the error as dx -> 0
    assert at_nodes[1:] == pytest.approx(between[:-1], rel=1e-6)
    assert np.all(np.diff(np.abs(at_nodes / between - 4.0)) < 0) and abs(at_nodes[-1] / between[-1] - 4.0) < 0.02
    assert heat1d.decay_time(10) == pytest.approx(1.0 / (2.0 * (1.0 - np.cos(2.0 * np.pi / 10))), rel=1e-6)


def test_flux_at_nodes_decouples_even_and_odd_nodes():
    """An alternating (-1)^i part never decays with the flux at the nodes (book 6.12); it does between them."""
    T0 = heat1d.fundamental(10) + 0.01 * (-1.0) ** np.arange(10)
    at_nodes = heat1d.integrate(T0, "at_nodes", 0.1, 1000)[-1]
    between = heat1d.integrate(T0, "between", 0.1, 1000)[-1]
    assert np.ptp(between) < 1e-12
    assert np.ptp(at_nodes) == pytest.approx(0.02, rel=1e-9)
