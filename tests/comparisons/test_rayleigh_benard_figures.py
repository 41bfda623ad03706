"""Book Fig. 5.12 at its full size, with the book's particle scheme and with the convection remedies [book 5.10]:
the README's numbers for it (section "Figure 5.12"), run by `make test-slow`."""

import math

import pytest

from comparisons.figures import make


@pytest.mark.slow
def test_figure_5_12_with_the_remedies_stays_with_the_grid(tmp_path):
    """N = 5000, h/dx = 3, both mirrors from the initial rolls to t = 5000 with recommended+shifting: both reach
    the end and their KE is within 3 % of the grid's (README: +1.0 % dynamic, +2.7 % static)."""
    entries = {e["name"]: e for e in make("fig5.12-remedies", tmp_path / "fig5.12-remedies", quick=False)}
    assert not any("stopped" in name for name in entries)
    for walls in ("static", "dynamic"):
        ours = entries[f"{walls} mirror with recommended+shifting: KE error against the grid, N = 5000"]["ours"]
        assert math.isfinite(ours) and ours < 0.03
    assert (tmp_path / "fig5.12-remedies" / "fig5.12-kinetic-energy-remedies.png").is_file()
