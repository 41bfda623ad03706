"""The shared yield rule and Jaumann rotation (book 2.8, 2.9, 8.6, 9.13; SPEC A.17.3, A.17.4)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from spam.core.solids import (LONGITUDINAL_2D, SHEAR, VON_MISES_PLANE_STRAIN, jaumann_rate, radial_return,
                         rotate_stress, yield_ratio)

REF = json.loads((Path(__file__).resolve().parents[3] / "data/reference/book-9.fe-solids.json").read_text())
Y = REF["yield_strength"]["value"]


def uniaxial_yield_stress(rule, szz_ratio=0.0):
    """Smallest sigma_xx (sigma_yy = sigma_xy = 0, sigma_zz = szz_ratio sigma_xx) at which the ratio reaches 1."""
    return 1.0 / yield_ratio(1.0, 0.0, 0.0, szz_ratio, Y, rule)


def test_uniaxial_yield_in_both_book_conventions():
    assert uniaxial_yield_stress(LONGITUDINAL_2D) == pytest.approx(Y, rel=1e-12)  # book 2.9
    assert uniaxial_yield_stress(SHEAR) == pytest.approx(REF["uniaxial_yield_shear_convention"]["value"] * Y,
                                                         rel=1e-12)  # book 9.13
    # von Mises in plane strain with elastic sigma_zz = nu_3D sigma_xx = sigma_xx / 4 (lambda = eta)
    j2 = (1.0 + 0.25 ** 2 + 0.75 ** 2) / 6.0
    assert uniaxial_yield_stress(VON_MISES_PLANE_STRAIN, 0.25) == pytest.approx(Y / math.sqrt(3 * j2), rel=1e-12)


@pytest.mark.parametrize("rule", [LONGITUDINAL_2D, SHEAR, VON_MISES_PLANE_STRAIN])
def test_return_lands_on_the_surface_and_keeps_the_mean(rule):
    rng = np.random.default_rng(3)
    for sxx, syy, sxy, szz in rng.normal(0.0, 0.1, size=(50, 4)):
        nxx, nyy, nxy, nzz, f = radial_return(sxx, syy, sxy, szz, Y, rule)
        if f > 1.0:
            assert yield_ratio(nxx, nyy, nxy, nzz, Y, rule) == pytest.approx(1.0, abs=1e-12)
        else:
            assert (nxx, nyy, nxy, nzz) == (sxx, syy, sxy, szz)
        if rule == VON_MISES_PLANE_STRAIN:
            assert nxx + nyy + nzz == pytest.approx(sxx + syy + szz, abs=1e-14)
        else:
            assert (nxx + nyy, nzz) == (pytest.approx(sxx + syy, abs=1e-14), szz)


def test_reversed_shear_leaves_residual_stress_minus_half_Y():
    """Book 2.9: shear beyond the elastic limit sigma_xy = Y/2 and back to the initial shape."""
    eta, d_eps, sxy = 1.0, 1e-4, 0.0
    path = [d_eps] * 400 + [-d_eps] * 400  # strain 0.04 >> Y/(2 eta) = 0.0125, then back to zero
    for step in path:
        sxy += eta * step
        _, _, sxy, _, _ = radial_return(0.0, 0.0, sxy, 0.0, Y, LONGITUDINAL_2D)
    assert sxy == pytest.approx(REF["residual_shear_stress_after_reversed_shear"]["value"] * Y, rel=1e-9)


def test_exact_rotation_integrates_the_jaumann_rate():
    s0, omega, t = (0.3, -0.1, 0.2), 0.7, 0.5
    s = np.array(s0)
    n = 20000
    for _ in range(n):  # classical RK4 of the book rate
        k1 = np.array(jaumann_rate(*s, omega))
        k2 = np.array(jaumann_rate(*(s + 0.5 * t / n * k1), omega))
        k3 = np.array(jaumann_rate(*(s + 0.5 * t / n * k2), omega))
        k4 = np.array(jaumann_rate(*(s + t / n * k3), omega))
        s = s + t / n / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(rotate_stress(*s0, omega * t), s, rtol=1e-12, atol=1e-14)
    r = rotate_stress(*s0, 1.234)
    assert r[0] + r[1] == pytest.approx(s0[0] + s0[1], abs=1e-15)
    assert (r[0] - r[1]) ** 2 + 4 * r[2] ** 2 == pytest.approx((s0[0] - s0[1]) ** 2 + 4 * s0[2] ** 2, rel=1e-14)
