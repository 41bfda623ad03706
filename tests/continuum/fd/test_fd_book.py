"""Book 2.12 stationary kinetic energies (23 periodic, 9 static sides) beside ours.

Ours is asserted against our own grid-converged value (data/reference/book-2.12-fd-converged.json, made by the slow
320 x 160 sweep); the book's number is recorded beside it. Findings (see continuum/fd/README.md): the book's 9 matches
rigid sides that conduct, not insulated ones; no reading we tried reaches 23 with periodic sides.
"""

import json
from pathlib import Path

import pytest

from continuum.fd import solver
from comparisons.solvers import load_scene

DATA = Path(__file__).resolve().parents[3] / "data"
BOOK = json.loads((DATA / "reference" / "book-2.12.json").read_text())["rayleigh_benard"]
OURS = json.loads((DATA / "reference" / "book-2.12-fd-converged.json").read_text())["cases"]

#: case -> the book key of its kinetic energy
CASES = {"periodic": "kinetic_energy_periodic", "rigid-insulated": "kinetic_energy_static_walls",
         "rigid-conducting": "kinetic_energy_static_walls"}


def _steady(case, nx, ny):
    scene = load_scene(DATA / "scenes" / f"book-2.12-rayleigh-benard-{case}.toml",
                       [f"resolution.nx={nx}", f"resolution.ny={ny}"])
    r = solver.run(scene, progress=False)
    assert r.final["steady"], f"{case} {nx}x{ny} not steady by t = {r.final['time']}"
    return r.final


@pytest.mark.parametrize("case", list(CASES))
def test_steady_kinetic_energy_at_40x20(case, record_property):
    """40 x 20 lies within 1.5x its own measured distance (sweep row) of our extrapolated limit, same side."""
    f = _steady(case, 40, 20)
    ref = OURS[case]["kinetic_energy"]
    coarse = next(r for r in OURS[case]["levels"] if r["nx"] == 40)["kinetic_energy"]
    record_property("book_kinetic_energy", BOOK[CASES[case]]["value"])
    record_property("ours_kinetic_energy_converged", ref["extrapolated"])
    assert f["kinetic_energy"] == pytest.approx(coarse, rel=2e-3)
    assert abs(f["kinetic_energy"] - ref["extrapolated"]) <= 1.5 * abs(coarse - ref["extrapolated"]) + 1e-9


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.slow
def test_steady_kinetic_energy_at_the_book_grid(case, record_property):
    """80 x 40 (the book's grid) is within 1 % of our converged kinetic energy."""
    f = _steady(case, 80, 40)
    record_property("book_kinetic_energy", BOOK[CASES[case]]["value"])
    assert f["kinetic_energy"] == pytest.approx(OURS[case]["kinetic_energy"]["extrapolated"], rel=0.01)


def test_book_static_value_matches_conducting_not_insulated_sides():
    """The finding recorded in summary.json: |ours - 9| is within 10 % for conducting sides, over 15 % for insulated,
    and the periodic value is more than 25 % below the book's 23."""
    static = BOOK["kinetic_energy_static_walls"]["value"]
    ke = {c: OURS[c]["kinetic_energy"]["extrapolated"] for c in CASES}
    assert abs(ke["rigid-conducting"] - static) / static < 0.10
    assert abs(ke["rigid-insulated"] - static) / static > 0.15
    assert ke["periodic"] < 0.75 * BOOK["kinetic_energy_periodic"]["value"]
