"""Book 7.9, the stationary Lucy-fluid shockwave: `spamcv reproduce fig7.9` (comparisons/figures/shockwave.py).

The quick form (a 6 x 60 box, 480 particles, to t = 120; about 30 s) checks what holds for any stationary front
whatever its resolution: the mass, momentum and energy fluxes through it, and the compression the boundaries
force. The full form (12 x 160, 2448 particles, to t = 300; about 4 minutes) is marked slow and checks the
book's numbers."""

import json

import pytest

from spam.core.paths import REFERENCE
from tests.conftest import figure_fixtures

BOOK = json.loads((REFERENCE / "book-7.9-shockwave.json").read_text())


def _files(out):
    assert (out / "fig7.9.png").stat().st_size > 10_000 and (out / "fig7.9.csv").exists()


quick, full = figure_fixtures("fig7.9", _files)


def ours(entries, start):
    (entry,) = [e for name, e in entries.items() if name.startswith(start)]
    return entry["ours"], entry["book"]


def test_quick_fluxes_balance_across_the_shock(quick):
    """Mass, momentum and energy fluxes in the front's frame, hot plateau over cold, to 1.5 %: the quick form's
    slabs scatter by about 3 % in the mass flux (63 snapshots, 9 particles per slab), and the hot plateau's
    dozen slabs are correlated by the standing wave behind the front, so its mean is good to about 1 %."""
    for flux in ("mass", "momentum", "energy"):
        ratio, _ = ours(quick, f"{flux} flux: hot / cold")
        assert ratio == pytest.approx(1.0, abs=0.015), flux


def test_quick_hugoniot_and_rayleigh_line(quick):
    """The Hugoniot e_1 - e_0 = (P_1 + P_0)(v_0 - v_1)/2 to 3 % (the hot plateau of the 60-long box still
    carries some T_xx - T_yy, and its energy is known to ~1 %); the Rayleigh line's slope is M^2 to 5 %."""
    lhs, rhs = ours(quick, "Hugoniot")
    assert lhs == pytest.approx(rhs, rel=0.03)
    slope, M2 = ours(quick, "Rayleigh line: slope")
    assert slope == pytest.approx(M2, rel=0.05)


def test_quick_compression_is_the_boundaries_mass_balance(quick):
    """rho_1/rho_0 = u_s/(u_s - u_p) = 1.5 for a standing front, to 3 %: the hot plateau's slab densities scatter
    by +-7 % around the standing wave, about 2 % on the mean of a dozen slabs."""
    compression, book = ours(quick, "compression")
    assert compression == pytest.approx(book, rel=0.03)


@pytest.mark.slow
def test_full_book_numbers(full):
    """Book 7.9 (p. 223): compression 1.50, P_1 = 7/6 and e_1 = 7/9 (the ideal-gas Hugoniot estimate that 'agrees
    very well with the measured pressure'), to 2 %; the pressure tensor and heat flux equilibrate within 'order
    40' (we ask for 10 ... 100); T_xx exceeds T_yy in the front; somewhere Q_x and dT/dx have one sign."""
    compression, book = ours(full, "compression")
    assert compression == pytest.approx(BOOK["compression"]["value"], rel=0.02)
    P1, book = ours(full, "hot pressure")
    assert P1 == pytest.approx(7.0 / 6.0, rel=0.02)
    e1, _ = ours(full, "hot energy")
    assert e1 == pytest.approx(7.0 / 9.0, rel=0.02)
    for kind in ("P_xx - P_yy", "Q_x"):
        width, book = ours(full, f"shock width: span of |{kind}|")
        assert 10.0 < width < 100.0, kind
    T1, _ = ours(full, "hot kinetic temperature")
    excess, _ = ours(full, "peak T_xx - T_yy")
    assert excess > 0.5 * T1
    span, _ = ours(full, "span where Q_x and dT/dx")
    assert span > 3.0


@pytest.mark.slow
def test_full_temperature_is_the_hugoniots_not_the_books(full):
    """The book's 'temperature about 0.85' cannot go with its own e_1 = 7/9: the cold part rho_1/2 = 3/4 leaves
    a thermal energy (T_xx + T_yy)/2 of 1/36 ~ 0.028 (k = m = rho_0 = 1). Ours is of that order, not 0.85."""
    T1, book = ours(full, "hot kinetic temperature")
    assert book == BOOK["temperature"]["value"]
    assert 0.01 < T1 < 0.05


@pytest.mark.slow
def test_full_conservation(full):
    """The fluxes to 1 %, the Hugoniot to 1 %, the Rayleigh line's slope to 3 %."""
    for flux in ("mass", "momentum", "energy"):
        ratio, _ = ours(full, f"{flux} flux: hot / cold")
        assert ratio == pytest.approx(1.0, abs=0.01), flux
    lhs, rhs = ours(full, "Hugoniot")
    assert lhs == pytest.approx(rhs, rel=0.01)
    slope, M2 = ours(full, "Rayleigh line: slope")
    assert slope == pytest.approx(M2, rel=0.03)
