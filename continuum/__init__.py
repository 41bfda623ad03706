"""Continuum reference solvers: Eulerian finite differences (fd), FiPy cross-checks (fv), Lagrangian finite elements (fe)."""
