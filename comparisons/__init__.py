"""Comparisons: run several solvers on one scene, put the results on one grid or curve, report errors and cost."""
