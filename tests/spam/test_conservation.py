"""Conservation laws [book 3.9, 4.7, 5.4; SPEC A.5, A.6, A.14.3].

Linear momentum is conserved to round-off by every pair term (each pair's contributions cancel); total energy
by the undamped equations up to the RK4 truncation error, which at these steps is far below the 1e-6 bound.
"""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from tests.spam.scenes import fluid

MOMENTUM_EFFECT_SETS = {
    "pressure": {"pressure": {}},
    "viscous_conducting": {"pressure": {}, "viscosity": {"eta": 0.5}, "heat_conduction": {"kappa": 0.5}},
    "artificial_viscosity_pair": {"pressure": {}, "artificial_viscosity": {"form": "pair"}},
    "artificial_viscosity_particle": {"pressure": {}, "artificial_viscosity": {"form": "particle"}},
    "core_xsph": {"pressure": {}, "core": {"epsilon": 1.0, "sigma": 0.8}, "xsph": {}},
}


def _drift(result, key):
    s = result.series[key]
    return abs(s[-1] - s[0]) / abs(s[0])


@pytest.mark.parametrize("name", list(MOMENTUM_EFFECT_SETS))
def test_linear_momentum_to_round_off(name):
    scene = load_scene(fluid(n=10, steps=200, effects=MOMENTUM_EFFECT_SETS[name]))
    r = solver.run(scene, progress=False)
    p = np.array([r.series["momentum_x"], r.series["momentum_y"]])
    scale = np.sqrt(2 * r.series["kinetic_energy"][0] * 100)  # |p| of the particles, for a relative measure
    assert np.abs(p - p[:, :1]).max() < 1e-12 * scale


@pytest.mark.parametrize("eos,material", [("ideal_gas", {}), ("embedded_atom", {"B0": 1.0, "rho0": 1.0})])
def test_energy_periodic_fluid_1000_rk4_steps(eos, material):
    d = fluid(n=12, eos=eos, dt=0.02, steps=1000)
    d["material"].update(material)
    r = solver.run(load_scene(d), progress=False)
    ke = r.series["kinetic_energy"]
    assert ke[-1] != pytest.approx(ke[0], rel=1e-3)  # energy does move around
    assert _drift(r, "total_energy") < 1e-6


def test_energy_with_mirror_walls_and_gravity():
    """A gas in a box of free-slip mirrors with gravity and a core that acts across the mirror (self-image
    pairs included): the images-as-fixed-neighbours bookkeeping conserves energy (SPEC A.14.3)."""
    walls = {"velocity": "free_slip"}
    d = fluid(n=12, eos="ideal_gas", dt=0.02, steps=1000,
              boundaries={"x": "mirror", "y": "mirror", "x_lower": walls, "x_upper": walls,
                          "y_lower": walls, "y_upper": walls},
              effects={"pressure": {}, "gravity": {"g": [0.0, -0.05]}, "core": {"epsilon": 1.0, "sigma": 1.0}})
    d["initial"]["origin"] = [0.3, 0.3]  # the lowest row sits inside the self-image core range
    r = solver.run(load_scene(d), progress=False)
    assert r.series["mirror_energy"][0] > 0
    assert _drift(r, "total_energy") < 1e-6


def test_damping_removes_energy_monotonically():
    d = fluid(n=10, dt=0.02, steps=300, effects={"pressure": {}, "damping": {"tau": 1.0}})
    r = solver.run(load_scene(d), progress=False)
    total = np.array(r.series["total_energy"])
    assert (np.diff(total) < 0).all()


@pytest.mark.parametrize("dim,n", [(1, 40), (3, 6)])
def test_energy_in_one_and_three_dimensions(dim, n):
    d = fluid(n=n, eos="ideal_gas", dt=0.02, steps=500, effects={"pressure": {}, "viscosity": {"eta": 0.1}})
    L = float(n) if dim == 3 else float(n)
    d["domain"] = {"dimension": dim, "lower": [0.0] * dim, "upper": [L] * dim}
    d["boundaries"] = {"xyz"[a]: "periodic" for a in range(dim)}
    d["initial"]["counts"] = [n] * dim
    d["resolution"]["h"] = 2.5 if dim == 3 else 3.0
    r = solver.run(load_scene(d), progress=False)
    assert r.series["neighbours"][0] > 0
    assert _drift(r, "total_energy") < 1e-6


def test_continuity_density_tracks_the_summation_density():
    """rho_dot = sum_j m_j v_ij . grad_i w_ij is the exact time derivative of the summed density [book 3.7]:
    integrated with RK4 the two stay together to the integration error."""
    a = load_scene(fluid(n=10, steps=100, dt=0.01))
    b = load_scene(fluid(n=10, steps=100, dt=0.01), overrides=["resolution.density=continuity"])
    ra, rb = solver.run(a, progress=False), solver.run(b, progress=False)
    from spam.solver import initial_state

    _, _, rates = initial_state(b)
    rho_cont = rb.state[:, rates.col_rho]
    rho_there = rates.evaluate(rb.state, 1.0, summed_density=True)["rho"]  # summed at the same positions
    assert np.abs(rho_cont - rho_there).max() < 1e-8
    assert np.abs(rho_cont - rho_cont.mean()).max() > 1e-3  # the density did change
    assert np.abs(ra.state[:, :2] - rb.state[:, :2]).max() < 1e-6
