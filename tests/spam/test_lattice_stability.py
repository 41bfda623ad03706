"""Book 6.11, Figs. 6.4-6.6: lattices of the Lucy fluid P = rho^2/2 from rest with random displacements of +-0.05.
The 1D chain is stable at h = 2 and 5, the 12 x 12 square lattice at h = 4 and the triangular one at h = 2 are
not; the total energy is conserved to ten digits. The runs are checked against the lattice dynamics of the pair
potential w (spam/lattice_stability.py)."""

import json

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import lattice_stability
from spam.core.paths import REFERENCE

BOOK = json.loads((REFERENCE / "book-6.json").read_text())["lattice_stability_6_11"]
TEN_DIGITS = 10.0 ** -BOOK["energy_digits"]

CHAIN, SQUARE, TRIANGULAR = (f"book-6.11-lattice-{k}" for k in ("chain", "square", "triangular"))


@pytest.fixture(scope="module")
def chains():
    return {h: lattice_stability.run(load_scene(CHAIN, {"resolution.h": h})) for h in (2.0, 5.0)}


def test_scenes_are_the_books():
    for name in (CHAIN, SQUARE, TRIANGULAR):
        scene = load_scene(name)
        assert scene.initial.displacement == BOOK["displacement"] and scene.time.t_end == BOOK["t_end"]
        assert scene.material.eos == "polytropic" and scene.material.B0 == scene.material.rho0 == 1.0


@pytest.mark.parametrize("h", [2.0, 5.0])
def test_chain_is_stable_and_conserves_energy_to_ten_digits(chains, h):
    """Book 6.11, Fig. 6.4: no growth; the kinetic energy never exceeds the excitation E - E_lattice (it would if
    the lattice were not a potential-energy minimum), and no harmonic mode is unstable."""
    r = chains[h]
    assert r["stable"] and 0.5 < r["energy_release"] <= 1.0
    assert r["rms_displacement"] < 0.05
    assert r["energy_drift"] < TEN_DIGITS
    assert lattice_stability.harmonic_analysis(load_scene(CHAIN, {"resolution.h": h}))["unstable_modes"] == 0


def test_chain_vibrates_at_the_lattice_dynamics_frequency(chains):
    """The measured v_rms / u_rms of each run is the harmonic Rayleigh quotient of its initial displacement to 4 %
    (the rest is anharmonic), and the slower chain is the h = 5 one (book 6.11: weaker restoring forces)."""
    for r in chains.values():
        assert r["frequency"] == pytest.approx(r["harmonic_frequency"], rel=0.04)
    assert chains[5.0]["frequency"] < 0.5 * chains[2.0]["frequency"]


@pytest.mark.parametrize("h", [2.0, 3.0, 5.0, 8.0, 11.0])
def test_einstein_frequency_tends_to_the_book_h_to_the_minus_three_halves(h):
    """Book 6.11: omega ~ sqrt(w'') ~ h^(-3/2). On the unit chain the Einstein frequency (rms over the modes) is
    exactly sqrt(15 (h - 1) / h^4) at integer h, i.e. the book's sqrt(-w''(0)) = sqrt(15) h^(-3/2) times
    sqrt(1 - 1/h): the scaling is the large-h limit (omega(2) / omega(5) = 3.125, not 3.95)."""
    omega = lattice_stability.harmonic_analysis(load_scene(CHAIN, {"resolution.h": h}))["einstein_frequency"]
    assert omega == pytest.approx(np.sqrt(15.0 * (h - 1.0) / h ** 4), rel=1e-10)


@pytest.mark.parametrize("name, t_end, modes", [(SQUARE, 60.0, 90), (TRIANGULAR, 40.0, 124)])
def test_square_and_triangular_lattices_are_unstable(name, t_end, modes):
    """Book 6.11, Figs. 6.5, 6.6: the lattice releases its energy (KE exceeds the excitation twice over), the
    particles leave their sites (rms displacement several times the +-0.05 start), energy kept to ten digits."""
    scene = load_scene(name, {"time.t_end": t_end})
    r = lattice_stability.run(scene)
    assert not r["stable"] and r["energy_release"] > 2.0
    assert r["rms_displacement"] > 0.3
    assert r["energy_drift"] < TEN_DIGITS
    assert lattice_stability.harmonic_analysis(scene)["unstable_modes"] == modes


@pytest.mark.parametrize("name, t_end, gamma", [(SQUARE, 150.0, 0.1166), (TRIANGULAR, 60.0, 0.4097)])
def test_growth_rate_is_the_lattice_dynamics_one(name, t_end, gamma):
    """From displacements of +-1e-6 the kinetic energy grows as exp(2 gamma t), gamma the fastest imaginary
    frequency of the dynamical matrix; the fit over the exponential stretch reaches 90-100 % of it (slower modes
    still mix in)."""
    scene = load_scene(name, {"initial.displacement": 1e-6, "time.t_end": t_end})
    analysis = lattice_stability.harmonic_analysis(scene)
    assert analysis["growth_rate"] == pytest.approx(gamma, abs=1e-4)
    assert 0.9 < lattice_stability.run(scene)["growth_rate"] / (2.0 * gamma) <= 1.0
