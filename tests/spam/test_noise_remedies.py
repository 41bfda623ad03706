"""The remedies against particle noise as units: what each conserves, what it removes, what it costs nothing
when it is not listed (spam/pair_forms.py, spam/effects/particle_shifting.py, spam/remedies.py)."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import solver
from spam.remedies import remedy_overrides, remedy_settings
from tests.spam.scenes import fluid

VISCOUS = {"viscosity": {"nu": 0.3, "form": "pair"}}
CONDUCTING = {"heat_conduction": {"D_T": 0.3, "form": "pair"}}


def _rates(effects, n=10, **kw):
    y, model, rates = solver.initial_state(load_scene(fluid(n=n, effects=effects, **kw)))
    return y, model, rates


def test_pair_viscosity_and_conduction_conserve_momentum_and_energy_to_round_off():
    """Equal and opposite pair forces and heat; viscous work becomes heat: d/dt (sum m v) = 0 and
    d/dt (sum m v^2/2 + m e) = 0 for any state (no pressure, so only these terms act)."""
    y, model, rates = _rates({**VISCOUS, **CONDUCTING})
    y[:, 4] += 0.2 * np.sin(y[:, 0])  # a temperature contrast
    dy = rates(y, 0.0)
    m = model.mass
    v, a, e_dot = y[:, 2:4], dy[:, 2:4], dy[:, 4]
    assert np.abs(a).max() > 1e-3 and np.abs(e_dot).max() > 1e-3
    assert np.abs((m[:, None] * a).sum(axis=0)).max() < 1e-14
    assert abs(float((m * ((v * a).sum(axis=1) + e_dot)).sum())) < 1e-14


@pytest.mark.parametrize("form", ["gradient", "pair"])
def test_viscosity_forms_agree_on_a_smooth_flow(form):
    """Both forms approximate eta lap v + (lambda + eta) grad div v [book 2.5] (lambda = -eta in 2D): on a
    regular lattice and a smooth shear mode u_x = sin(k y) both give -nu k^2 u_x to the kernel's
    second-order error."""
    n = 32
    d = fluid(n=n, effects={"viscosity": {"nu": 1.0, "form": form}}, displacement=0.0, velocity="zero",
              eos="isothermal")
    y, model, rates = solver.initial_state(load_scene(d))
    k = 2 * np.pi / n
    y[:, 2] = np.sin(k * y[:, 1])
    a = rates(y, 0.0)[:, 2]
    ratio = float((a * y[:, 2]).sum() / (y[:, 2] ** 2).sum()) / (-k * k)
    assert ratio == pytest.approx(1.0, abs=0.05)


def test_difference_pressure_feels_no_uniform_pressure_on_a_disordered_arrangement():
    """A uniform pressure pushes nothing in the difference form, whatever the arrangement; the book's symmetric
    form pushes by P sum_j V_j grad w_ij, the zeroth-moment error that drives particle noise [book 3.9]."""
    from spam import passes
    from spam.pair_forms import pair_forms

    y, model, rates = _rates({"pressure": {}}, eos="isothermal", displacement=0.3)
    f = rates.evaluate(y, 0.0)
    x, v, rho, m = f["x"], f["v"], f["rho"], model.mass
    nb, count = rates.cells.build(x, x.shape[0])
    args = (model.kernel, model.norm, model.h, rates.periodic, rates.length)
    P = np.full(rho.size, 1.0)
    e0, e1 = np.zeros(0), np.zeros((0, 0))
    a_symmetric, e_symmetric = np.empty_like(v), np.empty(rho.size)
    passes.forces((x, v, m, rho, -P / rho**2, np.zeros((0, 0, 0)), e1, f["sound"]), (nb, count), args, 0.0,
                  (0.0, 0.0, 0.0, 1.0, np.zeros(0, dtype=np.bool_), e0, 4.0, 1.0), a_symmetric, e_symmetric, e0, e0,
                  np.zeros((0, 0, 0)))
    a_difference, e_difference = np.zeros_like(v), np.zeros(rho.size)
    pair_forms((x, v, e0, m, rho), (P, np.zeros((0, 0, 0)), False, e0, e0, e0, (-1, 0.0)), (nb, count), args, 0.0,
               np.zeros(0, dtype=np.int64), a_difference, e_difference, e1, e1)
    assert np.abs(a_symmetric).max() > 0.02
    assert np.abs(a_difference).max() == 0.0


def test_hydrostatic_images_continue_the_pressure_through_the_wall():
    """P_image = P_twin + rho_twin g . (x_image - x_twin) [Adami, Hu and Adams 2012], deeper images at higher
    pressure. (That the right-hand side uses them is pinned end to end by the rest state of test_verify.py: with
    the images of the state, the difference pressure's wall heat is off by 10-216 %.)"""
    from comparisons.verify.flows import FLOWS

    scene = FLOWS["rest-state"].scene(12, 3.0, "hydrostatic-images", "dynamic")
    y, model, rates = solver.initial_state(scene)
    f = rates.evaluate(y, 0.0)
    assert model.effect("pressure").hydrostatic_images
    ghosts = rates.ghosts
    # rebuild the extended pressure as rates does and check one image against the formula
    x = f["x"]
    gx = ghosts.build(x, 0.0)
    P = ghosts.hydrostatic_pressure(f["P"], f["rho"], x, gx, model.gravity)
    j = int(np.argmin(gx[:, 1]))  # an image below the floor
    twin = ghosts.twin[j]
    expected = f["P"][twin] + f["rho"][twin] * model.gravity[1] * (gx[j, 1] - x[twin, 1])
    assert P[x.shape[0] + j] == pytest.approx(expected, rel=1e-14)
    assert P[x.shape[0] + j] > f["P"][twin]  # deeper is higher pressure


def test_shifting_evens_out_a_disordered_arrangement():
    """With only the shifting velocity acting, a jittered lattice relaxes: the spread of the summed density falls
    (the particles move down the concentration gradient)."""
    d = fluid(n=16, effects={"particle_shifting": {"coefficient": 0.5}}, eos="isothermal", velocity="zero",
              displacement=0.3, dt=0.3, steps=20)
    scene = load_scene(d)
    y0, _, rates = solver.initial_state(scene)
    spread0 = rates.evaluate(y0, 0.0)["rho"].std()
    result = solver.run(scene, progress=False)
    spread = result.rates.evaluate(result.state, 0.0)["rho"].std()
    assert spread < 0.6 * spread0
    assert result.counters["passes"]["shifting"] == result.counters["passes"]["evaluations"]
    assert "forces" not in result.counters["passes"]  # no term of the book's forms: the pass is not run


def test_unlisted_remedies_cost_nothing():
    """The book's scheme runs no pair-form or shifting pass; the pair viscosity needs no gradient pass; with the
    difference pressure as well, the book's force pass is not run."""
    r = solver.run(load_scene(fluid(n=8, steps=4, effects={"pressure": {}, "viscosity": {"nu": 0.25}})),
                   progress=False)
    assert "pair_forms" not in r.counters["passes"] and "shifting" not in r.counters["passes"]
    r = solver.run(load_scene(fluid(n=8, steps=4, effects={"pressure": {}, **VISCOUS})), progress=False)
    assert "gradients" not in r.counters["passes"]  # the pair form needs no velocity gradient
    assert r.counters["passes"]["pair_forms"] == r.counters["passes"]["forces"]
    r = solver.run(load_scene(fluid(n=8, steps=4, effects={"pressure": {"form": "difference"}, **VISCOUS})),
                   progress=False)
    assert r.counters["passes"]["pair_forms"] == r.counters["passes"]["evaluations"]
    assert "forces" not in r.counters["passes"]  # every term of the book's forms is zero: not run


def test_remedy_names_compose_and_touch_only_listed_effects():
    assert remedy_settings("recommended") == {"effects.pressure.form": "difference",
                                              "effects.viscosity.form": "pair",
                                              "effects.heat_conduction.form": "pair",
                                              "effects.pressure.images": "hydrostatic"}
    assert remedy_settings("pair-viscosity+shifting")["effects.particle_shifting"] == {}
    # a scene without conduction gets no conduction option
    assert remedy_overrides("pair-viscosity", ["pressure", "viscosity"]) == ['effects.viscosity.form="pair"']
    with pytest.raises(ValueError, match="'nonsense' is not one of"):
        remedy_settings("recommended+nonsense")


def test_difference_pressure_is_minus_the_pressure_gradient_over_density():
    """On a regular lattice and a smooth pressure P = 1 + eps sin(k x), the difference force is -grad P / rho to
    the kernel's second-order error [Monaghan 1992], and its work term is zero for a fluid at rest."""
    from spam.pair_forms import pair_forms

    n = 32
    y, model, rates = _rates({"pressure": {"form": "difference"}}, n=n, eos="isothermal", displacement=0.0,
                             velocity="zero")
    f = rates.evaluate(y, 0.0)
    x, rho, m = f["x"], f["rho"], model.mass
    nb, count = rates.cells.build(x, x.shape[0])
    k, eps = 2 * np.pi / n, 0.01
    P = 1.0 + eps * np.sin(k * x[:, 0])
    e0, e1 = np.zeros(0), np.zeros((0, 0))
    acc, e_dot = np.zeros_like(x), np.zeros(rho.size)
    pair_forms((x, np.zeros_like(x), e0, m, rho), (P, np.zeros((0, 0, 0)), False, e0, e0, e0, (-1, 0.0)), (nb, count),
               (model.kernel, model.norm, model.h, rates.periodic, rates.length), 0.0, np.zeros(0, dtype=np.int64),
               acc, e_dot, e1, e1)
    expected = -eps * k * np.cos(k * x[:, 0]) / rho
    assert np.abs(acc[:, 0] - expected).max() < 0.025 * eps * k  # measured 1.7 % at k h = 0.59
    assert np.abs(acc[:, 1]).max() < 1e-12 and np.abs(e_dot).max() == 0.0


def _difference_force(rates, model, f, P, v, correction, conservative=False):
    from spam.pair_forms import pair_forms

    x, rho = f["x"], f["rho"]
    nb, count = rates.cells.build(x, x.shape[0])
    e0, e1 = np.zeros(0), np.zeros((0, 0))
    acc, e_dot = np.zeros_like(x), np.zeros(rho.size)
    pair_forms((x, v, e0, model.mass, rho), (P, correction, conservative, e0, e0, e0, (-1, 0.0)), (nb, count),
               (model.kernel, model.norm, model.h, rates.periodic, rates.length), 0.0, np.zeros(0, dtype=np.int64),
               acc, e_dot, e1, e1)
    return acc, e_dot


def test_kernel_gradient_correction_makes_a_linear_pressure_exact_on_a_disordered_arrangement():
    """On a disordered arrangement the difference force carries the first-moment error (M_i - I) grad P, which
    does not shrink with N at fixed h/dx; with L_i = M_i^-1 [Bonet and Lok 1999] a linear (hydrostatic) pressure
    pushes exactly -grad P / rho and a uniform expansion v = x does exactly the work de/dt = -(P/rho) div v; a
    smooth periodic pressure is pushed to about the lattice's second-order error (1.7 % at k h = 0.59)."""
    from spam.gradient_correction import correction_matrices, kernel_moments

    n = 32
    y, model, rates = _rates({"pressure": {"form": "difference", "correction": "kernel"}}, n=n, eos="isothermal",
                             displacement=0.25, velocity="zero")
    f = rates.evaluate(y, 0.0)
    x, rho = f["x"], f["rho"]
    nb, count = rates.cells.build(x, x.shape[0])
    first, L = np.empty((x.shape[0], 2, 2)), np.empty((x.shape[0], 2, 2))
    kernel_moments(x, model.mass, rho, (nb, count), (model.kernel, model.norm, model.h, rates.periodic, rates.length),
                   np.zeros((0, 0)), first)
    correction_matrices(first, L)
    none = np.zeros((0, 0, 0))
    centre = x - x.mean(axis=0)
    inner = np.abs(centre).max(axis=1) < n / 2 - model.h  # neighbourhoods that do not cross the periodic seam
    g = 0.02
    for name, correction in (("plain", none), ("corrected", L)):
        acc, _ = _difference_force(rates, model, f, 1.0 + g * centre[:, 1], np.zeros_like(x), correction)
        error = np.abs(acc[inner, 1] * rho[inner] + g).max() / g
        assert error > 0.05 if name == "plain" else error < 1e-10
    _, e_dot = _difference_force(rates, model, f, np.ones(rho.size), centre, L)
    assert np.abs(e_dot[inner] * rho[inner] + 2.0).max() < 1e-10
    k, eps = 2 * np.pi / n, 0.01
    P = 1.0 + eps * np.sin(k * x[:, 0])
    expected = -eps * k * np.cos(k * x[:, 0]) / rho
    error = [np.abs(_difference_force(rates, model, f, P, np.zeros_like(x), c)[0][:, 0] - expected).max() / (eps * k)
             for c in (none, L)]
    assert error[0] > 0.1 and error[1] < 0.04  # measured 0.133 and 0.030


def test_moment_errors_vanish_on_a_lattice_and_fall_with_h_on_a_disordered_one():
    """The arrangement's kernel-moment errors (spam.diagnostics.moment_errors): zero zeroth moment and a first
    moment within the lattice sum's error of the identity on a square lattice; for a fixed disorder (random
    displacements of 0.2 dx) both fall as h/dx grows, the first at about second order in dx/h (measured 0.154,
    0.065, 0.035, 0.021 at h/dx = 2, 3, 4, 5): the joint limit's cure, which a fixed h/dx never reaches."""
    from comparisons.convergence import observed_order
    from spam.diagnostics import moment_errors

    def errors(h, displacement):
        y, _, rates = _rates({"pressure": {}}, n=24, h=h, displacement=displacement, eos="isothermal",
                             velocity="zero")
        return moment_errors(rates, y, 0.0)

    lattice = errors(3.0, 0.0)
    assert lattice["zeroth_moment"] < 1e-14 and lattice["first_moment"] < 0.005  # measured 0.0030
    hs = [2.0, 3.0, 4.0, 5.0]
    first = [errors(h, 0.2)["first_moment"] for h in hs]
    assert all(a > b for a, b in zip(first, first[1:])) and first[1] > 10 * lattice["first_moment"]
    fit = observed_order(hs, first)
    assert 1.6 < fit["order"] < 2.6


def test_gradient_correction_is_computed_only_when_listed_and_only_for_the_difference_form():
    """Simulate only what the scene calls for: no moments, no correction matrices without the key; the
    correction of the symmetric form is refused with the key, the value and what it needs."""
    from spam.core.scene.schema import SceneError

    for correction, calls in (("none", 0), ("kernel", 1)):
        y, _, rates = _rates({"pressure": {"form": "difference", "correction": correction}})
        rates(y, 0.0)
        assert rates.calls["gradient_correction"] == calls
        assert ("correction" in rates.allocated) == bool(calls)
    with pytest.raises(SceneError, match="'effects.pressure.correction' = 'kernel'.*needs effects.pressure.form"):
        load_scene(fluid(effects={"pressure": {"correction": "kernel"}}))


@pytest.mark.parametrize("energy", ["galilean", "conservative"])
def test_difference_pressure_work_conserves_energy_only_in_its_adjoint_form(energy):
    """With the difference force, the Galilean-invariant work -(P/rho) sum_j V_j v_ji . grad w leaves the total
    energy open by about P v . sum_j V_j grad w on a disordered arrangement; its adjoint -(P/rho) sum_j V_j
    (v_i + v_j) . grad w closes it to round-off (spam/pair_forms.py)."""
    y, model, rates = _rates({"pressure": {"form": "difference", "energy": energy}}, displacement=0.3)
    dy = rates(y, 0.0)
    m, v, a, e_dot = model.mass, y[:, 2:4], dy[:, 2:4], dy[:, 4]
    power = float((m * ((v * a).sum(axis=1) + e_dot)).sum())
    scale = float((m * np.abs(e_dot)).sum())
    assert abs(power) / scale < 1e-14 if energy == "conservative" else abs(power) / scale > 1e-3


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_correction_matrices_are_the_inverse_moments_or_the_identity_where_singular(dim):
    from spam.gradient_correction import SINGULAR, correction_matrices

    rng = np.random.default_rng(1)
    M = np.eye(dim)[None] + 0.3 * rng.standard_normal((200, dim, dim))
    M[0] = 0.5 * SINGULAR ** (1.0 / dim) * np.eye(dim)  # nearly singular: keeps the uncorrected gradient
    L = np.empty_like(M)
    correction_matrices(M, L)
    ok = np.abs(np.linalg.det(M)) >= SINGULAR
    assert not ok[0] and ok.sum() > 100
    assert np.abs(L[ok] - np.linalg.inv(M[ok])).max() < 1e-12
    assert np.array_equal(L[~ok], np.broadcast_to(np.eye(dim), L[~ok].shape))


def test_shifting_keeps_a_stirred_arrangement_ordered():
    """A lattice stirred by random velocities (Mach ~0.2) is disordered within ten time units: its first-moment
    error |M - I| grows from the lattice's 0.003 to 0.18 under the difference pressure and pair viscosity; with
    particle shifting on top it stays at a third of that (measured 0.067). That is what lets the Rayleigh-Benard
    comparison meet the grid (README, "Kept ordered")."""
    from spam.diagnostics import moment_errors

    ends = []
    for shifting in (False, True):
        effects = {"pressure": {"form": "difference"}, "viscosity": {"nu": 0.1, "form": "pair"}}
        if shifting:
            effects["particle_shifting"] = {}
        result = solver.run(load_scene(fluid(n=16, effects=effects, displacement=0.0, dt=0.05, steps=200)),
                            progress=False)
        ends.append(moment_errors(result.rates, result.state, 10.0)["first_moment"])
    assert ends[0] > 0.12 and ends[1] < 0.5 * ends[0]


def test_shepard_density_keeps_a_lattice_and_evens_out_a_disordered_arrangement():
    """resolution.density = "normalised": rho_i = sum_j m_j w_ij / sum_j V_j w_ij (spam/passes.py:density) is the
    plain sum on a lattice, and on a jittered lattice of true density 1 (unit mass per unit cell) its
    particle-to-particle spread is about half the plain sum's."""
    def rho(displacement, density):
        y, _, rates = _rates({"pressure": {}}, n=24, displacement=displacement, eos="isothermal", velocity="zero",
                             resolution={"density": density})
        return rates.evaluate(y, 0.0)["rho"]

    assert np.abs(rho(0.0, "normalised") - rho(0.0, "summation")).max() < 1e-14
    summed, normalised = rho(0.2, "summation"), rho(0.2, "normalised")
    assert normalised.std() < 0.65 * summed.std()  # measured 0.0182 against 0.0337


def test_density_kernel_sums_the_density_with_its_own_weight():
    """resolution.density_kernel: the density is the sum with that weight (spam.interpolation), the forces keep
    the scene's kernel."""
    from spam.interpolation import summation_density
    from spam.kernels import KERNELS, Kernel

    y, model, rates = _rates({"pressure": {}}, n=12, eos="isothermal",
                             resolution={"density_kernel": "wendland_c4"})
    rho = rates.evaluate(y, 0.0)["rho"]
    box = {"lower": [0.0, 0.0], "upper": [12.0, 12.0], "periodic": np.array([True, True])}
    wendland = summation_density(y[:, :2], Kernel("wendland_c4", 2, 3.0), **box)
    lucy = summation_density(y[:, :2], Kernel("lucy", 2, 3.0), **box)
    assert np.abs(rho - wendland).max() < 1e-13 and np.abs(rho - lucy).max() > 1e-4
    assert model.kernel == KERNELS["lucy"]


@pytest.mark.parametrize("term", ["transport", "shifting"])
def test_a_term_with_its_own_weight_changes_only_that_term(term):
    """resolution.<term>_kernel: the pair viscosity and conduction, or the shifting, with Wendland's C4 while the
    rest keeps Lucy's. Its part of the rates is that of Wendland's kernel for the forces on Lucy's density sum;
    the other parts are Lucy's."""
    effects = {**VISCOUS, **CONDUCTING} if term == "transport" else \
        {"particle_shifting": {"coefficient": 0.5, "convective_correction": False}, "pressure": {}}

    def rate(resolution):  # random velocities and a temperature contrast for the transport, none for the shift
        y, _, rates = _rates(effects, n=12, displacement=0.2, resolution=resolution,
                             velocity="random" if term == "transport" else "zero")
        y[:, 4] += 0.2 * np.sin(y[:, 0])
        return rates(y, 0.0)

    mixed, lucy = rate({f"{term}_kernel": "wendland_c4"}), rate({})
    wendland = rate({"kernel": "wendland_c4", "density_kernel": "lucy"})
    own = slice(2, None) if term == "transport" else slice(0, 2)  # the velocity and energy rates, or the shift
    other = slice(0, 2) if term == "transport" else slice(2, None)
    assert np.abs(mixed[:, own] - wendland[:, own]).max() < 1e-12
    assert np.abs(mixed[:, own] - lucy[:, own]).max() > 1e-4
    assert np.abs(mixed[:, other] - lucy[:, other]).max() < 1e-12


def test_shifting_speed_is_the_shift_over_the_flow_speed():
    """spam.diagnostics.shifting_speed: NaN without shifting; with it, the RMS of the position rate less the
    velocity over the RMS velocity, which grows with the shifting coefficient on the same arrangement."""
    from spam.diagnostics import shifting_speed

    def speed(effects):
        y, _, rates = _rates(effects, n=12, displacement=0.2)
        return shifting_speed(rates, y, 0.0)

    assert np.isnan(speed({"pressure": {}}))
    weak, strong = (speed({"pressure": {}, "particle_shifting": {"coefficient": c}}) for c in (0.1, 0.2))
    assert 0.0 < weak and strong == pytest.approx(2.0 * weak, rel=1e-12)
