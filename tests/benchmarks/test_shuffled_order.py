"""The benchmark's random-order case (`spamcv bench`, "particles in random order") computes the same right-hand
side as the ordered lattice, particle for particle: a particle's label is not physics, so the case measures only
the memory order that sorting by cell would restore."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import spam_throughput as bench  # noqa: E402


def test_the_random_order_gives_the_same_rates_per_particle():
    from spam.solver import initial_state

    y, _, rates = initial_state(bench.scene(20))
    order = np.random.default_rng(bench.SHUFFLE_SEED).permutation(len(y))
    _, _, rates_shuffled = initial_state(bench.scene(20))
    ordered, shuffled = rates(y, 0.0), rates_shuffled(y[order], 0.0)
    assert np.abs(ordered).max() > 0.0
    np.testing.assert_allclose(shuffled, ordered[order], rtol=0.0, atol=1e-12 * np.abs(ordered).max())
