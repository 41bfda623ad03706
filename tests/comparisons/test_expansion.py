"""Book 7.8 / 8.4: free expansion of a Lucy-fluid block into its periodic images, in the small CI variant (a
20 x 20 block at density 4 in a periodic square four times its area, h = 3, to t = 4). Plain SPAM conserves
energy and momentum and lets the fronts interpenetrate; Monaghan's averaged velocities keep every particle in its
own half (book 8.4)."""

import pytest

from comparisons.figures import expansion


@pytest.fixture(scope="module")
def runs():
    return {"plain": expansion.run(expansion.SMALL), "xsph": expansion.run({**expansion.SMALL, "effects.xsph": {}})}


def test_plain_spam_fronts_meet_their_images_and_interpenetrate(runs):
    r = runs["plain"]
    assert r["meet_time"] < r["t_end"]
    assert r["interpenetration"] > 0.1
    assert r["energy_error"] < 1e-6 and r["momentum_error"] < 1e-12


def test_averaged_velocities_stop_the_interpenetration(runs):
    """Book 8.4: "interpenetration eliminated". XSPH moves particles with <v>, so the energy of v is not its
    conserved energy (measured: 7 % by t = 4); momentum stays exact."""
    r = runs["xsph"]
    assert r["interpenetration"] == 0.0
    assert r["momentum_error"] < 1e-12
    assert 0.01 < r["energy_error"] < 0.2
