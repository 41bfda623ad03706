"""The (m, n) pair potential of book 9.3, phi = [m/(n-m)] (2 - r^2)^n - [n/(n-m)] (2 - r^2)^m, for the "standard
molecular dynamics" of chapter 9: its stated properties and the stress-free triangular lattice."""

import numpy as np
import pytest

from comparisons.solvers import load_scene
from spam import md


def _scene(counts=(12, 14), spacing=1.0, **potential):
    L = [float(counts[0] * spacing), float(counts[1] * spacing * np.sqrt(3) / 2)]
    data = {"scene": {"name": "mn", "solver": "md"}, "domain": {"lower": [0.0, 0.0], "upper": L},
            "boundaries": {"x": "periodic", "y": "periodic"},
            "initial": {"lattice": "triangular", "counts": list(counts), "spacing": spacing},
            "potential": {"kind": "mn", **potential}, "time": {"dt": 0.0025, "steps": 1}}
    return load_scene(data)


def _pair(r, **potential):
    rates = md.PairRates(_scene(**potential), 2)
    y = np.array([[5.0, 5.0, 0, 0], [5.0 + r, 5.0, 0, 0]])
    f = rates.evaluate(y, 0.0)
    return 2 * f["e"][0], f["dy"][0, 2]  # phi(r) and phi'(r): particle 0, on the left, is pulled by +phi'


@pytest.mark.parametrize("m, n, phi0", [(4, 8, 224.0), (3, 6, 48.0)])
def test_mn_potential_as_stated(m, n, phi0):
    """Minimum -1 at r = 1, phi(0) = (m 2^n - n 2^m)/(n - m), phi''(1) = 4 n m, zero beyond sqrt(2) [book 9.3]."""
    kw = {"m": float(m), "n": float(n)}
    phi1, dphi1 = _pair(1.0, **kw)
    assert phi1 == pytest.approx(-1.0, abs=1e-12) and abs(dphi1) < 1e-12
    assert _pair(1e-9, **kw)[0] == pytest.approx(phi0, rel=1e-9)
    d = 1e-4
    curvature = (_pair(1 + d, **kw)[1] - _pair(1 - d, **kw)[1]) / (2 * d)
    assert curvature == pytest.approx(4 * n * m, rel=1e-6)
    assert _pair(1.4143, **kw) == (0.0, 0.0)


def test_triangular_lattice_is_stress_free_at_unit_spacing():
    """Spacing 1: every force vanishes, the binding energy is -3 per particle (six neighbours, each -1, halved),
    and the pressure is zero [book 9.3]."""
    from spam.diagnostics import diagnostics

    scene = _scene(m=4.0, n=8.0)
    y, model, rates = md.initial_state(scene)
    f = rates.evaluate(y, 0.0, with_energies=True)
    assert np.abs(f["dy"][:, 2:]).max() < 1e-11
    assert f["e"] == pytest.approx(np.full(y.shape[0], -3.0), abs=1e-12)
    d = diagnostics(model, f)
    assert abs(d["P_xx"]) < 1e-11 and abs(d["P_yy"]) < 1e-11
