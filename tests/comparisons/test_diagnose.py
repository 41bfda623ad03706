"""The term-by-term diagnosis of a comparison (comparisons/diagnose.py): its measures are right where the answer
is known."""

import numpy as np
import pytest

from comparisons.diagnose import _local_gradient, transport_rates
from comparisons.verify.flows import FLOWS
from spam.diagnostics import moment_errors
from spam.solver import initial_state


@pytest.mark.parametrize("remedy", ["book", "recommended"])
def test_transport_rates_converge_to_the_continuum_rates_on_a_lattice(remedy):
    """On the conducting rest state's square lattice (h = 3) a smooth mode sin(2 pi y / H) decays at nu k^2 and
    D_T k^2 to the kernel's error, which falls at about second order in H (measured -5.3 % and -1.7 % at H = 25
    and 50 for the book's gradient form, -1.5 % and -0.5 % for the pair form); the lattice's moment errors are
    the lattice sums' (zeroth moment zero, first 0.003). Dynamic mirrors pass the wall modes' momentum and heat
    exactly: the floor, ceiling and side bands (the same wavenumber 4 pi / H here) decay at one rate, the lattice
    kernel's at that wavenumber (pair form -5.1 % and -1.5 %), and the lattice has no scatter."""
    errors, band_errors = [], []
    for n in (25, 50):
        scene = FLOWS["rest-state"].scene(n, 3.0, remedy, "dynamic")
        y, _, rates = initial_state(scene)
        viscous, conduction = (transport_rates(scene, y, effect) for effect in ("viscosity", "heat_conduction"))
        assert viscous["interior"] == pytest.approx(conduction["interior"], abs=1e-10)  # the same operator
        bands = [rates[name] for rates in (viscous, conduction) for name in ("floor", "ceiling", "sides")]
        assert bands == pytest.approx([bands[0]] * 6, abs=1e-6) and viscous["scatter"] < 1e-6
        errors.append(1.0 - viscous["interior"])
        band_errors.append(1.0 - bands[0])
        moments = moment_errors(rates, y, 0.0)
        assert moments["zeroth_moment"] < 1e-14 and moments["first_moment"] < 0.004
    assert 0.0 < errors[1] < 0.02 and np.log2(errors[0] / errors[1]) > 1.3
    assert 0.0 < band_errors[1] < 0.06 and np.log2(band_errors[0] / band_errors[1]) > 1.3


def test_the_wall_bands_show_a_wall_rule_that_passes_too_little():
    """Static mirrors (images that hold the wall's velocity and temperature, not the values that continue the
    profile through the wall) pass too little of a smooth mode's flux: at H = 25 the floor band decays at 0.75 of
    the continuum rate, against 0.95 with dynamic mirrors (the kernel's own error, the test above)."""
    floor = {}
    for walls in ("static", "dynamic"):
        scene = FLOWS["rest-state"].scene(25, 3.0, "recommended", walls)
        y, _, _ = initial_state(scene)
        floor[walls] = transport_rates(scene, y, "viscosity")["floor"]
    assert floor["dynamic"] - floor["static"] > 0.15


def test_the_pair_transport_error_on_a_disordered_arrangement_grows_at_fixed_h_dx():
    """The pair viscosity and conduction are not consistent on a disordered arrangement: for a linear field they
    give 2 nu grad f . sum_j V_j grad_i w_ij, the zeroth-moment error over h, so at fixed h/dx their
    particle-scale error grows with resolution while their mean on the mode converges. On the relaxed glass
    start of the rest state (h/dx = 3) the interior scatter is 0.020 and 0.034 at H = 25 and 50,
    the fitted rate 0.984 and 0.992 (README, "What holds the last 0.86")."""
    scatter, mean = [], []
    for n in (25, 50):
        scene = FLOWS["rest-state"].scene(n, 3.0, "recommended+relaxed-start", "dynamic")
        y, _, _ = initial_state(scene)
        rates = transport_rates(scene, y, "heat_conduction")
        scatter.append(rates["scatter"])
        mean.append(rates["interior"])
    assert 0.01 < scatter[0] and scatter[1] > 1.4 * scatter[0]
    assert abs(1.0 - mean[1]) < abs(1.0 - mean[0]) < 0.03


def test_the_local_gradient_is_exact_for_a_linear_field_on_a_disordered_arrangement():
    x = np.random.default_rng(5).uniform(0.0, 20.0, (600, 2))
    f = 0.3 * x[:, 0] - 1.7 * x[:, 1] + 2.0
    assert np.allclose(_local_gradient(f, x, 3.0), [0.3, -1.7], atol=1e-10)


def test_the_grids_own_error_against_its_reference(tmp_path):
    """`diagnose --grid-levels 50`: the 100 x 50 reference against itself is exact; 50 x 25 differs from it by a
    velocity L2 of 1.2 % (second order: 200 x 100 differs by 0.24 %, README). On its own mid-height row its
    roll centres lie at x = 24.485 and 75.515; interpolated onto the reference's nodes, they lie 0.049 from the
    reference's centres on its mid-height row (200 x 100: 0.008)."""
    from comparisons.diagnose import grid_levels

    coarse, reference = grid_levels([50], cache=tmp_path, echo=lambda *_: None)
    assert reference["zones"] == "100 x 50" and reference["velocity_l2"] == 0.0 and reference["roll_shift"] == 0.0
    assert coarse["velocity_l2"] == pytest.approx(0.0119, rel=0.05)
    assert [float(b) for b in coarse["roll_centres"].split()] == pytest.approx([24.485, 75.515], abs=2e-3)
    assert coarse["roll_shift"] == pytest.approx(0.049, abs=0.003)


def test_grid_levels_refuse_odd_zone_counts(capsys):
    from comparisons.diagnose import main

    with pytest.raises(SystemExit):
        main(["--grid-levels", "51"])
    assert "--grid-levels" in capsys.readouterr().err


def test_the_grids_roll_centres_move_with_a_heat_source_not_with_the_transport_coefficients(tmp_path):
    """`diagnose --grid-sensitivity` on the 50 x 25 grid: lowering nu and D_T by 4 % (Ra up 8.5 %) raises the KE by
    about 1.4 % but moves the roll centres by less than 0.1 book lengths (100 x 50: 0.025, README); conducting side
    walls move them more than 0.4 away from the walls (measured 0.85; 100 x 50: 0.66). A uniform heat source that
    splits the Nusselt numbers by 0.4, as SPAM's energy leak does at N = 2450, moves them more than 0.7 towards the
    walls (measured 1.10): so a leak of that size can move SPAM's rolls as far as the comparison finds, and an
    error of a few per cent in its viscosity or conduction cannot."""
    from comparisons.rayleigh_benard.sensitivity import grid_sensitivity

    book, transport, sides, heated = grid_sensitivity(50, ["nu, D_T x 0.96", "conducting sides", "heat source 4e-5"],
                                                      cache=tmp_path, echo=lambda *_: None)
    assert book["variant"] == "book" and book["centre_move"] == 0.0
    assert transport["ke_change"] == pytest.approx(0.014, abs=0.005)
    assert abs(transport["centre_move"]) < 0.1
    assert sides["centre_move"] > 0.4
    assert heated["centre_move"] < -0.7
    split = (heated["nusselt_top"] - heated["nusselt_bottom"]) - (book["nusselt_top"] - book["nusselt_bottom"])
    assert split == pytest.approx(0.4 * 49 / 50, rel=0.05)  # q V / rest heat on the nodes whose T is free


def test_grid_sensitivity_names_its_variants(capsys):
    from comparisons.diagnose import main

    with pytest.raises(SystemExit):
        main(["--grid-sensitivity", "Ra x 2"])
    err = capsys.readouterr().err
    assert "'Ra x 2'" in err and "conducting sides" in err


def test_a_spam_variant_changes_its_keys_and_nothing_else():
    """`diagnose --spam-sensitivity` runs the comparison's case with scene keys changed: the variant's scene has
    them, and is otherwise the case's."""
    from comparisons.rayleigh_benard.sensitivity import SPAM_VARIANTS, Variant
    from comparisons.rayleigh_benard.sweep import Case, Options

    options = Options(t_book=10.0)
    changes = SPAM_VARIANTS["shifting coefficient 0.05"]
    variant = Variant(450, 3.0, "dynamic", "recommended+shifting", changes=tuple(sorted(changes.items())))
    case = Case(450, 3.0, "dynamic", "recommended+shifting")
    assert variant.scene(options).effects.particle_shifting.coefficient == 0.05
    assert case.scene(options).effects.particle_shifting.coefficient == 0.1
    assert variant.scene(options).replace({"effects.particle_shifting.coefficient": 0.1}).values.raw() == \
        case.scene(options).values.raw()


def test_the_grids_roll_centres_return_fast_when_moved(tmp_path):
    """`diagnose --grid-relaxation` on the 50 x 25 grid: its roll centres, moved 1.9 book lengths towards the side
    walls, are back within 0.5 of their steady place after 150 time units (100 x 50: 0.08, README), far faster than
    the diffusion time H^2 / nu = 10^4. So the offset SPAM keeps for thousands of time units is held by its scheme."""
    from comparisons.rayleigh_benard.sensitivity import grid_relaxation

    rows = grid_relaxation(t_end=150.0, nx=50, cache=tmp_path, echo=lambda *_: None)
    assert rows[0]["offset"] == pytest.approx(-1.9, abs=0.2)  # measured -1.76: zeros interpolated between nodes 2 apart
    assert abs(rows[1]["offset"]) < 0.5


def test_every_spam_variant_is_checked_before_the_study_runs_and_the_study_takes_its_resolution(tmp_path, capsys):
    """Each `SPAM_VARIANTS` entry names real scene keys with allowed values on the study's default scheme; on a
    scheme a variant does not fit (the adjoint work needs the uncorrected difference form) the study stops before
    its first run with the variant's name and why. `--N`, `--h-dx`, `--remedy` and `--t-end` reach the study."""
    import functools
    from unittest import mock

    from comparisons.diagnose import main
    from comparisons.rayleigh_benard.sensitivity import SPAM_VARIANTS, Variant, spam_sensitivity
    from comparisons.rayleigh_benard.sweep import Options

    for name, changes in SPAM_VARIANTS.items():
        scene = Variant(450, 3.0, "dynamic", "recommended+shifting",
                        changes=tuple(sorted(changes.items()))).scene(Options(t_book=10.0))
        for key, value in changes.items():
            assert functools.reduce(getattr, key.split("."), scene) == value, name
    with pytest.raises(ValueError, match="'conservative work': key 'effects.pressure.energy'"):
        spam_sensitivity(N=450, h_dx=3.0, t_book=1.0, remedy="recommended+gradient-correction+shifting",
                         out=tmp_path, echo=lambda *_: None)
    assert not (tmp_path / "runs").exists()
    with mock.patch("comparisons.diagnose.spam_sensitivity") as study:
        main(["--spam-sensitivity", "as given", "--N", "5000", "--h-dx", "3", "--remedy", "book", "--t-end", "50"])
    study.assert_called_once_with(names=["as given"], N=5000, h_dx=3.0, remedy="book", t_book=50.0)


def test_a_stopped_study_exits_130_with_sigterm_taken_like_ctrl_c(capsys):
    """`python -m comparisons.diagnose` installs the one SIGTERM handler of spamcv (which raises KeyboardInterrupt
    in the time loop, so the run being stepped saves its state: tests/test_cli_signals.py), and a study stopped
    that way exits 130 with one line saying the finished runs were kept."""
    import signal
    from unittest import mock

    from comparisons.diagnose import main
    from spam.core.result.driver import sigterm_interrupts

    before = signal.getsignal(signal.SIGTERM)
    try:
        with mock.patch("comparisons.diagnose._study", side_effect=KeyboardInterrupt):
            assert main(["--grid-relaxation"]) == 130
        assert signal.getsignal(signal.SIGTERM) is sigterm_interrupts
    finally:
        signal.signal(signal.SIGTERM, before)
    assert "interrupted; the runs so far were written" in capsys.readouterr().err


def test_spams_convecting_rolls_are_lyapunov_unstable(tmp_path, capsys):
    """`diagnose --lyapunov` [book 6.8, 6.13]: 450 particles from the 50 x 25 grid's rolls, 90 book time units
    after a transient of 10: the twin's separation grows, lambda_1 > 0 by more than three standard errors
    (measured 0.042 +- 0.008), and the study refuses a non-positive h/dx with one line."""
    from comparisons.diagnose import main
    from comparisons.rayleigh_benard.lyapunov import rayleigh_benard_lyapunov

    (row,) = rayleigh_benard_lyapunov(N=450, h_dx=(3.0,), t_book=100.0, transient=10.0, nx=50, out=tmp_path,
                                      echo=lambda *_: None)
    assert row["neighbours"] > 20 and row["averaged_time"] == pytest.approx(90.0, rel=0.05)
    assert row["lyapunov_exponent"] > 3.0 * row["standard_error"] > 0.0
    with pytest.raises(SystemExit):
        main(["--lyapunov", "0"])
    assert "--lyapunov" in capsys.readouterr().err


def test_a_variant_that_blows_up_is_a_row_and_the_study_goes_on(tmp_path, monkeypatch):
    """At N = 5000 the book's two-pass transport under the corrected pressure blew up (a negative temperature at
    the cold wall, README): such a variant's row says where and when, and the other variants still run."""
    import comparisons.rayleigh_benard as rb
    from comparisons.rayleigh_benard import sweep
    from comparisons.rayleigh_benard.sensitivity import spam_sensitivity
    from spam.core.result.result import SimulationError

    real_grid = rb.grid_reference
    monkeypatch.setattr(rb, "grid_reference", lambda sides, nx, **k: real_grid(sides, 50, **k))
    ran = []

    def blows_up(variant, *args, **kwargs):
        ran.append(variant.changes)
        raise SimulationError("spam: temperature -3.1 at particle 2316 at step 1625, t = 325; last good state kept",
                              {})

    monkeypatch.setattr(sweep, "run_spam", blows_up)
    printed = []
    rows = spam_sensitivity(N=450, h_dx=3.0, t_book=1.0, names=["two-pass transport", "as given"], out=tmp_path,
                            echo=printed.append)
    assert len(ran) == 2 and [r["variant"] for r in rows] == ["two-pass transport", "as given"]
    assert rows[0]["stopped"] == "spam: temperature -3.1 at particle 2316 at step 1625, t = 325"
    assert "t = 325" in printed[-1]


def test_a_spam_variant_row_says_where_the_centres_settle_and_how_far_they_wander(tmp_path, monkeypatch):
    """A real (tiny) run of `--spam-sensitivity`: N = 450 from the grid's rolls to t = 40. Over so short a run
    the centres stay within a few book lengths of the grid's 24.649, and their spread over the snapshots of the
    second half is their standard deviation: positive, and smaller than the distance they could wander."""
    import comparisons.rayleigh_benard as rb
    from comparisons.rayleigh_benard.sensitivity import spam_sensitivity

    real_grid = rb.grid_reference
    monkeypatch.setattr(rb, "grid_reference", lambda sides, nx, **k: real_grid(sides, 50, **k))
    (row,) = spam_sensitivity(N=450, h_dx=3.0, t_book=40.0, names=["as given"], out=tmp_path, echo=lambda *_: None)
    assert abs(row["centre_to_wall"] - 24.649) < 3.0
    assert 0.0 < row["centre_spread"] < 2.0
