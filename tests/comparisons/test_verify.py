"""The verification flows of the SPAM fluid at coarse resolutions (`spamcv verify --quick`): the book's scheme
against the recommended remedies, with observed orders and tolerances (README, "A SPAM fluid that converges").

These tests also pin the strength of every transport term: a factor 1.05 on the viscosity, the conductivity or
a wall rule's image values moves an error below past its tolerance (the kernel normalisation, which the scaled
coefficients here do not feel, is pinned by the lattice sums of tests/spam/test_lattice_sums.py)."""

import numpy as np
import pytest

from comparisons.verify.flows import FLOWS, linear_modes
from comparisons.verify.sweep import verify


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """One quick sweep, shared: every flow but the cavity with the recommended scheme (dynamic walls), the book's
    scheme and the gradient-form transport under the difference pressure on the periodic flows, and the other
    wall rules on Couette flow."""
    out = tmp_path_factory.mktemp("verify")
    rows = []
    wall_and_periodic = tuple(name for name in FLOWS if name != "cavity")  # the cavity has its own test below
    rows += verify(wall_and_periodic, ("recommended",), ("fixed",), quick=True, walls=("dynamic",), out=out,
                   echo=lambda *_: None, progress=False)["rows"]
    rows += verify(("shear-wave", "heat-mode"), ("book", "difference-pressure"), ("fixed",), quick=True, out=out,
                   echo=lambda *_: None, progress=False)["rows"]
    rows += verify(("couette",), ("recommended",), ("fixed",), quick=True, walls=("static", "fixed"), out=out,
                   echo=lambda *_: None, progress=False)["rows"]
    rows += verify(("shear-wave",), ("recommended",), ("joint",), quick=True, out=out, echo=lambda *_: None,
                   progress=False)["rows"]
    return rows


def _series(rows, flow, remedy="recommended", walls=None, path="fixed"):
    rs = sorted((r for r in rows if r["flow"] == flow and r["remedy"] == remedy and r["path"] == path
                 and (walls is None or r["walls"] == walls)), key=lambda r: r["n"])
    assert len(rs) == 3 and all(r["status"] == "finished" for r in rs), rs
    return np.array([r["n"] for r in rs], float), np.array([r["error"] for r in rs]), rs


def _order(n, err):
    return float(np.polyfit(np.log(n), np.log(np.abs(err)), 1)[0]) * -1.0


def _extrapolated(n, err, p=2.0):
    """The error extrapolated to n -> infinity from the two finest runs, assuming order p."""
    return float((n[-1] ** p * err[-1] - n[-2] ** p * err[-2]) / (n[-1] ** p - n[-2] ** p))


# the recommended scheme: every flow within its tolerance at n = 32 (24, 25 for the wall flows), falling at
# second order; the numbers are the measured errors at the finest quick level with room for round-off
@pytest.mark.parametrize("flow, tolerance", [("shear-wave", 0.01), ("heat-mode", 0.015), ("sound-wave", 0.025),
                                             ("poiseuille", 0.004)])
def test_recommended_scheme_converges_at_second_order(sweep, flow, tolerance):
    n, err, _ = _series(sweep, flow)
    assert abs(err[-1]) < tolerance
    assert np.all(np.diff(np.abs(err)) < 0)
    assert _order(n, err) > 1.5


def test_recommended_couette_flow_is_exact_to_the_noise(sweep):
    """A linear profile is reproduced by the dynamic mirror exactly (its images continue it): what is left is
    the particle noise, below 1e-3 of the shear rate."""
    n, err, rows = _series(sweep, "couette", walls="dynamic")
    assert np.abs(err).max() < 1e-3
    assert max(r["noise"] for r in rows) < 1e-2


@pytest.mark.parametrize("walls", ["static", "fixed"])
def test_static_mirror_and_fixed_particles_converge_at_first_order(sweep, walls):
    """A static mirror (images at the wall velocity) or fixed wall particles put the no-slip point half a spacing
    off: the interior shear rate is low by O(dx/H), 5 % at H = 24, and converges at first order."""
    n, err, _ = _series(sweep, "couette", walls=walls)
    assert np.all(err < 0) and abs(err[-1]) < 0.06
    assert 0.8 < _order(n, err) < 1.2


def test_rest_state_keeps_still_and_carries_the_conducted_heat(sweep):
    """The conducting rest state of book 5.10: the spurious speed (in sqrt(g H)) falls fast with n and the wall heat
    flux is within 1 % of kappa Delta T / H. The Nusselt number the solver records (`nusselt_bottom`, which the
    Rayleigh-Benard rows report) is that same flux over this independent kappa Delta T / H."""
    n, err, rows = _series(sweep, "rest-state", walls="dynamic")
    speed = np.array([r["spurious_speed"] for r in rows])
    assert np.abs(err).max() < 0.01
    assert all(abs(r["nusselt"] - 1.0 - r["error"]) < 1e-12 for r in rows)
    assert speed[-1] < 1e-3 and _order(n, speed) > 2.0


def test_book_scheme_does_not_converge_on_the_shear_wave(sweep):
    """The finding behind the main comparison: with the book's symmetric pressure the shear wave decays too fast,
    and the more so the finer the lattice (particle noise of fixed size per particle)."""
    n, err, _ = _series(sweep, "shear-wave", remedy="book")
    assert err[0] > 0.3 and np.all(np.diff(err) > 0)


def test_remedy_removes_the_particle_noise(sweep):
    """The same short periodic run with the pressure on: the book's scheme leaves particle-scale velocity noise of
    tens of percent of the flow speed, the recommended one below one percent."""
    _, _, book = _series(sweep, "shear-wave", remedy="book")
    _, _, recommended = _series(sweep, "shear-wave")
    assert book[-1]["noise"] > 0.1
    assert recommended[-1]["noise"] < 0.01
    assert book[-1]["noise"] > 30 * recommended[-1]["noise"]


def test_joint_limit_converges_too(sweep):
    n, err, rows = _series(sweep, "shear-wave", path="joint")
    assert rows[-1]["h_dx"] > rows[0]["h_dx"]
    assert abs(err[-1]) < 0.02 and np.all(np.diff(np.abs(err)) < 0)


@pytest.mark.parametrize("flow, tolerance", [("shear-wave", 0.005), ("heat-mode", 0.015)])
def test_gradient_form_transport_extrapolates_to_the_exact_rate(sweep, flow, tolerance):
    """The book's two-pass viscosity and conduction [book 3.12, 5.8], under the difference pressure, converge at
    second order to the exact decay rates nu k^2 and the entropy root: extrapolated, within 0.5 % and 1.5 %. This
    is what pins eta and kappa of the book's forms (a factor 1.05 moves the limit by 5 %)."""
    n, err, _ = _series(sweep, flow, remedy="difference-pressure")
    assert _order(n, err) > 1.5
    assert abs(_extrapolated(n, err)) < tolerance


def test_linear_modes_are_the_textbook_limits():
    """Without dissipation the roots are 0 (entropy) and i k c with c^2 = gamma T0; with it the sound damps at
    Gamma = k^2 [nu + (gamma - 1) D_T / gamma] / 2 to first order, and the entropy mode at D_T k^2 / gamma."""
    k, T0, gamma = 0.2, 1.3, 2.0
    s, _ = linear_modes(k, 1.0, T0, gamma, 0.0, 0.0)
    assert abs(s[0]) < 1e-12 and s[1].imag == pytest.approx(k * np.sqrt(gamma * T0), rel=1e-12)
    nu, D_T = 1e-4, 2e-4
    s, _ = linear_modes(k, 1.0, T0, gamma, nu, D_T)
    assert -s[1].real == pytest.approx(0.5 * k * k * (nu + (gamma - 1.0) * D_T / gamma), rel=1e-2)
    assert -s[0].real == pytest.approx(D_T * k * k / gamma, rel=1e-2)


def test_cavity_vortex_sits_where_ghia_puts_it():
    """The lid-driven cavity at Re = 100 (data/scenes/verify-cavity.toml) with the particle shifting on the
    corrected pressure at n = 16 (h = 3/16 of the cavity), measured on 8 states over its last 5 L/U: the
    centreline velocities within 2.5 % of the lid speed of Ghia, Ghia & Shin's (1982), the primary vortex within
    0.02 L of their centre and its stream function within 20 % (the average over h smooths the floor's boundary
    layer that psi integrates). Measured 1.86 %, 0.0010 L, -16.2 %; with the clumping power by `pow` instead of
    multiplication, a difference of round-off only, 1.82 %, 0.011 L, -12.2 %: the bound was 15 % until that
    spread was measured."""
    from comparisons.verify.sweep import run_case

    row = run_case(FLOWS["cavity"], 16, 3.0, "recommended+gradient-correction+shifting", "dynamic")
    assert row["status"] == "finished"
    assert row["error"] < 0.025 and max(row["u_error"], row["v_error"]) < 0.03
    assert row["centre_offset"] < 0.02 and row["centre_spread"] < 0.02
    assert abs(row["stream_function_error"]) < 0.20


def test_shifting_resamples_an_integrated_density():
    """The heat mode (an isobaric density mode) under the shifting: a summed density moves with the shifted
    particles and the mode decays 17 % too slowly at n = 24; an integrated density with the shift's dv . grad rho
    correction stays in place, so its error is the continuity density's own without any shifting (both +2.5 %)."""
    from comparisons.verify.sweep import run_case

    def error(remedy):
        return run_case(FLOWS["heat-mode"], 24, 3.0, remedy, None)["error"]

    carried, resampled, unshifted = (error(r) for r in ("recommended+shifting", "recommended+shifting+continuity",
                                                         "recommended+continuity"))
    assert carried < -0.1
    assert abs(resampled - unshifted) < 1e-3 and abs(resampled) < 0.03
