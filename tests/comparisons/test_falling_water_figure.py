"""Book 7.7, the falling water: `spamcv reproduce fig7.3` (comparisons/figures/falling_water.py).

The quick form (the smallest column, 20 x 32 = 640 particles, with both readings of the surface coefficient; about
a minute) checks the conservation of the collapse and what the physics of a dam break fixes whatever the size:
the front's speed between the free-surface release speed at the floor and the Ritter shallow-water speed, and a
tensile interior at the book's Fig. 7.4 time. The full form (the book's three sizes, H = 20, 40, 80, both readings;
about an hour at one thread) is marked slow and checks the self-similarity of the shapes in units of H."""

import json

import pytest

from comparisons.figures.falling_water import READINGS, release_speed
from spam.core.paths import REFERENCE
from tests.conftest import figure_fixtures

BOOK = json.loads((REFERENCE / "book-7.7-falling-water.json").read_text())


def _files(out):
    for c in READINGS.values():
        for name in ("fig7.3", "fig7.4"):
            assert (out / f"{name}-c{c:g}.png").stat().st_size > 10_000
    assert (out / "fig7.3-shapes.csv").exists()


quick, full = figure_fixtures("fig7.3", _files)


def ours(entries, name):
    return entries[name]["ours"]


@pytest.mark.parametrize("c", READINGS.values())
def test_quick_the_collapse_conserves_energy_and_balances_momentum(quick, c):
    """Undamped after the release, the total energy (kinetic, embedding, core, surface, gravitational, walls) is
    constant to the RK4 error at dt = 0.125 (3.7e-5 measured; 1e-4 allowed), and p(t) - p(t_r) = M g (t - t_r)
    + the floor's impulse to round-off (the impulse takes the same RK4 weights as the momentum)."""
    assert ours(quick, f"relative energy error of the collapse, H = 20, c = {c:g}") < 1e-4
    assert ours(quick, f"momentum balance error (walls and gravity), H = 20, c = {c:g}") < 1e-12


@pytest.mark.parametrize("c", READINGS.values())
def test_quick_the_equilibrated_column_is_at_rest_and_twice_as_dense_at_the_floor(quick, c):
    """The book's profile has rho = 2 at the floor; the wall's missing neighbours (no images there) and the
    surface potential leave the densest particle 1.4-2.5 % below it at H = 20 (4 % allowed)."""
    rho = ours(quick, f"floor density at the release, H = 20, c = {c:g}")
    assert abs(rho - BOOK["profile"]["rho_floor"]) < 0.04 * BOOK["profile"]["rho_floor"]
    # at rest after ten traversal times of the drag: 3.5e-5 per particle against a released energy of order g H
    assert ours(quick, f"kinetic energy per particle at the release, H = 20, c = {c:g}") < 1e-3


@pytest.mark.parametrize("c", READINGS.values())
def test_quick_the_front_runs_between_the_release_and_ritter_speeds(quick, c):
    """A dam break's front cannot outrun the shallow-water (Ritter) speed 2 sqrt(g H) = sqrt(10) for g H = 5/2;
    and the fluid at the floor, released from rest at rho_floor, at once reaches the planar rarefaction's
    free-surface speed int_1^rho_floor c/rho drho (1.19 at rho = 1.95, 1.27 at 2), to which the head of the column
    only adds.
    The mean speed over t/H = 1/8-1/2 (1.58 and 1.67 at H = 20) must lie between the two."""
    speed = ours(quick, f"front speed over t/H = 1/8-1/2, H = 20, c = {c:g}")
    rho = ours(quick, f"floor density at the release, H = 20, c = {c:g}")
    assert release_speed(rho) < speed < BOOK["derived"]["ritter_front_speed"]


@pytest.mark.parametrize("c", READINGS.values())
def test_quick_a_tensile_void_opens_in_the_upper_centre(quick, c):
    """Fig. 7.4 (t/H = 1/2): a tensile (P < 0) region inside the collapsing column, away from its free surfaces
    (19 % of the interior particles at H = 20), in the centre: mean height 0.60 H, mean |x| 0.13 H (at t/H = 1/4
    the few tensile particles lie near the sides, |x| 0.65 H, behind the release waves)."""
    assert ours(quick, f"interior tensile fraction at t/H = 0.5, H = 20, c = {c:g}") > 0.1
    assert 0.4 < ours(quick, f"tensile region's mean y/H at t/H = 0.5, H = 20, c = {c:g}") < 0.8
    assert ours(quick, f"tensile region's mean |x|/H at t/H = 0.5, H = 20, c = {c:g}") < 0.25


#: SPAM smears every free surface over the smoothing length h = 3, so a shape measured in units of H can differ
#: between sizes by about h/H of the smaller column: within one smoothing length of the largest column's
H_SMOOTHING = 3.0
LENGTHS = ("front", "height", "front_shift", "height_drop", "tensile_height", "tensile_width")


@pytest.mark.slow
@pytest.mark.parametrize("c", READINGS.values())
@pytest.mark.parametrize("H", (20, 40))
def test_full_the_shapes_are_self_similar_within_a_smoothing_length(full, c, H):
    """The book's three columns "correspond very nicely" at t/H = 1/4 and 1/2: each scaled length of the H = 20 and
    40 columns (front, middle height, their motion since the release, the tensile region's mean height and |x| at
    t/H = 1/2) lies within h/H of the H = 80 column's, and the tensile fraction within 0.1."""
    for key in LENGTHS:
        d = ours(full, f"largest difference of {key}, H = {H} from H = 80, c = {c:g}")
        assert d < H_SMOOTHING / H, key
    assert ours(full, f"largest difference of tensile_fraction, H = {H} from H = 80, c = {c:g}") < 0.1


@pytest.mark.slow
@pytest.mark.parametrize("c", READINGS.values())
def test_full_the_motion_converges_with_size(full, c):
    """The front's shift and the middle's drop since the release approach the largest column's as H grows."""
    for key in ("front_shift", "height_drop"):
        assert ours(full, f"largest difference of {key}, H = 40 from H = 80, c = {c:g}") < \
            ours(full, f"largest difference of {key}, H = 20 from H = 80, c = {c:g}")


@pytest.mark.slow
@pytest.mark.parametrize("c", READINGS.values())
@pytest.mark.parametrize("H", (20, 40, 80))
def test_full_every_size_conserves_and_runs_between_the_speed_bounds(full, c, H):
    assert ours(full, f"relative energy error of the collapse, H = {H}, c = {c:g}") < 1e-4
    assert ours(full, f"momentum balance error (walls and gravity), H = {H}, c = {c:g}") < 1e-12
    speed = ours(full, f"front speed over t/H = 1/8-1/2, H = {H}, c = {c:g}")
    rho = ours(full, f"floor density at the release, H = {H}, c = {c:g}")
    assert release_speed(rho) < speed < BOOK["derived"]["ritter_front_speed"]
    assert ours(full, f"interior tensile fraction at t/H = 0.5, H = {H}, c = {c:g}") > 0.1
