"""SPAM against the finite-difference grid on the Rayleigh-Benard problem of book 5.10 (Figs. 5.10-5.12).

By role: `scaling` (the problem at each N and h/dx, book units), `reference` (the grid reference, its cache and
Richardson limit), `measures` (SPAM on the grid's nodes, field errors, KE and Nusselt measures), `sweep` (the
runs, their cost, one run's row, the comparison, rescore) and `report` (columns, work-precision, fits). Its plots
live with the book's figures, in comparisons/figures/rayleigh_benard.py.
"""

from comparisons.rayleigh_benard.measures import compare_fields, from_grid, roll_centres, roll_shift, \
    sampling_floor, spam_on_grid, warped_flow, window_measures
from comparisons.rayleigh_benard.reference import GridReference, grid_reference, write_cache
from comparisons.rayleigh_benard.report import COLUMNS, fits, work_precision
from comparisons.rayleigh_benard.scaling import H0, M0, SIDES, box_height, joint_h, rb_n, spam_scene
from comparisons.rayleigh_benard.sweep import SWEEPS, Case, Options, cases_of, compare, finished_runs, \
    predicted_seconds, rescore, run_spam, runs_of

__all__ = ["compare_fields", "from_grid", "roll_centres", "roll_shift", "sampling_floor", "spam_on_grid",
           "warped_flow", "window_measures", "GridReference", "grid_reference", "write_cache", "COLUMNS", "fits",
           "work_precision",
           "H0", "M0", "SIDES", "box_height", "joint_h", "rb_n",
           "spam_scene", "SWEEPS", "Case", "Options", "cases_of", "compare", "finished_runs", "predicted_seconds",
           "rescore", "run_spam", "runs_of"]
