"""The shared core below the solvers: scenes, results and the time loop, the solid rules, loads, initial fields
and the perforation rule. Used by the particle solvers in `spam/` and by `continuum/`; imports nothing else of
`spam`."""
