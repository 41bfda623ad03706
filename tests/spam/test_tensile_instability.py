"""Book 8.3, Fig. 8.3: a triangular lattice of the P = rho^3 - rho^2 fluid under 1 % biaxial tension, one particle
seeded with x_dot = 1.6e-5 (2^4 / 10^6). Without a remedy the kinetic energy grows exponentially after about one
Einstein period (SPEC B.22.3: rate 0.13-0.15); the remedies change that, each in its own way."""

import pytest

from spam import stability


@pytest.fixture(scope="module")
def runs():
    return {name: stability.run(name) for name in stability.REMEDIES}


def test_kinetic_energy_grows_exponentially_without_a_remedy(runs):
    r = runs["none"]
    assert 0.11 < r["growth_rate"] < 0.16
    assert r["growth"] > 1e7  # from 1e-10 to the clumped state
    early = r["kinetic_energy"][r["time"] <= 25.0]
    assert early.max() < 3.0 * r["kinetic_energy"][0]  # the induction time: flat for about one Einstein period


def test_artificial_stress_keeps_the_lattice(runs):
    """Monaghan's artificial stress (2000, beyond the book) removes the instability: KE never exceeds its start."""
    assert runs["artificial_stress"]["growth"] <= 1.0 + 1e-9
    assert abs(runs["artificial_stress"]["growth_rate"]) < 0.005


@pytest.mark.parametrize("remedy, slowest, fastest", [("artificial_viscosity", 0.01, 0.04), ("xsph", 0.003, 0.02)])
def test_viscosity_and_averaged_velocities_slow_the_growth(runs, remedy, slowest, fastest):
    """The book's remedies (ii) and (iii) do not remove the instability here; they slow it 4-15 fold, so the
    energy stays below 10x its start for the whole run."""
    r = runs[remedy]
    assert slowest < r["growth_rate"] < fastest
    assert r["final_growth"] < 10.0


def test_core_caps_the_clumps_but_not_the_growth(runs):
    """The core potential (100 (1 - r^2/0.8^2)^4, as in book 9.5) acts only once particles close in: the linear
    growth is that of the bare lattice, but the clumped state holds less kinetic energy."""
    core, none = runs["core"], runs["none"]
    assert core["growth_rate"] == pytest.approx(none["growth_rate"], rel=0.05)
    assert core["kinetic_energy"].max() < 0.5 * none["kinetic_energy"].max()
