"""Weight functions: normalisation, derivatives, book values [book 3.6, 5.7; SPEC A.3]."""

import math

import numpy as np
import pytest

from spam.kernels import KERNELS, Kernel

SURFACE = {1: lambda r: 2.0 + 0 * r, 2: lambda r: 2 * math.pi * r, 3: lambda r: 4 * math.pi * r * r}


@pytest.mark.parametrize("name", list(KERNELS))
@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("h", [1.0, 2.3, 3.0])
def test_normalised_to_1e12(name, dim, h):
    """Gauss-Legendre with 24 points per polynomial piece integrates these polynomials exactly."""
    k = Kernel(name, dim, h)
    pieces = [(0.0, 0.5 * h), (0.5 * h, h)] if name == "monaghan" else [(0.0, h)]
    nodes, weights = np.polynomial.legendre.leggauss(24)
    total = 0.0
    for a, b in pieces:
        r = 0.5 * (b - a) * nodes + 0.5 * (a + b)
        total += 0.5 * (b - a) * np.sum(weights * SURFACE[dim](r) * k.w(r))
    assert abs(total - 1.0) < 1e-12


@pytest.mark.parametrize("name", list(KERNELS))
def test_derivatives_match_finite_differences(name):
    k = Kernel(name, 2, 3.0)
    r = np.linspace(0.05, 2.95, 59)
    r = r[np.abs(r - 1.5) > 1e-3]  # Monaghan's second derivative jumps at h/2
    eps = 1e-5
    dw_fd = (k.w(r + eps) - k.w(r - eps)) / (2 * eps)
    d2w_fd = (k.dw(r + eps) - k.dw(r - eps)) / (2 * eps)
    assert np.allclose(k.dw(r), dw_fd, atol=1e-9)
    assert np.allclose(k.d2w(r), d2w_fd, atol=1e-7)


@pytest.mark.parametrize("name", list(KERNELS))
def test_compact_support_and_flat_top(name):
    k = Kernel(name, 2, 3.0)
    assert k.w(3.0)[0] == 0.0 and k.dw(3.0)[0] == 0.0
    assert abs(k.w(3.0 - 1e-6)[0]) < 1e-15 and abs(k.dw(1e-9)[0]) < 1e-8  # w'(0) = 0


def test_book_intercepts():
    """Lucy 2D h = 3: w(0) = 5/(9 pi) = 0.17683883 [book 5.2, 7.3]; Monaghan 40/(63 pi) [Fig. 3.2];
    Lucy 1D h = 2: w(1) = 25/128, w'(1) = -15/32 [book 5.6]."""
    assert Kernel("lucy", 2, 3.0).w0 == pytest.approx(5 / (9 * math.pi), rel=1e-14)
    assert Kernel("lucy", 2, 3.0).w0 == pytest.approx(0.17683883, abs=5e-9)
    assert Kernel("monaghan", 2, 3.0).w0 == pytest.approx(40 / (63 * math.pi), rel=1e-14)
    k1 = Kernel("lucy", 1, 2.0)
    assert k1.w(1.0)[0] == pytest.approx(25 / 128, rel=1e-14)
    assert k1.dw(1.0)[0] == pytest.approx(-15 / 32, rel=1e-14)


def test_wendland_c2_is_the_books_smooth_weight():
    """w4 = (7/(pi h^2)) (1 - q)^4 (1 + 4q) in 2D [book 5.7, 9.6]."""
    h = 2.3
    r = np.linspace(0, h, 17)
    q = r / h
    assert np.allclose(Kernel("wendland_c2", 2, h).w(r), 7 / (math.pi * h * h) * (1 - q) ** 4 * (1 + 4 * q),
                       rtol=1e-13, atol=1e-16)
