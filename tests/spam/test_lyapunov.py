"""The largest Lyapunov exponent from a twin trajectory held at a fixed separation [book 6.7, 6.8]: exact on the
linear dynamics of an unstable lattice, the book's "about 3" for the 16-particle MD of 1.9, and a
`[diagnostics.lyapunov]` table that is validated and costs nothing when a scene does not list it."""

import json

import numpy as np
import pytest
from scipy.linalg import expm

from comparisons.solvers import load_scene
from spam import lattice_stability, md, solver
from spam.core.paths import REFERENCE
from spam.core.scene import SceneError
from tests.conftest import interrupted_and_resumed

BOOK = json.loads((REFERENCE / "book-6.json").read_text())
TRIANGULAR = "book-6.11-lattice-triangular"


def test_twin_exponent_is_the_linear_growth_of_an_unstable_lattice():
    """Book 6.11 triangular lattice at rest on its sites (an unstable equilibrium): the twin, 1e-9 away, follows
    the harmonic dynamics d/dt (u, v) = (v, -K u) exactly, so its averaged growth over [10, 40] is
    ln |exp(40 A) d0| - ln |exp(10 A) d0| over 30, which tends to the fastest imaginary frequency 0.410."""
    changes = {"initial.displacement": 0.0, "time.dt": 0.05, "time.t_end": 40.0,
               "diagnostics.lyapunov": {"separation": 1e-9, "transient": 10.0, "interval": 10, "seed": 3}}
    scene = load_scene(TRIANGULAR, changes)
    ly = solver.run(scene, progress=False).final["lyapunov"]
    K = lattice_stability.dynamical_matrix(scene)
    n = K.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, np.zeros((n, n))]])
    start = np.random.default_rng(3).standard_normal((n // 2, 4))  # the twin's offset: (x, y, v_x, v_y) rows
    d0 = np.concatenate([start[:, :2].ravel(), start[:, 2:].ravel()])
    grow = [np.log(np.linalg.norm(expm(t * A) @ d0)) for t in (10.0, 40.0)]
    assert ly["exponent"] == pytest.approx((grow[1] - grow[0]) / 30.0, rel=2e-3)
    assert 0.35 < ly["exponent"] < lattice_stability.harmonic_analysis(scene)["growth_rate"]


def test_sixteen_particle_md_exponent_is_about_three():
    """Book 1.9: "the largest Lyapunov exponent is about 3" (E = 16, RK4 dt = 0.002, to t = 12); ours
    2.96 +- 0.14 (block standard error) with the twin at 1e-7."""
    scene = load_scene("book-1.9-molecular-dynamics",
                       {"diagnostics.lyapunov": {"separation": 1e-7, "transient": 1.0}})
    ly = md.run(scene, progress=False).final["lyapunov"]
    assert ly["exponent"] == pytest.approx(BOOK["lyapunov_1_9"]["largest_exponent"], abs=0.3)
    assert 0.0 < ly["standard_error"] < 0.3
    assert ly["averaged_time"] == pytest.approx(11.0)


def test_lyapunov_is_computed_only_when_listed():
    scene = load_scene("book-1.9-molecular-dynamics", {"time.t_end": 0.2, "output.every": 10})
    r = md.run(scene, progress=False)
    assert "lyapunov" not in r.final and "lyapunov_exponent" not in r.series
    listed = md.run(scene.replace({"diagnostics.lyapunov": {}}), progress=False)
    assert set(listed.final["lyapunov"]) >= {"exponent", "standard_error"}
    assert len(listed.series["lyapunov_exponent"]) == len(r.series["time"])
    assert listed.series["kinetic_energy"] == r.series["kinetic_energy"]  # the twin leaves the run alone


@pytest.mark.parametrize("changes, message", [
    ({"diagnostics.lyapunov": {"spacing": 1.0}}, "unknown key 'diagnostics.lyapunov.spacing'"),
    ({"diagnostics.lyapunov": {"separation": -1.0}}, "diagnostics.lyapunov.separation"),
    ({"diagnostics.lyapunov": {"blocks": 50, "interval": 100}, "time.t_end": 1.0}, "fewer than blocks = 50"),
    ({"diagnostics.lyapunov": {"transient": 20.0}}, "renormalisation intervals after the transient"),
])
def test_lyapunov_keys_are_validated(changes, message):
    with pytest.raises(SceneError, match=message):
        load_scene("book-1.9-molecular-dynamics", changes)


def test_scatterer_exponent_at_the_book_separation_short_run():
    """Book 1.3, 6.8: the twin held at 10 000 times the initial separation; to t = 20 (dt = 0.002) the exponent is
    of the book's order, 1.4-2.6 (the long run below pins it)."""
    scene = load_scene("book-1.3-scatterer", {"time.t_end": 20.0, "time.dt": 0.002})
    r = md.run(scene, progress=False)
    assert 1.4 < r.final["lyapunov"]["exponent"] < BOOK["lyapunov_6_8"]["largest_exponent"] + 0.1
    assert abs(r.series["total_energy"][-1] - 1.0) < 1e-6


@pytest.mark.slow
def test_scatterer_exponent_to_t_200():
    """Book 6.8 (Fig. 6.3): "appears to be nearing 2.5". To t = 200 with the book's dt = 0.001 and separation the
    periodic scatterer lattice gives 1.95 +- 0.08: about 20 % below the book (SPEC B.1b computed 2.05)."""
    ly = md.run(load_scene("book-1.3-scatterer", {"time.t_end": 200.0}), progress=False).final["lyapunov"]
    assert 1.7 < ly["exponent"] < 0.92 * BOOK["lyapunov_6_8"]["largest_exponent"] and ly["standard_error"] < 0.15


def test_a_resumed_run_continues_the_same_twin_bit_for_bit(tmp_path, monkeypatch):
    """The twin's state, its growth so far and its neighbour table's last build are in the checkpoint: a run
    interrupted in the middle of the twin's step and resumed gives the exponent of the uninterrupted run to the
    last bit (without them the resumed run started a new twin from the reference and a new growth record)."""
    changes = {"time.dt": 0.05, "time.t_end": 20.0,
               "diagnostics.lyapunov": {"separation": 1e-7, "transient": 2.0, "interval": 10, "seed": 3}}
    scene = load_scene(TRIANGULAR, changes)
    whole = solver.run(scene, progress=False).final["lyapunov"]
    # the reference and the twin step in turn: call 300 is the twin's 150th step
    resumed = interrupted_and_resumed(scene, tmp_path, monkeypatch, at_call=300)
    assert resumed.provenance["resumed"]["step"] == 149
    assert resumed.final["lyapunov"] == whole
    assert np.isfinite(whole["exponent"]) and whole["exponent"] > 0.0


def test_the_thermostatted_shear_flow_of_book_6_13_is_lyapunov_unstable():
    """Book 6.13: "the flows are Lyapunov-unstable, yet the time-averaged shear stress converges rapidly". The
    isoenergetic sheared MD box at N = 64 (E/N = 1, shear rate 0.5), averaged over t = 2-12: lambda_1 about 3,
    the size of the 1.9 gas's (README, "6.13"), far above its block standard error, beside a finite viscosity."""
    changes = {"domain.upper": [8.0, 8.0], "initial.counts": [8, 8], "initial.kinetic_energy": 64.0,
               "time.t_end": 12.0, "diagnostics.viscosity.transient": 2.0,
               "diagnostics.lyapunov": {"separation": 1e-7, "transient": 2.0, "interval": 20, "seed": 1}}
    final = md.run(load_scene("book-6.13-shear-flow-md", changes), progress=False).final
    ly = final["lyapunov"]
    assert 2.0 < ly["exponent"] < 4.0 and ly["exponent"] > 20.0 * ly["standard_error"]
    assert final["viscosity"]["eta"] > 5.0 * final["viscosity"]["standard_error"]
