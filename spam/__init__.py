"""Smooth Particle Applied Mechanics (Hoover 2006): the particle solver."""
