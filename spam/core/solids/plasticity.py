"""Perfectly plastic yield by radial return (book 2.8, 2.9, 9.13; SPEC A.17.4): one rule for SPAM and FE.

Three invariants, chosen by an integer `rule` so numba kernels can branch on it:

* LONGITUDINAL_2D (book 2.9, chapter-2 convention): Y is the longitudinal flow stress of a tension test with
  sigma_yy = 0, ratio f = sqrt(4 sigma_xy^2 + (sigma_xx - sigma_yy)^2) / Y.
* SHEAR (book 9.13, chapter-9 convention): Y is the limiting shear stress,
  f = sqrt(sigma_xy^2 + (sigma_xx - sigma_yy)^2 / 4) / Y; uniaxial tension yields at sigma_xx = 2 Y.
  (LONGITUDINAL_2D with Y_2D = 2 Y is the same rule.)
* VON_MISES_PLANE_STRAIN (book 2.9, 3D von Mises with eps_zz = 0): f = sqrt(3 J2) / Y with the out-of-plane
  stress sigma_zz included; J2 = [(s_xx - s_yy)^2 + (s_yy - s_zz)^2 + (s_zz - s_xx)^2] / 6 + s_xy^2.

The two 2D rules scale the in-plane deviator about the in-plane mean (sigma_xx + sigma_yy)/2 and leave sigma_zz
alone; von Mises scales the 3D deviator about the 3D mean (sigma_xx + sigma_yy + sigma_zz)/3.
"""

from __future__ import annotations

import math

import numba

LONGITUDINAL_2D = 0
SHEAR = 1
VON_MISES_PLANE_STRAIN = 2

#: scene name -> rule constant
RULES = {"longitudinal_2d": LONGITUDINAL_2D, "shear": SHEAR, "von_mises_plane_strain": VON_MISES_PLANE_STRAIN}


@numba.njit(cache=True)
def yield_ratio(sxx, syy, sxy, szz, Y, rule):
    """Invariant shear measure divided by the yield strength Y: the material yields where the ratio exceeds 1."""
    if rule == LONGITUDINAL_2D:
        return math.sqrt(4.0 * sxy * sxy + (sxx - syy) ** 2) / Y
    if rule == SHEAR:
        return math.sqrt(sxy * sxy + 0.25 * (sxx - syy) ** 2) / Y
    j2 = ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) / 6.0 + sxy * sxy
    return math.sqrt(3.0 * j2) / Y


@numba.njit(cache=True)
def radial_return(sxx, syy, sxy, szz, Y, rule):
    """Scale the deviator back onto the yield surface when the ratio f exceeds 1 (book 2.9: s -> s / f).

    Returns (sxx, syy, sxy, szz, f); f <= 1 means elastic and the stress is returned unchanged.
    """
    f = yield_ratio(sxx, syy, sxy, szz, Y, rule)
    if f <= 1.0:
        return sxx, syy, sxy, szz, f
    if rule == VON_MISES_PLANE_STRAIN:
        mean = (sxx + syy + szz) / 3.0
        return (mean + (sxx - mean) / f, mean + (syy - mean) / f, sxy / f, mean + (szz - mean) / f, f)
    mean = 0.5 * (sxx + syy)
    return mean + (sxx - mean) / f, mean + (syy - mean) / f, sxy / f, szz, f
