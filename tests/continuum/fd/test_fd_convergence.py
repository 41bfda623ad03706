"""Grid convergence of the steady periodic two-roll state (book 2.12, SPEC B.6.10): observed order and limit."""

import json
from pathlib import Path

import pytest

from continuum.fd.convergence import richardson, sweep

DATA = Path(__file__).resolve().parents[3] / "data"
SCENE = DATA / "scenes" / "book-2.12-rayleigh-benard-periodic.toml"
OURS = json.loads((DATA / "reference" / "book-2.12-fd-converged.json").read_text())["cases"]


def test_kinetic_energy_converges_at_second_order_on_coarse_grids():
    """CI variant: 20 x 10, 40 x 20, 80 x 40. Measured order 2.05; the limit, 15.3230, agrees with the 40-320 sweep's
    15.3196 to 0.0034."""
    rows = sweep(SCENE, ((20, 10), (40, 20), (80, 40)), changes={"time.safety": 1.0})
    fit = richardson([r["dx"] for r in rows], [r["kinetic_energy"] for r in rows])
    assert fit["order"] == pytest.approx(2.0, abs=0.15)
    fine = OURS["periodic"]["kinetic_energy"]
    assert fit["extrapolated"] == pytest.approx(fine["extrapolated"], abs=0.005)  # measured 0.0034


@pytest.mark.slow
def test_kinetic_energy_converges_at_second_order_40_to_320():
    rows = sweep(SCENE, ((40, 20), (80, 40), (160, 80), (320, 160)), changes={"time.safety": 1.0})
    fit = richardson([r["dx"] for r in rows], [r["kinetic_energy"] for r in rows])
    assert fit["order"] == pytest.approx(2.0, abs=0.1)
    assert fit["order_coarser_triple"] == pytest.approx(2.0, abs=0.1)
    ref = OURS["periodic"]["kinetic_energy"]
    assert fit["extrapolated"] == pytest.approx(ref["extrapolated"], abs=3 * ref["uncertainty"] + 1e-3)
