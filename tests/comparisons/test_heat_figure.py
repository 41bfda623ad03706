"""Book 5.8, "Heat Transfer in One Dimension with SPAM", the quick form of `spamcv reproduce ex5.8`: steady
conduction between walls at T = 1.5 and 0.5 with dynamic mirrors, static mirrors and fixed particles."""

import csv

import pytest

from comparisons import figures


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("ex5.8")
    entries = {e["name"]: e for e in figures.make("ex5.8", out, quick=True)}
    with (out / "ex5.8.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    return entries, rows, out


def test_book_5_8_dynamic_mirrors_keep_the_linear_profile_with_the_books_flux(quick, book):
    """Each particle's flux is the book's -15/16, -80/81, -255/256 (here for T falling, so positive) to round-off;
    the heat the walls pass is (1 - h^-4)^2 / rho^2, rho = 1 + h^-4/4; both errors fall at order 4 in h."""
    entries, rows, out = quick
    for h in (2, 3, 4):
        num, den = book["heat_flux_1d"][f"h{h}"]
        assert entries[f"dynamic mirrors, h = {h}: particle flux Q / (kappa0 dT / L)"]["ours"] == \
            pytest.approx(-num / den, abs=1e-12)
        assert abs(entries[f"dynamic mirrors, h = {h}: wall heat / (kappa0 dT / L)"]["relative_difference"]) < 1e-12
    for r in rows:
        if r["case"] == "dynamic-gradient":
            assert float(r["T"]) == pytest.approx(float(r["T_linear"]), abs=1e-12)
    for form in ("book's two passes", "pair form"):
        assert entries[f"dynamic mirrors, {form}: observed order in h of 1 - wall heat"]["ours"] == \
            pytest.approx(4.0, abs=0.15)
    assert (out / "ex5.8.png").stat().st_size > 10_000


def test_book_5_8_static_walls_decouple_the_even_and_odd_particles(quick):
    """The book's two passes at h = 2 see only next-but-one neighbours through Q, so with the wall temperature on
    the images the particles settle at alternately the hot and the cold wall's temperature and pass (almost) no
    heat [book 5.8: the alternating mode has no flux divergence]; fixed particles, which carry their own flux,
    pass 0.71 at L = 10."""
    entries, rows, _ = quick
    assert entries["static walls, book's two passes, h = 2, L = 10: wall heat"]["ours"] < 0.05
    T = [float(r["T"]) for r in rows if r["case"] == "static-gradient"]
    assert all(abs(a - b) > 0.9 for a, b in zip(T, T[1:]))
    assert entries["fixed walls, book's two passes, h = 2, L = 10: wall heat"]["ours"] == pytest.approx(0.71, abs=0.01)


def test_book_5_8_the_pair_form_conducts_through_static_walls_with_a_wall_resistance(quick):
    """With a second-difference (pair) conduction static mirrors and fixed particles agree and pass 0.839 of the
    continuum heat at L = 10, h = 2, against 12/13 for the bulk; the deficit falls like 1/L."""
    entries, _, _ = quick
    static = entries["static walls, pair form, h = 2, L = 10: wall heat"]["ours"]
    assert entries["fixed walls, pair form, h = 2, L = 10: wall heat"]["ours"] == pytest.approx(static, abs=1e-9)
    assert entries["dynamic walls, pair form, h = 2, L = 10: wall heat"]["ours"] == pytest.approx(12 / 13, abs=1e-12)
    assert 0.8 < static < 12 / 13
    order = entries["static mirrors, pair form, h = 2: observed order in L of the wall resistance 1 - heat / bulk heat"]
    assert order["ours"] == pytest.approx(1.0, abs=0.2)
