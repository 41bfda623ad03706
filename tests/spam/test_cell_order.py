"""The cell order (spam/cell_order.py, `resolution.cell_order`): the right-hand side renumbers the particles in
the order of the neighbour table's cells at each rebuild and evaluates in that order, yet gives the states,
fields and rates of the caller's order to the bit, and a run interrupted and resumed continues the same run."""

import numpy as np
import pytest

from comparisons import rayleigh_benard as rb
from comparisons.solvers import load_scene
from spam import solver
from spam.integrators import INTEGRATORS
from spam.neighbours import _bin
from spam.solver import initial_state
from tests.conftest import interrupted_and_resumed
from tests.spam.scenes import fluid


def _shuffled_run(scene, cell_order: bool, steps: int, dt: float):
    """`steps` RK4 steps from the scene's start stored in a seeded random order (a flow that mixed its
    particles); the end state, its fields, and the right-hand side."""
    y, model, rates = initial_state(scene.replace({"resolution.cell_order": cell_order}))
    n = model.n_mobile
    perm = np.concatenate([np.random.default_rng(5).permutation(n), np.arange(n, model.n)])
    y = y[perm].copy()
    model.mass[:] = model.mass[perm]
    model.reference_x[:] = model.reference_x[perm]
    for k in range(steps):
        y = rates.post_step(INTEGRATORS["rk4"](rates, y, k * dt, dt), (k + 1) * dt)
    return y, rates.evaluate(y, steps * dt, with_energies=True), rates


@pytest.mark.parametrize("walls, remedy", [("dynamic", "recommended+gradient-correction+shifting"),
                                           ("dynamic", "book"), ("fixed", "book")])
def test_the_cell_order_gives_the_same_run_to_the_bit(walls, remedy):
    """Rayleigh-Benard at N = 450 (mirror images or fixed wall particles, the book's scheme and the converging
    remedies), 40 RK4 steps with rebuilds: every state entry and every field of the last evaluation (the walls'
    heat and work included) identical, with and without the renumbering; and the renumbering did happen."""
    scene = rb.spam_scene(450, 3.0, walls, remedy=remedy)
    y0, f0, r0 = _shuffled_run(scene, False, 40, 0.2)
    y1, f1, r1 = _shuffled_run(scene, True, 40, 0.2)
    assert r0.order is None and r1.order is not None
    assert not np.array_equal(r1.order.perm, np.arange(r1.order.perm.size))
    assert r1.calls["neighbours"] == r0.calls["neighbours"] > 1
    assert np.array_equal(y1, y0)
    assert f1.keys() == f0.keys()
    for key in f0:
        assert np.array_equal(np.asarray(f1[key]), np.asarray(f0[key])), key


def test_a_solid_in_cell_order_gives_the_same_run_to_the_bit():
    """The book 9.7 tension bar without its tensile failure: the stress, deviator and plastic strain, the core
    potential's energies, the virial and the body-force windows' reference positions all follow the renumbering
    (30 RK4 steps, every state entry and field identical)."""
    scene = load_scene("book-9.7-spam-tension").replace({"effects.tensile_failure": False})
    y0, f0, _ = _shuffled_run(scene, False, 30, 0.1)
    y1, f1, rates = _shuffled_run(scene, True, 30, 0.1)
    assert rates.order is not None and {"stress", "deviator", "plastic_strain", "virial", "core_energy"} <= f0.keys()
    assert np.array_equal(y1, y0)
    for key in f0:
        assert np.array_equal(np.asarray(f1[key]), np.asarray(f0[key])), key


def test_the_evaluation_runs_in_cell_order():
    """In a periodic box the renumbered particles lie cell after cell (the cells of the table's last build), and
    the renamed table lists for each particle the neighbours the caller's table lists, renamed."""
    scene = load_scene(fluid(n=16, velocity_amplitude=0.5))
    y, f, rates = _shuffled_run(scene, True, 3, 0.05)
    cells = rates.cells
    x = rates.order.gather(rates.positions(y, 0.15))
    lower, cell_size, ncell = cells._grid(x)
    assert np.all(np.diff(_bin(x, lower, cell_size, ncell)) >= 0)
    nb, count = rates.table
    i = int(rates.order.perm[7])
    caller = {int(j) for j in cells.neighbours[i, :cells.count[i]]}
    assert {int(rates.order.perm[j]) for j in nb[7, :count[7]]} == caller


def test_a_resumed_run_with_the_cell_order_continues_bit_for_bit(tmp_path, monkeypatch):
    """The checkpoint keeps the table's last build in the caller's order: a run interrupted between rebuilds and
    resumed ends in the uninterrupted run's state, to the last bit."""
    scene = rb.spam_scene(450, 3.0, "dynamic").replace({"resolution.cell_order": True, "time.t_end": 8.0,
                                                        "output.every": 5, "output.checkpoint_every": 5})
    whole = solver.run(scene, progress=False)
    resumed = interrupted_and_resumed(scene, tmp_path, monkeypatch, at_call=28)
    assert resumed.provenance["resumed"]["step"] > 0
    assert np.array_equal(resumed.state, whole.state)


def test_the_cell_order_is_off_where_the_table_is_not_reused_or_a_unit_keeps_particle_arrays():
    """Skin 0 rebuilds at every evaluation (nothing to reuse the renumbering for), and tensile failure keeps a
    per-particle flag from one evaluation to the next: neither renumbers."""
    scene = rb.spam_scene(450, 3.0, "dynamic").replace({"resolution.cell_order": True})
    assert initial_state(scene)[2].order is not None
    assert initial_state(scene.replace({"resolution.skin": 0.0}))[2].order is None
    solid = load_scene("book-9.13-spam-penetration").replace({"resolution.cell_order": True})
    body = initial_state(solid)[2].body  # the plate's right-hand side beside the ball
    assert "tensile_failure" in solid.effects and body.order is None
