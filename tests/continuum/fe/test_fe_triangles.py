"""Linear triangles (resolution.element = "tri"): counter-clockwise nodes, the Courant step, and the book 9.2 bar."""

import math
from pathlib import Path

import numpy as np
import pytest

from continuum.fe import solver
from comparisons.solvers import load_scene

TENSION = Path(__file__).resolve().parents[3] / "data" / "scenes" / "book-9.2-fe-tension.toml"
SMALL_STRAIN = ["output.snapshots=0", "output.render=false", "output.observations=40", "time.t_end=384.0",
                "boundaries.end_speed=7.5e-4", "boundaries.ramp_time=64.0", "resolution.nx=32", "resolution.ny=8"]


def test_triangle_step_is_the_courant_estimate():
    """Box of 8 x 2 cells of 12 x 12, two right triangles each: l_e = area / longest edge = 72 / (12 sqrt 2),
    c = sqrt(lambda + 2 eta) = sqrt 3, dt = courant l_e / c; the tapered bar's nodes are counter-clockwise too."""
    bodies = {shape: solver.build_body(load_scene(TENSION, ["resolution.nx=8", "resolution.ny=2",
                                                             "resolution.element=tri", f"initial.shape={shape}"]))
              for shape in ("box", "tapered_bar")}
    for shape, body in bodies.items():
        assert np.all(body.area0_e > 0), shape
        assert body.dt > 0, shape
    assert bodies["box"].dt == pytest.approx(0.9 * 72.0 / math.hypot(12.0, 12.0) / math.sqrt(3.0), rel=1e-12)


def test_triangle_and_quad_bars_agree_at_small_strain():
    """Tapered bar pulled at 10x the book rate to strain 0.0055, still elastic (book 9.2): energy closes to 1e-3
    (measured 3e-4), and the triangle and quad bars' slopes d sigma_eng / d strain on 32 x 8 cells agree to 1 %
    (measured 2.794 and 2.796)."""
    slopes = {}
    for element in ("quad", "tri"):
        r = solver.run(load_scene(TENSION, SMALL_STRAIN + [f"resolution.element={element}"]), out_dir=None,
                       progress=False)
        assert r.final["energy_error_relative"] < 1e-3, element
        assert r.final["plastic_strain_max"] == 0.0, element
        eps, stress = r.array("strain"), r.array("engineering_stress")
        pulled = eps > 0.001
        slopes[element] = np.polyfit(eps[pulled], stress[pulled], 1)[0]
    assert slopes["tri"] == pytest.approx(slopes["quad"], rel=0.01)
