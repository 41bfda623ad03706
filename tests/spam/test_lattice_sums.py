"""Density sums on lattices: the book's numbers [book 3.5, 3.6, 5.2, 5.6, 7.3; SPEC A.3.5]."""

import numpy as np
import pytest

from spam.interpolation import summation_density
from spam.kernels import Kernel
from spam.lattices import lattice_box, square


def _chain_density(k, n=40):
    x = (np.arange(n, dtype=float) + 0.5)[:, None]
    return summation_density(x, k, lower=[0.0], upper=[float(n)], periodic=[True])


@pytest.mark.parametrize("h,key", [(2.0, "lucy_1d_h2_site"), (3.0, "lucy_1d_h3_site"), (4.0, "lucy_1d_h4_site")])
def test_lucy_chain_site_density(book, h, key):
    num, den = book["lattice_sums"][key]
    rho = _chain_density(Kernel("lucy", 1, h))
    assert np.allclose(rho, num / den, rtol=0, atol=1e-14)


def test_lucy_chain_midway_density(book):
    """rho midway between sites, h = 3: 2585/2592 [book 3.5 erratum: the printed 505/512 is h = 2]."""
    num, den = book["lattice_sums"]["lucy_1d_h3_midway"]
    k = Kernel("lucy", 1, 3.0)
    x = np.concatenate([[[20.0]], (np.arange(40) + 0.5)[:, None]])
    rho = summation_density(x, k, mass=np.r_[0.0, np.ones(40)], lower=[0.0], upper=[40.0], periodic=[True])
    assert rho[0] == pytest.approx(num / den, abs=1e-14)


def test_monaghan_chain_site_density(book):
    num, den = book["lattice_sums"]["monaghan_1d_h3_site"]
    assert np.allclose(_chain_density(Kernel("monaghan", 1, 3.0)), num / den, atol=1e-14)


@pytest.mark.parametrize("lattice,key", [("square", "lucy_2d_square_h3"), ("triangular", "lucy_2d_triangular_h3")])
def test_2d_lattices_h3(book, lattice, key):
    x, box = lattice_box(lattice, [24, 24])
    rho = summation_density(x, Kernel("lucy", 2, 3.0), lower=[0, 0], upper=box, periodic=[True, True])
    assert np.allclose(rho, book["lattice_sums"][key], atol=5e-9)


@pytest.mark.parametrize("lattice,hkey,digits", [("square", "square_unit_density_h", 8),
                                                  ("triangular", "triangular_unit_density_h", 9)])
def test_tuned_h_gives_unit_density(book, lattice, hkey, digits):
    """h = 2.53669 (square) and 2.41266 (triangular) give unit density to 8 and 9 digits [book 3.6, 5.6]."""
    x, box = lattice_box(lattice, [24, 24])
    rho = summation_density(x, Kernel("lucy", 2, book["lattice_sums"][hkey]), lower=[0, 0], upper=box,
                            periodic=[True, True])
    assert np.abs(rho - 1.0).max() < 0.5 * 10.0 ** (-digits)


def test_random_points_density_is_one_plus_self_term(book):
    """A Poisson arrangement has mean site density 1 + w(0) = 1.17683883 at h = 3 [book 7.3]: the 18 % error.
    The site densities scatter with standard deviation 0.31; their mean over these 40 000 sites has a
    standard error of 1.5e-3, and the tolerance is four of those."""
    rng = np.random.default_rng(3)
    L = 200.0
    x = rng.uniform(0, L, (int(L * L), 2))
    rho = summation_density(x, Kernel("lucy", 2, 3.0), lower=[0, 0], upper=[L, L], periodic=[True, True])
    assert rho.mean() == pytest.approx(book["lattice_sums"]["lucy_2d_random_h3"], abs=6e-3)
