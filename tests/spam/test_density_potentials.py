"""Potentials of the density gradient [book 8.2] and curvature [book 5.7]: forces, symmetries, shear modulus."""

import numpy as np
import pytest

from spam.density_potentials import (curvature_energy, density_derivatives, shear_modulus,
                                     surface_and_curvature_forces, surface_energy)
from spam.kernels import KERNELS, WENDLAND_C2, kernel, kernel_third, normalisation
from spam.lattices import lattice_box, triangular
from spam.neighbours import CellList

H = 2.3
NORM = normalisation(WENDLAND_C2, 2, H)
OPEN, NO_LENGTH = np.zeros(2, dtype=np.bool_), np.zeros(2)


@pytest.mark.parametrize("name", list(KERNELS))
def test_kernel_third_matches_finite_differences(name):
    """w' = (w'/r) r, w'' as `kernel` gives it, and w''' = d w''/dr by central differences."""
    kind, h, eps = KERNELS[name], 2.3, 1e-6
    norm = normalisation(kind, 2, h)
    for q in (0.05, 0.2, 0.35, 0.45, 0.6, 0.8, 0.95):
        r = q * h
        dw, d2w, d3w = kernel_third(kind, norm, h, r)
        _, dw_r, d2w_ref = kernel(kind, norm, h, r)
        up, down = kernel(kind, norm, h, r + eps), kernel(kind, norm, h, r - eps)
        d2w_fd = (up[1] * (r + eps) - down[1] * (r - eps)) / (2 * eps)
        d3w_fd = (up[2] - down[2]) / (2 * eps)
        assert dw == pytest.approx(dw_r * r, rel=1e-13, abs=1e-16)
        assert d2w == pytest.approx(d2w_ref, rel=1e-13, abs=1e-16)
        assert d2w == pytest.approx(d2w_fd, rel=1e-7, abs=1e-10)
        assert d3w == pytest.approx(d3w_fd, rel=1e-7, abs=1e-10)
    assert kernel_third(kind, norm, h, h) == (0.0, 0.0, 0.0)


@pytest.fixture(scope="module")
def cluster():
    """40 particles of unequal mass: a triangular patch displaced at random, open boundaries; the neighbour
    table has a margin beyond h so that it serves every finite-difference displacement."""
    rng = np.random.default_rng(7)
    x = triangular([8, 5]) + rng.uniform(-0.2, 0.2, (40, 2))
    mass = rng.uniform(0.5, 1.5, 40)
    nb, count = CellList(2, H + 0.5, [0, 0], [1, 1], OPEN).build(x, 40)
    return x, mass, nb.copy(), count.copy()


def _potential(x, mass, nb, count, c_s, c_c):
    grad, curv = np.empty((len(x), 2)), np.empty((len(x), 2))
    density_derivatives(x, mass, (nb, count), (WENDLAND_C2, NORM, H, OPEN, NO_LENGTH), grad, curv)
    return surface_energy(grad, c_s).sum() + curvature_energy(curv, c_c).sum(), grad, curv


def _forces(x, mass, nb, count, c_s, c_c):
    _, grad, curv = _potential(x, mass, nb, count, c_s, c_c)
    empty = np.empty((0, 2))
    acc = np.zeros_like(x)
    surface_and_curvature_forces(x, mass, (nb, count), (WENDLAND_C2, NORM, H, OPEN, NO_LENGTH), (c_s, c_c),
                                 (grad if c_s else empty, curv if c_c else empty), acc)
    return mass[:, None] * acc


@pytest.mark.parametrize("c_s,c_c", [(1.0, 0.0), (0.0, 1.0), (0.7, -2.5)])
def test_forces_are_minus_the_potential_gradient(cluster, c_s, c_c):
    """F_k = -dPhi/dr_k for Phi_s [book 8.2], Phi_c [book 5.7] and their sum, masses unequal."""
    x, mass, nb, count = cluster
    force = _forces(x, mass, nb, count, c_s, c_c)
    step = 1e-5
    fd = np.empty_like(x)
    for k in range(len(x)):
        for a in range(2):
            e = [0.0] * 4
            for s, sign in enumerate((-2, -1, 1, 2)):
                y = x.copy()
                y[k, a] += sign * step
                e[s] = _potential(y, mass, nb, count, c_s, c_c)[0]
            fd[k, a] = -(e[0] - 8 * e[1] + 8 * e[2] - e[3]) / (12 * step)
    assert np.abs(force - fd).max() < 1e-6 * np.abs(force).max()


def test_momentum_and_angular_momentum_conserved(cluster):
    """Pair forces are antisymmetric, and both potentials are rotation invariant, so the total force and the
    total torque vanish [book 5.7, 8.2]."""
    x, mass, nb, count = cluster
    force = _forces(x, mass, nb, count, 0.7, -2.5)
    r = x - x.mean(axis=0)
    torque = r[:, 0] * force[:, 1] - r[:, 1] * force[:, 0]
    assert np.abs(force.sum(axis=0)).max() < 1e-10 * np.abs(force).sum()
    assert abs(torque.sum()) < 1e-10 * np.abs(torque).sum()


@pytest.mark.parametrize("lattice", ["triangular", "square"])
@pytest.mark.parametrize("h", [2.3, 3.0])
def test_perfect_lattices_have_no_density_gradient_or_curvature(lattice, h):
    """Inversion symmetry removes grad rho, four- and six-fold symmetry rho_xx - rho_yy and rho_xy [book 5.7]."""
    x, box = lattice_box(lattice, [12, 12])
    n = len(x)
    periodic = np.ones(2, dtype=np.bool_)
    nb, count = CellList(2, h, [0, 0], box, periodic).build(x, n)
    grad, curv = np.empty((n, 2)), np.empty((n, 2))
    density_derivatives(x, np.ones(n), (nb, count), (WENDLAND_C2, normalisation(WENDLAND_C2, 2, h), h, periodic,
                        box), grad, curv)
    assert np.abs(curv).max() < 1e-12 and curvature_energy(curv, 1.0).max() < 1e-12
    assert np.abs(grad).max() < 1e-12 and surface_energy(grad, 1.0).max() < 1e-12


def test_shear_modulus_book_5_7_h3():
    """The curvature potential's shear modulus of the triangular lattice with the smooth weight w4, h = 3:
    G = 0.0082 [book 5.7]."""
    assert shear_modulus("wendland_c2", 3.0) == pytest.approx(0.0082, rel=0.03)


def test_shear_modulus_book_9_6_maximum_at_h230():
    """G = 0.500 at h = 2.30, a local maximum [book 9.6]."""
    g = shear_modulus("wendland_c2", 2.30)
    assert g == pytest.approx(0.500, rel=0.01)
    assert shear_modulus("wendland_c2", 2.25) < g > shear_modulus("wendland_c2", 2.35)
