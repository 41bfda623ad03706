"""The shipped chapter-9 scenes: energy balance closure, book regimes, and mesh convergence (issue 4)."""

import math
from pathlib import Path

import numpy as np
import pytest

from continuum.fe import solver
from continuum.fe.mesh import discretise, rectangle
from continuum.fe.model import Body, Material
from comparisons.solvers import load_scene

SCENES = Path(__file__).resolve().parents[3] / "data" / "scenes"
TENSION = SCENES / "book-9.2-fe-tension.toml"
PENETRATION = SCENES / "book-9.10-fe-penetration.toml"
FAST_TENSION = ["output.snapshots=0", "output.render=false", "output.observations=100", "time.t_end=1280.0",
                "boundaries.end_speed=3.75e-3", "boundaries.ramp_time=13.0"]


def run(path, overrides):
    return solver.run(load_scene(path, overrides), out_dir=None, progress=False)


def test_tension_energy_balance_closes_and_neck_forms():
    r = run(TENSION, FAST_TENSION + ["resolution.nx=32", "resolution.ny=8"])
    assert r.final["energy_error_relative"] < 0.01
    assert r.final["strain"] == pytest.approx(0.1, rel=0.02)
    assert r.final["neck_width"] < 0.9 * r.array("neck_width")[0]  # necking at the taper minimum


@pytest.mark.parametrize("speed, perforates", [(0.25, False), (0.5, True)])
def test_penetration_regimes_and_energy_balance(speed, perforates):
    """Book 9.10: the ball at 0.25 leaves a dent, at 0.5 it perforates; energy closes within 1 %."""
    r = run(PENETRATION, ["resolution.nx=60", "resolution.ny=6", "output.snapshots=0", "output.render=false",
                          "output.observations=100", "time.t_end=160.0", f"projectile.velocity=[0.0, {-speed}]"])
    assert r.final["energy_error_relative"] < 0.01
    assert bool(r.final["perforated"]) is perforates
    assert r.final["max_deflection"] > 0.5
    ball = load_scene(PENETRATION).projectile
    momentum_ball = ball.density * math.pi * ball.radius ** 2 * r.array("ball_vy")
    assert abs(momentum_ball[-1]) < abs(momentum_ball[0])  # the plate took momentum


def observed_order(values, ratio=2.0):
    """Richardson order from three results on meshes refined by `ratio`."""
    a, b, c = values
    return math.log(abs((a - b) / (b - c))) / math.log(ratio)


def fundamental_frequency(nx):
    """Free-free elastic bar, first longitudinal mode u ~ cos(pi x / L): quarter period from the end velocity."""
    length = 8.0
    mesh = rectangle([0, -0.25], [length, 0.25], nx, max(1, nx // 16))
    x0 = mesh.p[0]
    velocity = np.column_stack([1e-4 * np.cos(np.pi * x0 / length), np.zeros_like(x0)])
    body = Body(discretise(mesh), Material(), courant=0.5, velocity=velocity)
    end = np.flatnonzero(np.isclose(x0, 0.0))
    previous = (0.0, body.v[end, 0].mean())
    while True:
        body.advance()
        now = (body.time - 0.5 * body.dt, body.v[end, 0].mean())
        if now[1] <= 0.0:
            t0 = previous[0] + previous[1] * (now[0] - previous[0]) / (previous[1] - now[1])
            return math.pi / (2.0 * t0)
        previous = now


def test_bar_frequency_converges_at_second_order():
    """Fast CI variant of the mesh study: lumped-mass bilinear elements converge at order 2."""
    omegas = [fundamental_frequency(nx) for nx in (16, 32, 64)]
    assert 1.7 < observed_order(omegas) < 2.3
    assert omegas[-1] == pytest.approx(math.pi * math.sqrt(8.0 / 3.0) / 8.0, rel=0.01)  # bar speed sqrt(E_2D)


@pytest.mark.slow
def test_tension_stress_strain_converges_before_necking():
    """Stress-strain curve before necking on 24x6, 48x12, 96x24 (pull 10x the book rate, to strain 0.05).

    Measured (NUMBA 1 thread, ~40 s): elastic slope 2.79073, 2.78891, 2.78871 (order 3.2); engineering flow stress
    over strain 0.015-0.03: 0.024611, 0.024487, 0.024409 (order 0.66, the plastic zone at the taper is resolved
    only to first order or less).
    """
    slope, flow = [], []
    for nx in (24, 48, 96):
        r = run(TENSION, ["output.snapshots=0", "output.render=false", "output.observations=400", "time.t_end=3200.0",
                          "boundaries.end_speed=7.5e-4", "boundaries.ramp_time=64.0",
                          f"resolution.nx={nx}", f"resolution.ny={nx // 4}"])
        eps, stress = r.array("strain"), r.array("engineering_stress")
        elastic = (eps > 0.001) & (eps < 0.006)
        slope.append(np.polyfit(eps[elastic], stress[elastic], 1)[0])
        flow.append(stress[(eps > 0.015) & (eps < 0.03)].mean())
    assert observed_order(slope) > 1.5, slope
    assert observed_order(flow) > 0.3, flow
    assert flow[-1] == pytest.approx(0.025, rel=0.03)  # book 9.2: sigma_xx -> Y = 0.025


@pytest.mark.slow
def test_penetration_residual_velocity_converges():
    """Residual ball velocity at 0.5 on 60x6, 120x12, 240x24: the differences shrink (observed order > 0.5)."""
    values = []
    for nx in (60, 120, 240):
        r = run(PENETRATION, [f"resolution.nx={nx}", f"resolution.ny={nx // 10}", "output.snapshots=0",
                              "output.render=false", "time.t_end=160.0"])
        assert r.final["perforated"]
        values.append(r.final["residual_velocity"])
    assert observed_order(values) > 0.5, values
