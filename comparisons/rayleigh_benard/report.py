"""The comparison's tables and plots: the row columns, the work-precision table, the observed orders of each
error measure along each line of runs, and the figures (the Fig. 5.12 style KE histories, work-precision,
convergence)."""

from __future__ import annotations

import math
from pathlib import Path

from comparisons.convergence import observed_order, verdict
from comparisons.rayleigh_benard.reference import GridReference
from comparisons.rayleigh_benard.scaling import M0, joint_h

COLUMNS = ("scene", "solver", "remedy", "integrator", "walls", "sides", "start", "N", "h_dx", "neighbours", "t_book",
           "steps", "dt",
           "ke_book", "ke_error", "ke_error_converged", "ke_field_book", "ke_field_error", "ke_drift",
           "ke_history_difference", "velocity_l2", "temperature_l2", "nusselt_bottom", "nusselt_top",
           "energy_change", "heat_in", "heat_out", "gravity_work", "wall_work", "budget_residual", "mass_drift",
           "zeroth_moment", "first_moment", "wall_seconds", "particle_updates_per_second", "git")
#: the columns printed on screen
SHOWN = ("solver", "remedy", "integrator", "walls", "start", "N", "h_dx", "neighbours", "t_book", "ke_book",
         "ke_error", "ke_error_converged", "ke_field_error", "ke_drift", "ke_history_difference", "velocity_l2",
         "temperature_l2", "nusselt_bottom", "nusselt_top", "budget_residual", "zeroth_moment", "first_moment",
         "wall_seconds", "particle_updates_per_second")


def work_precision(rows: list[dict], grid: GridReference) -> list[dict]:
    """Error against wall time for every SPAM row and every grid level of the convergence study, error being the
    KE's distance from the grid's Richardson limit, cheapest first."""
    table = [{"solver": r["solver"], "run": f"N = {r['N']}, h/dx = {r['h_dx']:g}, {r['walls']}, from {r['start']}, "
                                             f"{r.get('integrator', 'rk4')}, dt = {r['dt']:g}",
              "wall_seconds": r["wall_seconds"], "ke_error": abs(r["ke_error_converged"]),
              "velocity_l2": r["velocity_l2"]} for r in rows if r["solver"] == "spam"]
    limit = grid.ke_limit
    for lv in grid.converged.get("levels", []):
        table.append({"solver": "fd", "run": f"{lv['nx']} x {lv['ny']} zones (started from the coarser level)",
                      "wall_seconds": lv["wall_seconds"], "ke_error": abs(lv["kinetic_energy"] / limit - 1.0),
                      "velocity_l2": float("nan")})
    table.append({"solver": "fd", "run": f"{grid.nx} x {grid.ny} zones from rest (the reference)",
                  "wall_seconds": grid.wall_seconds, "ke_error": abs(grid.ke_book / limit - 1.0),
                  "velocity_l2": 0.0})
    return sorted(table, key=lambda r: r["wall_seconds"])


def _lines_of_runs(spam: list[dict]) -> dict:
    """The SPAM rows grouped by line of runs: (kind, walls, start, what is fixed) -> rows, kind 'N' (fixed h/dx),
    'h' (fixed N) or 'joint'; only lines of two runs or more, along which N (N sweep) or h/dx (h sweep) takes two
    values or more."""
    groups = {}
    for r in spam:
        groups.setdefault(("N", r["walls"], r["start"], r["h_dx"]), []).append(r)
        groups.setdefault(("h", r["walls"], r["start"], r["N"]), []).append(r)
        if abs(r["h_dx"] - joint_h(r["N"])) < 1e-9:
            groups.setdefault(("joint", r["walls"], r["start"], None), []).append(r)
    swept = {"N": "N", "h": "h_dx"}
    return {key: members for key, members in groups.items() if len(members) >= 2 and
            (key[0] not in swept or len({m[swept[key[0]]] for m in members}) >= 2)}


def fits(rows: list[dict]) -> list[dict]:
    """Observed orders of each error measure along each line of runs at fixed h/dx (the N sweep), fixed N (the h
    sweep, order in h/dx) and on the joint path (neighbours ~ N^(1/2))."""
    out = []
    for (kind, walls, start, fixed), members in _lines_of_runs([r for r in rows if r["solver"] == "spam"]).items():
        x = [math.sqrt(m["N"]) if kind != "h" else m["h_dx"] for m in members]
        label = {"N": f"N sweep at h/dx = {fixed:g}", "h": f"h sweep at N = {fixed}", "joint": "joint N, h path"}[kind]
        for measure in ("ke_error", "ke_field_error", "velocity_l2", "temperature_l2"):
            fit = observed_order(x, [m[measure] for m in members])
            out.append({"sweep": f"{label}, {walls}, from {start}", "measure": measure, **fit,
                        "statement": verdict(f"{measure} ({label}, {walls})", fit).replace(
                            "in N^(1/2)", "in h/dx" if kind == "h" else "in N^(1/2)")})
    return out


def plots(out: Path, histories: dict, grid: GridReference, rows: list[dict], wp: list[dict]):
    """ke_history.png (Fig. 5.12 style), work_precision.png and convergence.png in out."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(grid.time, grid.ke_history_book, "k-", lw=2, label=f"grid {grid.nx} x {grid.ny}")
    for label, (t, ke) in histories.items():
        ax.plot(t, ke, lw=1, label=label)
    ax.set_xlabel("time (book units, H = 50)")
    ax.set_ylabel("kinetic energy (book units, M = 5000)")
    ax.set_title("Rayleigh-Benard kinetic energy, SPAM and grid (book Fig. 5.12)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "ke_history.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.2))
    for solver, marker in (("spam", "o"), ("fd", "s")):
        pts = [(r["wall_seconds"], r["ke_error"]) for r in wp if r["solver"] == solver and r["ke_error"] > 0]
        if pts:
            ax.loglog(*zip(*pts), marker, label={"spam": "SPAM", "fd": "finite differences"}[solver])
    ax.set_xlabel("wall seconds")
    ax.set_ylabel("|KE / KE_converged - 1|")
    ax.set_title("What accuracy costs: work-precision")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "work_precision.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.2))
    spam = [r for r in rows if r["solver"] == "spam"]
    for measure in ("ke_error", "velocity_l2", "temperature_l2"):
        pts = sorted((r["N"], abs(r[measure])) for r in spam if r[measure] == r[measure])
        if pts:
            ax.loglog(*zip(*pts), "o-", label=measure)
    ax.set_xlabel("N")
    ax.set_ylabel("error against the grid")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=120)
    plt.close(fig)
