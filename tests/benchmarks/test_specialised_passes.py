"""The speed-ups of spam.passes and spam.neighbours change no result: the specialised 2D loops give the general
loops' answers to the bit: the force loop for an isotropic and a tensor stress (accelerations and energy rates,
with and without heat flux and shear), the gradient pass (grad v, grad T, rho_dot, <v>), and the pair forms
(difference pressure plain, corrected and conservative, pair viscosity and conduction, own transport kernel),
and the kernel moments of the gradient correction and the shifting's concentration gradient."""

import numpy as np
import pytest

from spam import passes
from spam.effects.particle_shifting import _concentration_gradient_any_dim, concentration_gradient
from spam.gradient_correction import _kernel_moments_any_dim, kernel_moments
from spam.pair_forms import _pair_forms_any_dim, pair_forms
from spam.kernels import KERNELS, normalisation
from spam.neighbours import CellList, wrap

H = 2.7
L = np.array([21.0, 17.0])
PERIODIC = np.array([True, True])


def _setup(kernel, seed=3):
    """A random periodic arrangement, its table, summed densities and the pass geometry."""
    rng = np.random.default_rng(seed)
    n = 300
    x = wrap(rng.uniform(0.0, 1.0, (n, 2)) * L, np.zeros(2), PERIODIC, L)
    nb, count = CellList(2, H, [0.0, 0.0], L, PERIODIC).build(x, n)
    kind = KERNELS[kernel]
    geometry = (kind, normalisation(kind, 2, H), H, PERIODIC, L)
    mass = rng.uniform(0.5, 1.5, n)
    rho = np.empty(n)
    passes.density(x, mass, np.zeros(0), nb, count, geometry, rho)
    return rng, x, mass, rho, (nb, count), geometry


@pytest.mark.parametrize("kernel", ["lucy", "wendland_c4"])
@pytest.mark.parametrize("heat", [False, True])
@pytest.mark.parametrize("shear_rate", [0.0, 0.05])
@pytest.mark.parametrize("stress", ["isotropic", "tensor"])
def test_2d_force_loop_equals_general_loop(kernel, heat, shear_rate, stress):
    rng, x, mass, rho, table, geometry = _setup(kernel)
    n = len(x)
    v, q = rng.normal(0.0, 0.5, (n, 2)), rng.normal(0.0, 0.1, (n, 2))
    z1, z3 = np.zeros(0), np.zeros((0, 0, 0))
    s_iso = -(rho * rho / 2) / (rho * rho) if stress == "isotropic" else z1
    s_tensor = rng.normal(0.0, 0.3, (n, 2, 2)) if stress == "tensor" else z3
    q = q if heat else np.zeros((0, 0))

    def forces(virial):  # asking for the virial takes the general loop; its absence the specialised one
        acc, e_dot = np.empty((n, 2)), np.empty(n)
        passes.forces((x, v, mass, rho, s_iso, s_tensor, q, np.ones(n)), table, geometry, shear_rate,
                      (0.0, 0.0, 0.0, 1.0, np.zeros(0, dtype=np.bool_), z1, 4.0, 1.0), acc, e_dot, z1, z1, virial)
        return acc, e_dot

    acc_fast, e_dot_fast = forces(z3)
    acc_general, e_dot_general = forces(np.empty((n, 2, 2)))
    assert np.abs(acc_fast).max() > 1e-3 and np.abs(e_dot_fast).max() > 1e-4
    assert np.array_equal(acc_fast, acc_general)
    assert np.array_equal(e_dot_fast, e_dot_general)


SUN_LAW = (0.2, 4.0, 0.1)  # the clumping term of delta+-SPH's shift, with a w(dp) that makes it count


def _gradient_pass(gradient_pass, fields, table, geometry, shear_rate, every, law=SUN_LAW):
    """The gradient pass's outputs (grad v, grad T, rho_dot, <v>, first moments, grad C): every one, or grad T
    alone."""
    n = len(fields[0])
    out = (np.empty((n, 2, 2)) if every else np.zeros((0, 0, 0)), np.empty((n, 2)),
           np.empty(n) if every else np.zeros(0), np.empty((n, 2)) if every else np.zeros((0, 0)),
           np.empty((n, 2, 2)) if every else np.zeros((0, 0, 0)), np.empty((n, 2)) if every else np.zeros((0, 0)))
    gradient_pass(fields, table, geometry, (shear_rate, law), *out)
    return out


@pytest.mark.parametrize("kernel", ["lucy", "wendland_c4"])
@pytest.mark.parametrize("shear_rate", [0.0, 0.05])
@pytest.mark.parametrize("outputs", ["all", "grad_T only"])
def test_2d_gradient_pass_equals_general_pass(kernel, shear_rate, outputs):
    rng, x, mass, rho, table, geometry = _setup(kernel)
    n = len(x)
    fields = (x, rng.normal(0.0, 0.5, (n, 2)), rng.uniform(0.5, 1.5, n), mass, rho)
    fast = _gradient_pass(passes.gradients, fields, table, geometry, shear_rate, outputs == "all")
    general = _gradient_pass(passes._gradients_any_dim, fields, table, geometry, shear_rate, outputs == "all")
    assert np.abs(fast[1]).max() > 1e-3
    for a, b in zip(fast, general):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("kernel", ["lucy", "wendland_c4"])
@pytest.mark.parametrize("law", [SUN_LAW, (0.0, 4.0, 1.0)])
@pytest.mark.parametrize("gradient_pass", ["2d", "general"])
def test_the_gradient_pass_gives_the_moments_and_the_concentration_of_their_own_passes(kernel, law, gradient_pass):
    """The remedies' sums the gradient pass makes on its pairs (the gradient correction's first moments, the
    shifting's concentration gradient with and without the clumping term) equal their own passes' to the bit."""
    rng, x, mass, rho, table, geometry = _setup(kernel)
    n = len(x)
    fields = (x, rng.normal(0.0, 0.5, (n, 2)), rng.uniform(0.5, 1.5, n), mass, rho)
    run = passes.gradients if gradient_pass == "2d" else passes._gradients_any_dim
    first, grad_C = _gradient_pass(run, fields, table, geometry, 0.0, True, law)[4:]
    own_first, own_C = np.empty((n, 2, 2)), np.empty((n, 2))
    kernel_moments(x, mass, rho, table, geometry, np.zeros((0, 0)), own_first)
    concentration_gradient(x, mass, rho, table, geometry, (*law, False), np.zeros(0), own_C)
    assert np.abs(first - np.eye(2)).max() > 1e-3 and np.abs(grad_C).max() > 1e-4
    assert np.array_equal(first, own_first) and np.array_equal(grad_C, own_C)


@pytest.mark.parametrize("pressure", ["off", "difference", "corrected", "conservative"])
@pytest.mark.parametrize("transport", ["same", "wendland_c4"])
@pytest.mark.parametrize("shear_rate", [0.0, 0.05])
def test_2d_pair_forms_equal_general_loop(pressure, transport, shear_rate):
    rng, x, mass, rho, table, geometry = _setup("lucy")
    n = len(x)
    fields = (x, rng.normal(0.0, 0.5, (n, 2)), rng.uniform(0.5, 1.5, n), mass, rho)
    P = rng.uniform(0.5, 1.5, n) if pressure != "off" else np.zeros(0)
    correction = np.eye(2) + rng.normal(0.0, 0.1, (n, 2, 2)) if pressure == "corrected" else np.zeros((0, 0, 0))
    t_kind = KERNELS[transport] if transport != "same" else -1
    t_norm = normalisation(t_kind, 2, H) if transport != "same" else 0.0
    form = (P, correction, pressure == "conservative", rng.uniform(0.1, 0.2, n), rng.uniform(0.0, 0.1, n),
            rng.uniform(0.1, 0.2, n), (t_kind, t_norm))

    acc0, e_dot0 = rng.normal(0.0, 1.0, (n, 2)), rng.normal(0.0, 1.0, n)  # the forms add to what is there
    none = np.zeros((0, 0))

    def run(loop, *source):
        acc, e_dot = acc0.copy(), e_dot0.copy()
        loop(fields, form, table, geometry, shear_rate, *source, acc, e_dot, none, none)
        return acc, e_dot

    acc_fast, e_dot_fast = run(pair_forms, np.zeros(0, dtype=np.int64))
    acc_general, e_dot_general = run(_pair_forms_any_dim, np.zeros(0, dtype=np.int64))
    assert np.abs(acc_fast - acc0).max() > 1e-3 and np.abs(e_dot_fast - e_dot0).max() > 1e-4
    assert np.array_equal(acc_fast, acc_general)
    assert np.array_equal(e_dot_fast, e_dot_general)


@pytest.mark.parametrize("kernel", ["lucy", "wendland_c4"])
def test_2d_kernel_moments_equal_general_loop(kernel):
    rng, x, mass, rho, table, geometry = _setup(kernel)
    n = len(x)
    fast, general = (np.empty((n, 2)), np.empty((n, 2, 2))), (np.empty((n, 2)), np.empty((n, 2, 2)))
    kernel_moments(x, mass, rho, table, geometry, *fast)
    _kernel_moments_any_dim(x, mass, rho, table, geometry, *general)
    assert np.abs(fast[1] - np.eye(2)).max() > 1e-3  # a disordered arrangement
    assert np.array_equal(fast[0], general[0]) and np.array_equal(fast[1], general[1])


@pytest.mark.parametrize("law", ["sun", "lind", "tvf", "field"])
def test_2d_concentration_gradient_equals_general_loop(law):
    rng, x, mass, rho, table, geometry = _setup("lucy")
    n = len(x)
    weights = {"sun": (0.2, 4.0, 0.1, False), "lind": (0.0, 4.0, 0.1, False), "tvf": (0.0, 4.0, 0.1, True),
               "field": (0.0, 4.0, 1.0, False)}[law]
    field = rho if law == "field" else np.zeros(0)
    fast, general = np.empty((n, 2)), np.empty((n, 2))
    concentration_gradient(x, mass, rho, table, geometry, weights, field, fast)
    _concentration_gradient_any_dim(x, mass, rho, table, geometry, weights, field, general)
    assert np.abs(fast).max() > 1e-4
    assert np.array_equal(fast, general)
