"""Explicit Lagrangian plane-strain finite elements on scikit-fem meshes (book chapter 9 tension and penetration)."""
