"""Thread count per right-hand-side evaluation: parallel launches cost more than they save for small N."""

from __future__ import annotations

from contextlib import contextmanager

import numba

#: particles per thread below which an extra thread does not pay for its launch
PARTICLES_PER_THREAD = 2048


@contextmanager
def threads_for(n_particles: int):
    """Use at most one thread per PARTICLES_PER_THREAD particles inside the block (results do not depend on it:
    every pass is a gather)."""
    configured = numba.get_num_threads()
    wanted = max(1, min(configured, n_particles // PARTICLES_PER_THREAD))
    if wanted == configured:
        yield configured
        return
    numba.set_num_threads(wanted)
    try:
        yield wanted
    finally:
        numba.set_num_threads(configured)
