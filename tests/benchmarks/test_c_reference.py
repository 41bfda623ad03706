"""The plain-C benchmark reference computes the same right-hand side as spam.passes (so the speed ratio in
`spamcv bench` compares like with like): same neighbour table, density and accelerations to 1e-12."""

import sys
from pathlib import Path

import numpy as np
import pytest

from spam import passes
from spam.kernels import LUCY, normalisation
from spam.lattices import lattice_box
from spam.neighbours import CellList, wrap

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks" / "c"))
import spam_pairs  # noqa: E402

H = 3.0
TOL = 1e-12


@pytest.fixture(scope="module")
def lattice():
    """A perturbed 24 x 20 unit-density square lattice (N = 480) with random velocities and energies."""
    x, length = lattice_box("square", [24, 20])
    rng = np.random.default_rng(11)
    x = x + 0.2 * (2.0 * rng.random(x.shape) - 1.0)
    x[:5] += length  # a few points outside the box, to be wrapped
    n = len(x)
    y = np.column_stack([x, rng.normal(0.0, 0.3, (n, 2)), 1.0 + 0.2 * rng.random(n)])
    return y, np.zeros(2), length


@pytest.fixture(scope="module")
def c_reference(lattice):
    y, lower, length = lattice
    # every machine of this project has a C compiler; without one this fails with CompilerMissing
    return spam_pairs.load(len(y), lower, length, H, normalisation(LUCY, 2, H))


def _spam(y, lower, length):
    periodic = np.array([True, True])
    x = wrap(y[:, :2], lower, periodic, length)
    nb, count = CellList(2, H, lower, lower + length, periodic).build(x, len(x))
    mass = np.ones(len(x))
    norm = normalisation(LUCY, 2, H)
    rho = np.empty(len(x))
    passes.density(x, mass, np.zeros(0), nb, count, (LUCY, norm, H, periodic, length), rho)
    e = y[:, 4]
    s_iso = -(rho * e) / (rho * rho)  # 2D ideal gas, P = rho e
    acc, e_dot = np.empty((len(x), 2)), np.empty(len(x))
    z1, z2, z3 = np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0, 0))
    passes.forces((x, np.ascontiguousarray(y[:, 2:4]), mass, rho, s_iso, z3, z2, np.ones(len(x))), (nb, count),
                  (LUCY, norm, H, periodic, length), 0.0,
                  (0.0, 0.0, 0.0, 1.0, np.zeros(0, dtype=np.bool_), z1, 4.0, 1.0), acc, e_dot, z1, z1, z3)
    return x, nb, count, rho, acc, e_dot


def test_same_neighbour_table(lattice, c_reference):
    y, lower, length = lattice
    x, nb, count, *_ = _spam(y, lower, length)
    x_c = np.empty_like(x)
    c_reference.lib.spam_wrap(len(x), np.ascontiguousarray(y[:, :2]), lower, length, x_c)
    assert np.array_equal(x_c, x)
    nb_c, count_c = c_reference.neighbours(x_c)
    assert np.array_equal(count_c, count)
    assert 20 <= count.min() and count.max() <= 32  # ~24 neighbours within h = 3 spacings
    for i in range(len(x)):
        assert np.array_equal(nb_c[i, :count[i]], nb[i, :count[i]]), f"particle {i}: neighbour order differs"


def test_same_density_and_accelerations(lattice, c_reference):
    y, lower, length = lattice
    x, nb, count, rho, acc, e_dot = _spam(y, lower, length)
    dy = c_reference.rhs(np.ascontiguousarray(y), np.ones(len(y)), np.empty_like(y))
    rho_c = c_reference.work["rho"]
    assert np.abs(rho_c - rho).max() <= TOL * np.abs(rho).max()
    assert abs(rho.mean() - 1.0) < 0.05  # the lattice is at unit density
    assert np.abs(dy[:, 2:4] - acc).max() <= TOL * np.abs(acc).max()
    assert np.abs(acc).max() > 1e-3  # the displacement makes real forces
    assert np.abs(dy[:, 4] - e_dot).max() <= TOL * np.abs(e_dot).max()
    assert np.array_equal(dy[:, :2], y[:, 2:4])


def test_tuned_cell_walk_computes_the_same_rates(lattice):
    """The tuned C yardstick (no neighbour table, precomputed periodic shifts, cell-ordered copies) gives our
    accelerations and energy rates to 1e-12, in the caller's particle order."""
    y, lower, length = lattice
    x, nb, count, rho, acc, e_dot = _spam(y, lower, length)
    walk = spam_pairs.load_cellwalk(len(y), lower, length, H, normalisation(LUCY, 2, H))
    dy = walk.rhs(np.ascontiguousarray(y), np.ones(len(y)), np.empty_like(y))
    assert np.abs(dy[:, 2:4] - acc).max() <= TOL * np.abs(acc).max()
    assert np.abs(dy[:, 4] - e_dot).max() <= TOL * np.abs(e_dot).max()
    assert np.array_equal(dy[:, :2], y[:, 2:4])
