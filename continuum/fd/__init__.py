"""Eulerian finite differences (book 2.10-2.12): the staggered Rayleigh-Benard solver and the 1D examples."""
