"""Which term stops a Rayleigh-Benard comparison from converging: each SPAM term measured on the particle
arrangement the convection itself made (the final snapshot of every run of a finished comparison), against the
same term on the run's start.

* the arrangement's kernel-moment errors (`spam.diagnostics:moment_errors`): the first moment times grad P = rho g
  is the spurious force of the difference pressure, per unit mass a fraction `first_moment` of g;
* the viscous and conduction operators on a smooth mode u_x = U sin(k y), T' = eps sin(k y) (k = 2 pi / H) in the
  interior: their rate against -nu k^2 and -D_T k^2 (1 = exact), the viscosity and diffusivity the particles
  really have.

    python -m comparisons.diagnose runs/readme/compare-N-recommended

and, for the reference itself, the grid's own field error: other grid levels interpolated onto the 100 x 50
reference's nodes, with the positions of their roll centres,

    python -m comparisons.diagnose --grid-levels 50 200

and how far the grid's roll centres and kinetic energy move when one parameter of the physics changes (the
transport coefficients, gravity, the box's width, the side walls' thermal rule),

    python -m comparisons.diagnose --grid-sensitivity

and where SPAM's roll centres settle when one setting of its scheme changes (comparisons/rayleigh_benard/
sensitivity.py),

    python -m comparisons.diagnose --spam-sensitivity

and the largest Lyapunov exponent of SPAM's convecting rolls against the neighbour count
(comparisons/rayleigh_benard/lyapunov.py),

    python -m comparisons.diagnose --lyapunov 2.5 3 4 --N 1250 --t-end 200
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path

import numpy as np

from spam.core.result.driver import sigterm_interrupts
from comparisons.rayleigh_benard.lyapunov import rayleigh_benard_lyapunov
from comparisons.rayleigh_benard.sensitivity import SPAM_VARIANTS, grid_relaxation, grid_sensitivity, grid_variants, \
    spam_sensitivity


def transport_rates(scene, y: np.ndarray, effect: str) -> dict[str, float]:
    """The rate of a smooth mode f under `effect` alone (viscosity or heat_conduction; every other listed effect
    off) on the arrangement `y`, in units of its continuum rate coefficient (lap f + grad ln rho . grad f) [book
    2.5: eta = rho nu, kappa = rho c_v D_T; grad ln rho fitted locally over each particle's neighbours], in the
    interior (more than 2 h from every wall) and in the band each wall's images reach (floor, ceiling, sides:
    within h of the wall, more than 2 h from the others; NaN where a box has no such wall), with
    `scatter`: the RMS of the interior rates about the fitted one, over the RMS of the exact rate (the
    operator's particle-scale error).

    The modes fit every wall rule's images exactly, so that a wall band's rate is 1 only when the wall passes the
    right momentum or heat: sin(2 pi y / H) in u_x and T' for the interior; its second harmonic for the floor and
    ceiling (odd about both, as no-slip and fixed-temperature mirrors are; the harmonic keeps the density term
    small beside the mode's own); for the sides sin(k x) in u_y and T' = cos(k x) (even, as an insulated mirror
    is; sin for a side wall with a temperature), k = 2 pi n / W the harmonic nearest 4 pi / H."""
    from spam.solver import initial_state

    alone = scene.replace({f"effects.{name}": False for name in scene.effects.keys() if name != effect})
    _, model, rates = initial_state(alone)
    lower, upper, h = np.asarray(scene.domain.lower), np.asarray(scene.domain.upper), scene.resolution.h
    size = upper - lower
    coefficient = scene.effects.viscosity.nu if effect == "viscosity" else scene.effects.heat_conduction.D_T
    near = [(y[:, a] - lower[a] < s * h) | (upper[a] - y[:, a] < s * h) for s in (1, 2) for a in (0, 1)]
    walled = [scene.boundaries[axis] != "periodic" for axis in ("x", "y")]  # the axes that have walls
    far = [~near[2 + a] if walled[a] else np.ones(len(y), bool) for a in (0, 1)]  # 2 h from both walls of axis a
    regions = {"interior": far[0] & far[1],
               "floor": far[0] & (y[:, 1] - lower[1] < h) if walled[1] else None,
               "ceiling": far[0] & (upper[1] - y[:, 1] < h) if walled[1] else None,
               "sides": far[1] & near[0] if walled[0] else None}
    log_rho_slope = _local_gradient(np.log(rates.evaluate(y, 0.0)["rho"][:len(y)]), y[:, :2], h)
    sides_k = 2.0 * np.pi * max(1, round(2.0 * size[0] / size[1])) / size[0]
    rows = {}
    for axis, k, names in ((1, 2.0 * np.pi / size[1], ("interior",)), (1, 4.0 * np.pi / size[1], ("floor", "ceiling")),
                           (0, sides_k, ("sides",))):
        phase = k * (y[:, axis] - lower[axis])
        even = axis == 0 and effect == "heat_conduction" and scene.boundaries.x_lower.temperature == "insulated"
        mode, slope = (np.cos(phase), -k * np.sin(phase)) if even else (np.sin(phase), k * np.cos(phase))
        rate, column = _response(rates, model, y, effect, mode, velocity_axis=1 - axis)
        exact = coefficient * (-k * k * column + 0.01 * slope * log_rho_slope[:, axis])
        for name in names:
            inside = regions[name]
            rows[name] = float("nan") if inside is None or not inside.any() else \
                float((rate[inside] * exact[inside]).sum() / (exact[inside] ** 2).sum())
        if "interior" in names:
            rows["scatter"] = float(np.sqrt(np.mean((rate - rows["interior"] * exact)[regions["interior"]] ** 2)
                                            / np.mean(exact[regions["interior"]] ** 2)))
    return rows


def _local_gradient(f, x, radius):
    """The gradient of a particle field f at every particle by a weighted linear least-squares fit over the
    particles within `radius` (one-sided at a wall, so no image is needed; weights (1 - r/radius)^2)."""
    from scipy.spatial import cKDTree

    i, j = cKDTree(x).query_pairs(radius, output_type="ndarray").T
    i, j = np.concatenate([i, j]), np.concatenate([j, i])
    d = x[j] - x[i]
    w = (1.0 - np.linalg.norm(d, axis=1) / radius) ** 2
    n, dim = x.shape
    moments = np.zeros((n, dim, dim))
    np.add.at(moments, i, w[:, None, None] * d[:, :, None] * d[:, None, :])
    rhs = np.zeros((n, dim))
    np.add.at(rhs, i, (w * (f[j] - f[i]))[:, None] * d)
    return np.linalg.solve(moments, rhs[..., None])[..., 0]


def _response(rates, model, y, effect, mode, velocity_axis):
    """The rate of the perturbation 0.01 mode (in velocity component `velocity_axis`, at rest; or in T on top of
    the state's own temperature) and the perturbation itself, per particle."""
    y = y.copy()  # a perturbed state, so the state's columns are set here (velocity, internal energy)
    y[:, 2:4] = 0.0
    column = 0.01 * mode
    if effect == "viscosity":
        y[:, 2 + velocity_axis] = column
        return rates(y, 0.0)[:, 2 + velocity_axis], column
    before = (model.gamma - 1.0) * rates.internal_energy(rates(y, 0.0))  # the linear response of dT/dt to T'
    rates.internal_energy(y)[:] += column / (model.gamma - 1.0)
    return (model.gamma - 1.0) * rates.internal_energy(rates(y, 0.0)) - before, column


def diagnose(out: Path, echo=print) -> list[dict]:
    """One row per finished SPAM run of the comparison in `out`: moment errors, the shifting's speed over the flow's
    (`spam.diagnostics:shifting_speed`) and the transport rates per region (`transport_rates`) at its start and at
    its end."""
    from comparisons.rayleigh_benard import finished_runs
    from comparisons.report import markdown_table
    from spam.diagnostics import moment_errors, shifting_speed
    from spam.solver import initial_state

    report = json.loads((Path(out) / "comparison.json").read_text())
    rows = []
    for label, folder, run, row, scene in finished_runs(out, report):
        _, _, rates = initial_state(scene)
        for when, snapshot in (("start", run["snapshots"][0]), ("end", run["snapshots"][-1])):
            state = np.load(folder / snapshot["npz"])
            y, t = state["y"], float(state["time"])
            transport = {f"{short}_{region}": rate for effect, short in (("viscosity", "viscous"),
                                                                          ("heat_conduction", "conduction"))
                         for region, rate in transport_rates(scene, y, effect).items()}
            rows.append({"run": label, "when": when, "ke_field_error": row["ke_field_error"],
                         **moment_errors(rates, y, t), "shift_speed": shifting_speed(rates, y, t), **transport})
    echo(markdown_table(rows))
    return rows


def grid_levels(levels, sides="rigid", reference=100, cache=Path("runs/grid-cache"), echo=print) -> list[dict]:
    """The steady grid at each of `levels` (zones across) against the `reference` level the comparison uses: the
    same field errors as a SPAM run's (the level's bilinear fields at the reference's nodes; `roll_shift` on the
    reference's mid-height row) and where the level's roll centres lie on its own mid-height row."""
    from comparisons.rayleigh_benard import compare_fields, grid_reference, roll_centres
    from comparisons.rayleigh_benard.measures import mid_height_row
    from comparisons.report import markdown_table

    base = grid_reference(sides, reference, cache=cache, progress=False)
    gx, gy = base.nodes()
    points = np.column_stack([gx.ravel(), gy.ravel()])
    rows = []
    for nx in sorted({reference, *levels}):
        grid = grid_reference(sides, nx, cache=cache, progress=False)
        f = grid.on_grid(points)
        errors = compare_fields([f[name].reshape(gx.shape) for name in ("velocity_x", "velocity_y", "temperature")],
                                base)
        x, y = grid.nodes()
        mid = mid_height_row(y)
        rows.append({"zones": f"{grid.nx} x {grid.ny}", "ke_book": grid.ke_book, **errors,
                     "roll_centres": " ".join(f"{b:.3f}" for b in roll_centres(grid.fields()[1][mid], x[mid])),
                     "wall_seconds": grid.wall_seconds})
    echo(markdown_table(rows))
    return rows


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m comparisons.diagnose", description=__doc__.split("\n\n")[0])
    p.add_argument("out", nargs="?", help="folder of a finished `spamcv compare rayleigh-benard` run")
    p.add_argument("--grid-levels", type=int, nargs="+", metavar="NX",
                   help="instead: the grid's own field error at these levels (zones across) against 100 x 50")
    p.add_argument("--grid-sensitivity", nargs="*", metavar="VARIANT",
                   help="instead: how far the grid's roll centres and KE move when one parameter changes (all "
                        f"variants, or those named: {', '.join(grid_variants(100))})")
    p.add_argument("--spam-sensitivity", nargs="*", metavar="VARIANT",
                   help="instead: where SPAM's roll centres settle when one setting of its scheme changes (at "
                        f"--N, --h-dx, --remedy, --t-end; all variants, or those named: {', '.join(SPAM_VARIANTS)})")
    p.add_argument("--N", type=int, default=2500,
                   help="--spam-sensitivity, --lyapunov: particle number (default 2500: 2450 on its lattice)")
    p.add_argument("--h-dx", type=float, default=2.523, help="--spam-sensitivity: h/dx (default 2.523)")
    p.add_argument("--remedy", default="recommended+shifting",
                   help="--spam-sensitivity, --lyapunov: the particle scheme (default recommended+shifting)")
    p.add_argument("--t-end", type=float, default=900.0,
                   help="--spam-sensitivity, --lyapunov: book time units (default 900)")
    p.add_argument("--lyapunov", type=float, nargs="+", metavar="H_DX",
                   help="instead: the largest Lyapunov exponent of SPAM's convecting rolls at these h/dx (at --N, "
                        "--remedy, --t-end)")
    p.add_argument("--grid-relaxation", action="store_true",
                   help="instead: how fast the grid's roll centres return after they are moved 1.9 towards the walls")
    args = p.parse_args(argv)
    signal.signal(signal.SIGTERM, sigterm_interrupts)  # a stopped study's runs keep their state and checkpoint
    try:
        return _study(p, args)
    except KeyboardInterrupt:
        print("python -m comparisons.diagnose: interrupted; the runs so far were written", file=sys.stderr)
        return 130


def _study(p, args) -> int:
    """Run the study the options name (`p` the parser, for its one-line errors)."""
    if args.grid_relaxation:
        grid_relaxation()
    elif args.lyapunov:
        if any(r <= 0 for r in args.lyapunov):
            p.error(f"option --lyapunov: h/dx {args.lyapunov} must be positive")
        rayleigh_benard_lyapunov(N=args.N, h_dx=args.lyapunov, t_book=args.t_end, remedy=args.remedy)
    elif args.grid_sensitivity is not None or args.spam_sensitivity is not None:
        study, names, settings = (grid_sensitivity, args.grid_sensitivity, {}) \
            if args.grid_sensitivity is not None else \
            (spam_sensitivity, args.spam_sensitivity,
             {"N": args.N, "h_dx": args.h_dx, "remedy": args.remedy, "t_book": args.t_end})
        try:
            study(names=names or None, **settings)
        except ValueError as exc:
            p.error(f"option --{study.__name__.replace('_', '-')}: {exc}")
    elif args.grid_levels:
        if any(nx < 10 or nx % 2 for nx in args.grid_levels):
            p.error(f"option --grid-levels: {args.grid_levels} must be even zone counts of at least 10")
        grid_levels(args.grid_levels)
    elif args.out:
        diagnose(Path(args.out))
    else:
        p.error("give the folder of a finished comparison, --grid-levels, --grid-sensitivity, --spam-sensitivity or "
                "--lyapunov")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
