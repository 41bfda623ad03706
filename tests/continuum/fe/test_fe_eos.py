"""Mean-stress equations of state: linear (log) bulk modulus and the (m, n) cold curve of book 9.10."""

import numpy as np
import pytest

from continuum.fe.eos import COLD_MN, LINEAR, bulk_modulus, pressure, stored_energy


@pytest.mark.parametrize("kind", [LINEAR, COLD_MN])
def test_pressure_is_minus_the_energy_derivative_and_bulk_modulus_is_B_at_rest(kind):
    B, m, n, h = 2.0, 4.0, 8.0, 1e-6
    assert bulk_modulus(1.0, 1.0, B, kind, m, n) == pytest.approx(B, rel=1e-12)
    assert pressure(1.0, 1.0, B, kind, m, n) == pytest.approx(0.0, abs=1e-15)
    for area in (0.9, 1.0, 1.1, 1.15):
        dE = stored_energy(area + h, 1.0, B, kind, m, n) - stored_energy(area - h, 1.0, B, kind, m, n)
        assert -dE / (2 * h) == pytest.approx(pressure(1.0 / area, 1.0, B, kind, m, n), abs=1e-8)


def test_cold_curve_loses_stability_where_the_book_says():
    """Book 9.10: dP/dV = 0 at v/v0 = 2 - ((m-1)/(n-1))^(1/(n-m)); 1.1909 for (m, n) = (4, 8) (SPEC F)."""
    m, n = 4.0, 8.0
    v_crit = 2.0 - ((m - 1) / (n - 1)) ** (1 / (n - m))
    assert v_crit == pytest.approx(1.1909, abs=1e-4)
    assert bulk_modulus(1.0 / v_crit, 1.0, 2.0, COLD_MN, m, n) == pytest.approx(0.0, abs=1e-12)
    assert bulk_modulus(1.0 / (v_crit - 0.01), 1.0, 2.0, COLD_MN, m, n) > 0
    assert bulk_modulus(1.0 / (v_crit + 0.01), 1.0, 2.0, COLD_MN, m, n) < 0
    # the cold curve stiffens in compression, the log form keeps B
    assert bulk_modulus(1.1, 1.0, 2.0, COLD_MN, m, n) > 2.0 == bulk_modulus(1.1, 1.0, 2.0, LINEAR, m, n)
    assert np.isfinite(pressure(0.4, 1.0, 2.0, COLD_MN, m, n))  # separated beyond v/v0 = 2: P = 0
