"""What moves the Rayleigh-Benard rolls [book 2.12, 5.10]: the grid's roll centres and kinetic energy when one
physical parameter changes, and SPAM's when one setting of its particle scheme changes. SPAM's roll centres sit
1-2 book lengths nearer the side walls than the grid's; these studies say which term can move them that far.

    python -m comparisons.diagnose --grid-sensitivity [VARIANT ...]
    python -m comparisons.diagnose --grid-relaxation
    python -m comparisons.diagnose --spam-sensitivity [VARIANT ...] [--N N] [--h-dx H] [--remedy R] [--t-end T]
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from comparisons.rayleigh_benard.measures import mid_height_row
from comparisons.rayleigh_benard.sweep import Case


def grid_variants(nx: int) -> dict[str, dict]:
    """One change each of the book's grid scene at `nx` zones across (nu = D_T = 0.25, g = 0.02, 100 x 50, insulated
    sides): the transport coefficients (Ra, Pr), gravity, the box's width, the side walls' thermal rule, and a
    uniform heat source q that makes the ceiling's Nusselt number exceed the floor's by q V / (W kappa Delta T / H)
    = 0.2 and 0.4, the split that SPAM's energy leak shows (N = 5000 and 2450 on the joint path)."""
    return {"book": {},
            "nu, D_T x 0.96": {"effects.viscosity.nu": 0.24, "effects.heat_conduction.D_T": 0.24},
            "nu, D_T x 1.04": {"effects.viscosity.nu": 0.26, "effects.heat_conduction.D_T": 0.26},
            "nu x 0.96": {"effects.viscosity.nu": 0.24},
            "D_T x 0.96": {"effects.heat_conduction.D_T": 0.24},
            "g x 1.04": {"effects.gravity.g": [0.0, -0.0208]},
            "width 98": {"domain.upper": [98.0, 50.0], "resolution.nx": nx * 98 // 100},
            "conducting sides": {"boundaries.sides.thermal": "conducting"},
            "heat source 2e-5": {"effects.heat_source": {"q": 2e-5}},
            "heat source 4e-5": {"effects.heat_source": {"q": 4e-5}}}


def grid_sensitivity(nx=100, names=None, cache=Path("runs/grid-cache"), echo=print) -> list[dict]:
    """How far the grid's roll centres and kinetic energy move when one physical parameter changes (`grid_variants`,
    or those of them named): a SPAM error of the same size in that term would move SPAM's rolls as far.
    `centre_to_wall` is the mean distance of the two roll centres from their side walls at mid-height."""
    from comparisons.rayleigh_benard import grid_reference, roll_centres
    from comparisons.report import markdown_table

    variants = grid_variants(nx)
    unknown = sorted(set(names or ()) - set(variants))
    if unknown:
        raise ValueError(f"grid variant(s) {unknown}: expected some of {', '.join(variants)}")
    rows = []
    for name in ["book", *[n for n in (names or variants) if n != "book"]]:
        grid = grid_reference("rigid", nx, cache=cache, progress=False, changes=variants[name])
        x, y = grid.nodes()
        mid = mid_height_row(y)
        centres = roll_centres(grid.fields()[1][mid], x[mid])
        to_wall = centre_to_wall(grid.fields()[1][mid], x[mid])
        rows.append({"variant": name, "ke_book": grid.ke_book, "ke_change": grid.ke_book / rows[0]["ke_book"] - 1
                     if rows else 0.0, "roll_centres": " ".join(f"{c:.3f}" for c in centres),
                     "centre_to_wall": to_wall, "centre_move": to_wall - rows[0]["centre_to_wall"] if rows else 0.0,
                     "nusselt_bottom": grid.final["nusselt_bottom"], "nusselt_top": grid.final["nusselt_top"],
                     "wall_seconds": grid.wall_seconds})
    echo(markdown_table(rows))
    return rows


def grid_relaxation(shift=1.9, t_end=900.0, every=150.0, nx=100, cache=Path("runs/grid-cache"),
                    echo=print) -> list[dict]:
    """The grid started from its own steady state with its roll centres moved `shift` book lengths towards the side
    walls (`warped_flow`; 1.9 is the offset SPAM holds at N = 2450): where they are every `every` time units. If
    they return fast, SPAM's offset is held by a force of its scheme, not left over from its start."""
    from comparisons.rayleigh_benard import grid_reference, roll_centres, warped_flow
    from comparisons.rayleigh_benard.scaling import SCENES
    from comparisons.report import markdown_table
    from comparisons.solvers import load_scene
    from continuum.fd import solver

    grid = grid_reference("rigid", nx, cache=cache, progress=False)
    x, y = grid.nodes()
    mid = mid_height_row(y)
    left, right = roll_centres(grid.fields()[1][mid], x[mid])
    vx, vy, e = warped_flow(grid, [left - shift, right + shift])
    state = grid.model.pack(grid.model.split(grid.state)[0], vx, vy, e)
    scene = load_scene(SCENES / "book-5.10-grid-rigid.toml", {"resolution.nx": nx, "resolution.ny": nx // 2,
                                                             "time.t_end": every, "time.stop_at_steady": False})
    rows = [{"time": 0.0, "centre_to_wall": centre_to_wall(vy[mid], x[mid])}]
    for k in range(int(round(t_end / every))):
        state = solver.run(scene, out_dir=None, progress=False, state=state).state
        vy = grid.model.split(state)[2]
        rows.append({"time": (k + 1) * every, "centre_to_wall": centre_to_wall(vy[mid], x[mid])})
    for row in rows:
        row["offset"] = row["centre_to_wall"] - centre_to_wall(grid.fields()[1][mid], x[mid])
    echo(markdown_table(rows))
    return rows


#: one change each of SPAM's particle scheme (on top of the study's remedy): the shifting's strength and its
#: convective corrections, the energy-conserving (adjoint) work of the difference pressure, the kernel-gradient
#: correction of the pressure force (spam/gradient_correction.py), the book's two-pass viscosity and conduction
#: instead of the pair forms, and the mirror images' pressure from their own state instead of hydrostatic
SPAM_VARIANTS: dict[str, dict] = {
    "as given": {},
    "shifting coefficient 0.05": {"effects.particle_shifting.coefficient": 0.05},
    "shifting coefficient 0.2": {"effects.particle_shifting.coefficient": 0.2},
    "shifting without convective corrections": {"effects.particle_shifting.convective_correction": False},
    "conservative work": {"effects.pressure.energy": "conservative"},
    "kernel-gradient correction": {"effects.pressure.correction": "kernel"},
    "two-pass transport": {"effects.viscosity.form": "gradient", "effects.heat_conduction.form": "gradient"},
    "image pressure from state": {"effects.pressure.images": "state"},
    "Wendland C4 kernel": {"resolution.kernel": "wendland_c4"},
    "Wendland C4 density sum": {"resolution.density_kernel": "wendland_c4"},
    "Wendland C4 forces, Lucy density sum": {"resolution.kernel": "wendland_c4", "resolution.density_kernel": "lucy"},
    "Wendland C4 viscosity and conduction": {"resolution.transport_kernel": "wendland_c4"},
    "Wendland C4 shifting": {"resolution.shifting_kernel": "wendland_c4"},
    "Shepard-normalised density": {"resolution.density": "normalised"},
}


@dataclass(frozen=True)
class Variant(Case):
    """A case of the comparison with scene keys changed ({dotted key: value} as sorted pairs)."""

    changes: tuple = ()

    def scene(self, options):
        return super().scene(options).replace(dict(self.changes))


def centre_to_wall(vy, x) -> float:
    """The mean distance of the two roll centres at mid-height (`vy` the vertical velocity on the node row `x`)
    from their side walls; NaN unless there are two."""
    from comparisons.rayleigh_benard import roll_centres

    centres = roll_centres(vy, x)
    return float(np.mean(np.minimum(centres - x[0], x[-1] - centres))) if centres.size == 2 else float("nan")


def spam_sensitivity(N=2500, h_dx=2.523, t_book=900.0, remedy="recommended+shifting", names=None,
                     out=Path("runs/spam-sensitivity"), echo=print) -> list[dict]:
    """SPAM from the grid's steady state with one setting of its scheme changed (`SPAM_VARIANTS`): where its roll
    centres settle (`centre_to_wall`, the mean over the snapshots of the run's second half, `centre_spread` their
    standard deviation about it, how far the rolls wander; the grid's centres are at 24.649),
    its KE, Nusselt numbers and energy budget; a variant that blows up gets a row saying where and when, and the
    study goes on. Runs are kept in `out`/runs, so a rerun reuses them."""
    from comparisons.rayleigh_benard import H0, grid_reference, spam_on_grid
    from comparisons.rayleigh_benard.sweep import Options, run_spam
    from comparisons.report import markdown_table
    from comparisons.runstore import RunStore
    from spam.core.result.result import SimulationError
    from spam.core.scene import SceneError
    from spam.diagnostics import shifting_speed
    from spam.interpolation import ParticleSampler

    unknown = sorted(set(names or ()) - set(SPAM_VARIANTS))
    if unknown:
        raise ValueError(f"SPAM variant(s) {unknown}: expected some of {', '.join(SPAM_VARIANTS)}")
    options = Options("rigid", "grid", 0.2, t_book)
    variants = {name: Variant(N, h_dx, "dynamic", remedy, changes=tuple(sorted(SPAM_VARIANTS[name].items())))
                for name in names or SPAM_VARIANTS}
    invalid = {}
    for name, variant in variants.items():  # every scene checked before the first hour-long run
        try:
            variant.scene(options)
        except SceneError as exc:
            invalid[name] = str(exc)
    if invalid:
        raise ValueError(f"SPAM variant(s) not valid on remedy {remedy!r}: "
                         + "; ".join(f"{name!r}: {why}" for name, why in invalid.items()))
    out = Path(out)
    grid = grid_reference("rigid", 100, cache=out / "cache", progress=False)
    gx, gy = grid.nodes()
    mid = mid_height_row(gy)
    store = RunStore(out / "runs", echo=echo)
    rows = []
    for name, variant in variants.items():
        try:
            run = run_spam(variant, grid, options, store, progress=False)
        except SimulationError as exc:  # a variant that blows up is a finding: its row says where and when
            rows.append({"variant": name, "centre_to_wall": float("nan"), "stopped": str(exc).split(";")[0]})
            continue
        result, row = run["result"], run["row"]
        scale = H0 / (result.scene.domain.upper[1] - result.scene.domain.lower[1])
        late = [centre_to_wall(spam_on_grid(ParticleSampler(result.rates, result.snapshot_arrays(i)["y"],
                                                            snap["time"]), grid, scale)[1][mid], gx[mid])
                for i, snap in enumerate(result.snapshots) if snap["time"] * scale >= 0.5 * t_book]
        rows.append({"variant": name, "centre_to_wall": float(np.nanmean(late)),
                     "centre_spread": float(np.nanstd(late)), "ke_book": row["ke_book"],
                     "ke_field_error": row["ke_field_error"], "velocity_l2": row["velocity_l2"],
                     "velocity_l2_aligned": row["velocity_l2_aligned"], "nusselt_bottom": row["nusselt_bottom"],
                     "nusselt_top": row["nusselt_top"], "budget_residual": row["budget_residual"],
                     "first_moment": row["first_moment"],
                     "shift_speed": shifting_speed(result.rates, result.state, result.series["time"][-1]),
                     "wall_seconds": row["wall_seconds"], "stopped": ""})
    echo(markdown_table(rows, next((list(r) for r in rows if "ke_book" in r), None)))
    return rows
