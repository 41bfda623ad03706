"""The comparison's tables: the row columns, the work-precision table and the observed orders of each error measure
along each line of runs (its plots are `comparisons.figures.comparison_plots:comparison_plots`)."""

from __future__ import annotations

import math

from comparisons.convergence import observed_order, verdict
from comparisons.rayleigh_benard.reference import STUDY, GridReference
from comparisons.rayleigh_benard.scaling import joint_h

COLUMNS = ("scene", "solver", "remedy", "integrator", "walls", "sides", "start", "N", "h_dx", "neighbours", "t_book",
           "steps", "dt",
           "ke_book", "ke_error", "ke_error_converged", "ke_field_book", "ke_field_error", "ke_drift",
           "ke_history_difference", "velocity_l2", "temperature_l2", "velocity_l2_mean", "temperature_l2_mean",
           "ke_field_error_mean", "roll_shift", "roll_shift_mean", "velocity_l2_aligned",
           "velocity_l2_aligned_mean", "velocity_fluctuation", "window_snapshots",
           "velocity_l2_floor", "temperature_l2_floor", "ke_field_error_floor", "nusselt_bottom", "nusselt_top",
           "energy_change", "heat_in", "heat_out", "gravity_work", "wall_work", "budget_residual", "mass_drift",
           "zeroth_moment", "first_moment", "wall_seconds", "particle_updates_per_second", "git")
#: the columns printed on screen
SHOWN = ("solver", "remedy", "integrator", "walls", "start", "N", "h_dx", "neighbours", "t_book", "ke_book",
         "ke_error", "ke_error_converged", "ke_field_error", "ke_drift", "ke_history_difference", "velocity_l2",
         "temperature_l2", "velocity_l2_mean", "velocity_fluctuation", "velocity_l2_floor", "roll_shift",
         "nusselt_bottom", "nusselt_top", "budget_residual", "zeroth_moment", "first_moment", "wall_seconds",
         "particle_updates_per_second")


def work_precision(rows: list[dict], grid: GridReference) -> list[dict]:
    """Error against wall time for every SPAM row and every grid level of the convergence study, error being the
    KE's distance from the grid's Richardson limit, cheapest first. `wall_seconds` is the run's own cost,
    `wall_seconds_with_start` adds what its start cost: the grid reference's run for a SPAM run started from the
    grid, the coarser levels for a level of the study (each started from the coarser level's steady state).
    `source` says whether the row was measured by this comparison or read from the stored study."""
    table = [{"solver": r["solver"], "source": "measured",
              "run": f"N = {r['N']}, h/dx = {r['h_dx']:g}, {r.get('integrator', 'rk4')}, {r.get('remedy', 'book')}, "
                     f"{r['walls']}, from {r['start']}, dt = {r['dt']:g}",
              "wall_seconds": r["wall_seconds"],
              "wall_seconds_with_start": r["wall_seconds"] + (grid.wall_seconds if r["start"] == "grid" else 0.0),
              "ke_error": abs(r["ke_error_converged"]), "velocity_l2": r["velocity_l2"]}
             for r in rows if r["solver"] == "spam"]
    limit = grid.ke_limit
    spent = 0.0
    for lv in sorted(grid.converged.get("levels", []), key=lambda lv: lv["nx"]):
        spent += lv["wall_seconds"]
        table.append({"solver": "fd", "source": f"stored: {STUDY}",
                      "run": f"{lv['nx']} x {lv['ny']} zones (started from the coarser level)",
                      "wall_seconds": lv["wall_seconds"], "wall_seconds_with_start": spent,
                      "ke_error": abs(lv["kinetic_energy"] / limit - 1.0), "velocity_l2": float("nan")})
    table.append({"solver": "fd", "source": "measured", "run": f"{grid.nx} x {grid.ny} zones from rest (the reference)",
                  "wall_seconds": grid.wall_seconds, "wall_seconds_with_start": grid.wall_seconds,
                  "ke_error": abs(grid.ke_book / limit - 1.0), "velocity_l2": 0.0})
    return sorted(table, key=lambda r: r["wall_seconds"])


def _lines_of_runs(spam: list[dict]) -> dict:
    """The SPAM rows grouped by line of runs: (kind, walls, start, scheme, what is fixed) -> rows, kind 'N' (fixed
    h/dx), 'h' (fixed N) or 'joint', scheme the remedy and integrator (a line never mixes two particle schemes);
    only lines of two runs or more, along which N (N sweep) or h/dx (h sweep) takes two values or more."""
    groups = {}
    for r in spam:
        line = (r["walls"], r["start"], f"{r.get('remedy', 'book')}, {r.get('integrator', 'rk4')}")
        groups.setdefault(("N", *line, r["h_dx"]), []).append(r)
        groups.setdefault(("h", *line, r["N"]), []).append(r)
        if abs(r["h_dx"] / joint_h(r["N"]) - 1.0) < 0.01:  # the lattice rounds N (2500 -> 2450), not h/dx
            groups.setdefault(("joint", *line, None), []).append(r)
    swept = {"N": "N", "h": "h_dx"}
    return {key: members for key, members in groups.items() if len(members) >= 2 and
            (key[0] not in swept or len({m[swept[key[0]]] for m in members}) >= 2)}


def fits(rows: list[dict]) -> list[dict]:
    """Observed orders of each error measure along each line of runs at fixed h/dx (the N sweep), fixed N (the h
    sweep, order in h/dx) and on the joint path (neighbours ~ N^(1/2))."""
    out = []
    lines = _lines_of_runs([r for r in rows if r["solver"] == "spam"])
    for (kind, walls, start, scheme, fixed), members in lines.items():
        x = [math.sqrt(m["N"]) if kind != "h" else m["h_dx"] for m in members]
        label = f"N sweep at h/dx = {fixed:g}" if kind == "N" else f"h sweep at N = {fixed}" if kind == "h" else \
            "joint N, h path"
        for measure in ("ke_error", "ke_field_error", "velocity_l2", "temperature_l2", "velocity_l2_mean",
                        "temperature_l2_mean", "velocity_l2_aligned", "velocity_l2_aligned_mean"):
            values = [m.get(measure, float("nan")) for m in members]
            if not all(math.isfinite(v) for v in values):  # rows scored before the measure existed
                continue
            fit = observed_order(x, values)
            out.append({"sweep": f"{label}, {walls}, from {start}, {scheme}", "measure": measure, **fit,
                        "statement": verdict(f"{measure} ({label}, {walls}, {scheme})", fit).replace(
                            "in N^(1/2)", "in h/dx" if kind == "h" else "in N^(1/2)")})
    return out
