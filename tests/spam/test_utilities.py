"""The book's portable random-number generator [book 4.5] and RK4 on the harmonic oscillator [book 4.4]."""

import numpy as np
import pytest

from spam.integrators import rk2, rk4
from spam.portable_random import PortableRandom


def test_portable_random_sequence(book):
    values = PortableRandom().uniform(6)
    assert np.allclose(values, book["portable_random"]["first_six"], atol=5e-10)


def test_rk4_harmonic_oscillator(book):
    """q(400 dt) = -0.66691146260658 with dt = 0.1 [book 4.4; SPEC A.13.1]."""
    ref = book["rk4_oscillator"]
    y = np.array([[1.0, 0.0]])
    f = lambda y, t: np.column_stack([y[:, 1], -y[:, 0]])
    for n in range(ref["steps"]):
        y = rk4(f, y, n * ref["dt"], ref["dt"])
    assert y[0, 0] == pytest.approx(ref["q"], abs=1e-13)


def test_rk2_is_second_order():
    """Global error of Heun's method falls as dt^2 (observed order 2.0 +- 0.05 over three step sizes)."""
    f = lambda y, t: np.column_stack([y[:, 1], -y[:, 0]])
    errors = []
    for dt in (0.02, 0.01, 0.005):
        y = np.array([[1.0, 0.0]])
        for n in range(int(round(2 * np.pi / dt))):
            y = rk2(f, y, n * dt, dt)
        t = int(round(2 * np.pi / dt)) * dt
        errors.append(np.hypot(y[0, 0] - np.cos(t), y[0, 1] + np.sin(t)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.allclose(orders, 2.0, atol=0.05)
