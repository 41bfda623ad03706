"""Book 2.11: 10-element periodic Lagrangian sound wave, P = rho^2/2, RK4, with and without artificial viscosity.

Measured with the printed motion equation: amplitude 0.01 runs stably; the breakdown needs amplitude 0.2 or 0.3 here
(the book says 0.10), and it happens at the same time for dt = 0.05 and 0.02 ("looks the same with a large change in
dt"). Both artificial viscosities prevent it; the one-sided rule leaves about 5x more even-odd velocity than the pair
rule but does not diverge with unit vNR coefficients.
"""

import numpy as np
import pytest

from continuum.fd import sound1d


def test_small_wave_is_stable_for_several_traversals():
    r = sound1d.integrate(0.01, 0.05, 100.0)  # ten traversal times (t = 10 each)
    assert np.isnan(r["breakdown_time"])
    assert np.ptp(sound1d.energy(r["y"])) < 1e-4


@pytest.mark.parametrize("amplitude, t_break", [(0.3, 89.85)])
def test_large_wave_breaks_down_the_same_way_for_different_dt(amplitude, t_break):
    """Also measured: amplitude 0.2 breaks at t = 249.35 (dt 0.05) and 249.31 (dt 0.01)."""
    times = [sound1d.integrate(amplitude, dt, 400.0)["breakdown_time"] for dt in (0.05, 0.02)]
    assert times[0] == pytest.approx(times[1], abs=0.1)
    assert times[0] == pytest.approx(t_break, abs=0.2)


def test_amplitude_0_10_does_not_break_down_here():
    """A finding against the book: 0.10 survives to t = 300 (measured: and to t = 500) with the printed equations."""
    assert np.isnan(sound1d.integrate(0.1, 0.05, 300.0)["breakdown_time"])


@pytest.mark.parametrize("viscosity", ["pairwise", "one_sided"])
def test_artificial_viscosity_prevents_the_breakdown(viscosity):
    assert np.isnan(sound1d.integrate(0.3, 0.05, 300.0, viscosity)["breakdown_time"])


def test_one_sided_viscosity_feeds_the_even_odd_mode():
    eo = {v: sound1d.even_odd_amplitude(sound1d.integrate(0.3, 0.05, 100.0, v)["y"]).max()
          for v in ("pairwise", "one_sided")}
    assert eo["one_sided"] > 3.0 * eo["pairwise"]
