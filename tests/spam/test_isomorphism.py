"""SPAM with P = rho^2/2 is molecular dynamics with the pair potential w [book 3.11, 7.2; SPEC A.11.1]."""

import numpy as np

from comparisons.solvers import load_scene
from spam import md, solver
from tests.spam.scenes import fluid


def test_lucy_fluid_trajectories_equal_md_to_1e12():
    spam_scene = load_scene(fluid(n=10, eos="polytropic", dt=0.02, steps=1000))
    md_dict = fluid(n=10, dt=0.02, steps=1000)
    md_dict["scene"]["solver"] = "md"
    for key in ("resolution", "effects"):
        md_dict.pop(key)
    md_dict["material"] = {"mass": 1.0}
    md_dict["potential"] = {"kind": "kernel", "kernel": "lucy", "h": 3.0, "epsilon": 1.0}
    md_scene = load_scene(md_dict)
    a = solver.run(spam_scene, progress=False)
    b = md.run(md_scene, progress=False)
    assert a.state.shape == b.state.shape == (100, 4)
    moved = np.abs(a.state[:, :2] - solver.initial_state(spam_scene)[0][:, :2]).max()
    assert moved > 0.5  # the particles did go somewhere in 1000 steps
    assert np.abs(a.state - b.state).max() < 1e-12
    # energies: SPAM internal energy sum rho_i/2 = MD pair energy + N w(0)/2 (the self term)
    w0 = 5 / (9 * np.pi)
    assert abs(a.final["total_energy"] - (b.final["total_energy"] + 100 * w0 / 2)) < 1e-9
