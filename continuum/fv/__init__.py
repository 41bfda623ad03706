"""Finite-volume cross-checks of the finite-difference solver with FiPy (independent discretisation, same physics)."""
