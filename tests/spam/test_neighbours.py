"""Cell-list neighbour search equals brute force, with periodic nearest images [book 4.10]."""

import numpy as np
import pytest

from spam.lattices import square, triangular
from spam.neighbours import CellList, brute_force, wrap


def _check(x, n_query, h, lower, upper, periodic):
    dim = x.shape[1]
    cl = CellList(dim, h, lower, upper, periodic)
    x = wrap(x, np.asarray(lower, float), np.asarray(periodic), np.asarray(upper, float) - np.asarray(lower, float))
    nb, count = cl.build(x, n_query)
    ref = brute_force(x, n_query, h, periodic, np.asarray(upper, float) - np.asarray(lower, float))
    for i in range(n_query):
        found = nb[i, :count[i]].tolist()
        assert len(found) == len(set(found)), f"particle {i} lists a neighbour twice"
        assert set(found) == ref[i], f"particle {i}"
    return count


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("L,h", [(12.0, 3.0), (7.0, 3.4), (5.0, 2.4), (30.0, 2.0)])
@pytest.mark.parametrize("periodic", [True, False])
def test_random_points_match_brute_force(dim, L, h, periodic):
    rng = np.random.default_rng(dim * 100 + int(L))
    n = {1: 60, 2: 300, 3: 400}[dim]
    x = rng.uniform(-1.0 if not periodic else 0.0, L, (n, dim))  # periodic: also points to be wrapped
    if periodic:
        x += rng.integers(-1, 2, (n, dim)) * L
    _check(x, n - 20, h, [0.0] * dim, [L] * dim, [periodic] * dim)


def test_lattices_have_the_book_neighbour_counts():
    """Within h = 3 a square-lattice site has 24 neighbours, a unit-density triangular site 30 [SPEC A.3.5]."""
    x = square([20, 20], 1.0, origin=[0.5, 0.5])
    count = _check(x, len(x), 3.0, [0, 0], [20, 20], [True, True])
    assert (count == 24).all()
    d = (4 / 3) ** 0.25
    x = triangular([20, 20], d)
    count = _check(x, len(x), 3.0, [0, 0], [20 * d, 20 * d * np.sqrt(3) / 2], [True, True])
    assert (count == 30).all()


def test_mixed_periodic_and_open_with_ghost_points():
    rng = np.random.default_rng(7)
    x = rng.uniform(0, 10, (250, 2))
    x[200:, 1] -= 11.0  # "ghosts" below the box in the open direction
    _check(x, 200, 2.5, [0, 0], [10, 10], [True, False])
