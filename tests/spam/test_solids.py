"""SPAM solid effects [book 8.6, 9.7, 9.13]: the elastic stress deviator with the Jaumann rotation, perfectly plastic
radial return (the rule shared with the finite elements) and tensile failure."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.core.solids.plasticity import SHEAR, yield_ratio

ELASTIC = {
    "scene": {"name": "elastic", "solver": "spam"},
    "domain": {"lower": [0.0, 0.0], "upper": [32.0, 32.0]},
    "boundaries": {"x": "periodic", "y": "periodic"},
    "material": {"eos": "embedded_atom"},
    "initial": {"lattice": "square", "counts": [32, 32], "spacing": 1.0},
    "resolution": {"h": 3.0},
    "time": {"dt": 0.05, "t_end": 12.0},
    "output": {"every": 4},
    "effects": {"pressure": {}, "elasticity": {"shear_modulus": 0.5}, "jaumann": {}},
}


def _scene(patch=None, **sections):
    return load_scene({**ELASTIC, **sections}, patch or [])


def test_shear_wave_travels_at_the_shear_sound_speed():
    """A standing shear wave v_x = A sin(k y) in the stress-free lattice oscillates at omega = k sqrt(eta/rho):
    KE = KE_0 cos^2(omega t) to 3 % in omega (SPAM gradients carry the lattice-sum factor), and the total energy
    (kinetic + EOS + stored shear energy) stays constant to 1e-7."""
    scene = _scene()
    k = 2 * np.pi / 32.0

    def start(sc):
        y, model, rates = solver.initial_state(sc)
        y[:, 2] = 1e-3 * np.sin(k * y[:, 1])
        return y, model, rates

    r = solver.run(scene, progress=False, state_factory=start)
    t, ke = np.array(r.series["time"]), np.array(r.series["kinetic_energy"])
    early = t < 9.0
    omega = np.arccos(np.sqrt(ke[early] / ke[0]))[1:] / t[early][1:]
    assert np.mean(omega) == pytest.approx(k * np.sqrt(0.5), rel=0.03)
    total = np.array(r.series["total_energy"])
    assert np.abs(total / total[0] - 1.0).max() < 1e-7


@pytest.mark.parametrize("jaumann", [True, False])
def test_jaumann_rotation_of_a_rigidly_rotating_body(jaumann):
    """Rigid rotation v = omega x r strains nothing: with the Jaumann term the deviator turns at omega,
    (d s_xx/dt, d s_xy/dt) = (-2 omega s_xy, 2 omega s_xx) [book 8.6], and the invariant s_xx^2 + s_xy^2 has
    zero rate; without it the stress stays fixed in the lab. Interior particles, to 2 % (lattice sums)."""
    effects = {"pressure": {}, "elasticity": {"shear_modulus": 0.5}}
    if jaumann:
        effects["jaumann"] = {}
    scene = _scene(boundaries={"x": "open", "y": "open"}, effects=effects)
    y, model, rates = solver.initial_state(scene)
    omega = 0.01
    r = y[:, :2] - 16.0
    y[:, 2], y[:, 3] = -omega * r[:, 1], omega * r[:, 0]
    s0 = np.array([0.01, 0.004])
    y[:, rates.col_s:rates.col_s + 2] = s0
    ds = rates(y, 0.0)[:, rates.col_s:rates.col_s + 2]
    interior = np.abs(r).max(axis=1) < 12.0
    expected = np.array([-2 * omega * s0[1], 2 * omega * s0[0]]) if jaumann else np.zeros(2)
    assert np.abs(ds[interior] - expected).max() < 0.02 * 2 * omega * np.hypot(*s0)
    invariant_rate = 2 * (s0[0] * ds[interior, 0] + s0[1] * ds[interior, 1])
    assert np.abs(invariant_rate).max() < 0.02 * 4 * omega * (s0 ** 2).sum()


def test_radial_return_lands_on_the_yield_surface():
    """After a step every deviator outside the yield surface is scaled back onto it (ratio 1 to 1e-12, direction
    kept); those inside are untouched [book 9.7; convention (b), SPEC A.17.4]."""
    scene = _scene(patch=["effects.plasticity.yield_stress=0.01"])
    y, model, rates = solver.initial_state(scene)
    rng = np.random.default_rng(3)
    s = rng.normal(0.0, 0.01, (model.n, 2))
    y[:, rates.col_s:rates.col_s + 2] = s
    out = rates.post_step(y.copy(), 0.0)[:, rates.col_s:rates.col_s + 2]
    ratio = np.array([yield_ratio(a, -a, b, 0.0, 0.01, SHEAR) for a, b in s])
    after = np.array([yield_ratio(a, -a, b, 0.0, 0.01, SHEAR) for a, b in out])
    outside = ratio > 1.0
    assert outside.sum() > 100 and (~outside).sum() > 100
    assert np.abs(after[outside] - 1.0).max() < 1e-12
    assert np.allclose(out[outside] * ratio[outside, None], s[outside], rtol=1e-12)
    assert np.array_equal(out[~outside], s[~outside])


def test_tensile_failure_unloads_and_resets():
    """A lattice stretched 10 % (mean stress -P = 0.12) past sigma_tensile = 0.05: every particle fails, carries no
    stress (no force), and after the step its deviator is zero and its continuity density back at rho0 [book 9.13]."""
    scene = _scene(patch=["effects.tensile_failure.stress=0.05", "resolution.density=continuity",
                                    "initial.spacing=1.1", "domain.upper=[35.2, 35.2]"])
    y, model, rates = solver.initial_state(scene)
    y[:, rates.col_s:rates.col_s + 2] = [0.02, 0.01]
    fields = rates.evaluate(y, 0.0)
    assert rates.failed.all() and -fields["P"].max() > 0.1
    assert np.abs(fields["dy"][:, 2:4]).max() < 1e-12
    after = rates.post_step(y.copy(), 0.0)
    assert np.all(after[:, rates.col_s:rates.col_s + 2] == 0.0)
    assert np.all(after[:, rates.col_rho] == 1.0)


def test_torque_correction_restores_angular_momentum():
    """Book 8.9, Fig. 8.8: an elastic disk of 202 particles spun rigidly (omega = 0.05) for 60 time units. The
    non-central SPAM pair forces lose 24 % of its angular momentum (to 3 % here); with the pairwise corrective
    torques the loss is below 1e-8. The price (a finding): the corrections' work raises the total energy by about
    half, where the uncorrected run keeps it to 1 %."""
    from spam.model import model_from_scene
    from spam.rates import Rates

    def run(extra):
        effects = {"pressure": {}, "elasticity": {"shear_modulus": 0.5}, "jaumann": {}, **extra}
        scene = _scene(domain={"lower": [-15.0, -15.0], "upper": [15.0, 15.0]},
                       boundaries={"x": "open", "y": "open"},
                       initial={"lattice": "triangular", "counts": [20, 24], "spacing": 1.0746,
                                "origin": [-10.7, -10.7]},
                       time={"dt": 0.05, "t_end": 60.0}, output={"every": 40}, effects=effects)

        def disk(sc):
            y, _, _ = solver.initial_state(sc)
            r = y[:, :2] - y[:, :2].mean(axis=0)
            keep = np.hypot(*r.T) < 8.0
            model = model_from_scene(sc, int(keep.sum()))
            y, r = y[keep], r[keep]
            y[:, 2], y[:, 3] = -0.05 * r[:, 1], 0.05 * r[:, 0]
            return y, model, Rates(model)

        s = solver.run(scene, progress=False, state_factory=disk).series
        return np.array(s["angular_momentum"]), np.array(s["total_energy"])

    L, E = run({})
    assert L[-1] / L[0] - 1.0 == pytest.approx(-0.24, abs=0.03)
    assert abs(E[-1] / E[0] - 1.0) < 0.01
    L, E = run({"torque_correction": {}})
    assert abs(L[-1] / L[0] - 1.0) < 1e-8
    assert 0.3 < E[-1] / E[0] - 1.0 < 0.7


@pytest.mark.parametrize("frame", ["lab", "stream"])
def test_damping_frames(frame):
    """Drag -v/tau in the lab frame, -(v - <v>)/tau relative to the local stream velocity [book 9.7]: a uniformly
    translating lattice is slowed by the first and untouched by the second (its <v> is v), while a particle
    moving against its neighbours is slowed by both."""
    scene = _scene(effects={"pressure": {}, "damping": {"tau": 10.0, "frame": frame}})
    y, model, rates = solver.initial_state(scene)
    y[:, 2] = 0.1
    y[0, 3] = 0.05
    acc = rates(y, 0.0)[:, 2:4]
    far = np.hypot(*(y[:, :2] - y[0, :2]).T) > 4.0
    expected = -0.1 / 10.0 if frame == "lab" else 0.0
    assert np.abs(acc[far, 0] - expected).max() < 1e-12
    assert acc[0, 1] < -1e-3
