"""The conducting rest state (linear T, hydrostatic density) is an exact steady state of the scheme (book 2.12)."""

from pathlib import Path

import numpy as np
import pytest

from continuum.fd import solver
from comparisons.solvers import load_scene

SCENE = Path(__file__).resolve().parents[3] / "data" / "scenes" / "book-2.12-rayleigh-benard-periodic.toml"


@pytest.mark.parametrize("overrides", [
    # book transport, g = Delta T / H: uniform density is hydrostatic (SPEC B.6.4); Ra = 10^4 is supercritical
    [],
    # constant eta, kappa and twice the gravity: the discrete hydrostatic density profile
    ["effects.viscosity={eta = 0.4}", "effects.heat_conduction={kappa = 0.4}", "effects.gravity={g = [0.0, -0.04]}",
     "initial.density='hydrostatic'"],
])
@pytest.mark.parametrize("sides", [["boundaries.sides.type='periodic'"],
                                   ["boundaries.sides.type='rigid'", "boundaries.sides.thermal='insulated'"]])
def test_rest_state_stays_at_rest(overrides, sides):
    scene = load_scene(SCENE, [*overrides, *sides, "initial.velocity='rest'", "resolution.nx=40",
                               "resolution.ny=20", "time.t_end=2000", "time.stop_at_steady=false"])
    r = solver.run(scene, progress=False)
    assert np.max(r.array("max_speed")) < 1e-12
    assert abs(r.final["nusselt_bottom"] - 1.0) < 1e-12 and abs(r.final["nusselt_top"] - 1.0) < 1e-12
