"""Grid convergence of the steady Rayleigh-Benard state (book 2.12; SPEC B.6.10) and Richardson extrapolation.

The book refines by doubling L with g ∝ 1/L and nu = D_T ∝ L at unit zones; that is the same problem as refining a
fixed box (dx = W/nx) at fixed nu, D_T, g, in units where lengths and times are both divided by L/L_0 (velocities,
temperatures, Ra and the flow pattern unchanged, KE then already scaled to the 80 x 40 box). We refine the fixed box.
Each level starts from the previous level's steady state interpolated onto the finer mesh.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from continuum.fd import solver
from spam.core.scene import load_scene

QUANTITIES = ("kinetic_energy", "nusselt_mean", "nusselt_superadiabatic")

#: convergence case -> scene file: the book 2.12 cases (80 x 40 box, Ra = 10^4) and the grid references of the
#: SPAM comparison of book 5.10 (100 x 50 box, Ra = 4 x 10^4)
CASES = {
    "periodic": "book-2.12-rayleigh-benard-periodic.toml",
    "rigid-insulated": "book-2.12-rayleigh-benard-rigid-insulated.toml",
    "rigid-conducting": "book-2.12-rayleigh-benard-rigid-conducting.toml",
    "5.10-rigid": "book-5.10-grid-rigid.toml",
    "5.10-periodic": "book-5.10-grid-periodic.toml",
}


def prolong(coarse_model, y, fine_model) -> np.ndarray:
    """Bilinear interpolation of a coarse state onto a finer grid of the same box; mass renormalised exactly."""
    rho, vx, vy, e, _ = coarse_model.split(y)
    cg, fg = coarse_model.grid, fine_model.grid

    def seam(f):
        return np.concatenate([f, f[:, :1]], axis=1) if cg.periodic else f

    xn = cg.lower[0] + cg.dx * np.arange(cg.nx + 1)
    yn = cg.lower[1] + cg.dy * np.arange(cg.ny + 1)
    X, Y = fg.node_coordinates()
    pts = np.column_stack([Y.ravel(), X.ravel()])
    nodes = [RegularGridInterpolator((yn, xn), seam(f))(pts).reshape(X.shape) for f in (vx, vy, e)]
    xz, yz = cg.zone_coordinates()
    Xz, Yz = fg.zone_coordinates()
    zpts = np.column_stack([np.clip(Yz.ravel(), yz[0, 0], yz[-1, 0]), np.clip(Xz.ravel(), xz[0, 0], xz[0, -1])])
    rho_f = RegularGridInterpolator((yz[:, 0], xz[0]), rho)(zpts).reshape(Xz.shape)
    rho_f *= rho.sum() * cg.dx * cg.dy / (rho_f.sum() * fg.dx * fg.dy)
    return fine_model.pack(rho_f, *nodes)


def sweep(scene_path, levels=((40, 20), (80, 40), (160, 80), (320, 160)), changes=None, progress=False,
          out_dir=None) -> list[dict]:
    """Steady state at each resolution (`changes` {dotted key: value} to the scene); one row per level with its
    final diagnostics and wall time."""
    rows = []
    previous = None
    for nx, ny in levels:
        scene = load_scene(scene_path, {**(changes or {}), "resolution.nx": nx, "resolution.ny": ny},
                           solver=solver)
        model, _, _ = solver.build(scene)
        start = None if previous is None else prolong(previous[0], previous[1], model)
        result = solver.run(scene, out_dir=None if out_dir is None else f"{out_dir}/{nx}x{ny}", progress=progress,
                            state=start)
        f = result.final
        rows.append({"nx": nx, "ny": ny, "dx": model.grid.dx, **{q: f[q] for q in QUANTITIES},
                     "nusselt_bottom": f["nusselt_bottom"], "nusselt_top": f["nusselt_top"],
                     "energy_budget_relative": f["energy_budget_relative"], "steady": f["steady"],
                     "time": f["time"], "wall_seconds": result.wall_seconds})
        previous = (model, result.state)
    return rows


def richardson(h, q) -> dict:
    """Observed order and Richardson limit from refinements by 2 (finest first after sorting).

    order p = log2((q_3 - q_2)/(q_2 - q_1)) from the three finest levels, limit q_inf = q_1 + (q_1 - q_2)/(2^p - 1).
    With four levels the same from the three coarsest gives a second estimate; the uncertainties are the differences
    between the two estimates (else the size of the Richardson correction).
    """
    h, q = np.asarray(h, float), np.asarray(q, float)
    order = np.argsort(h)
    h, q = h[order], q[order]

    def triple(a, b, c):
        d1, d2 = b - a, c - b
        p = float(np.log2(d2 / d1)) if d1 != 0 and d2 / d1 > 0 else float("nan")
        pe = p if np.isfinite(p) and p > 0.5 else 2.0
        return p, float(a + (a - b) / (2.0 ** pe - 1.0))

    if len(h) < 3:
        raise ValueError("Richardson extrapolation needs at least three levels")
    p, q_inf = triple(q[0], q[1], q[2])
    out = {"levels": int(len(h)), "order": p, "extrapolated": q_inf, "finest": float(q[0])}
    if len(h) >= 4:
        p2, q_inf2 = triple(q[1], q[2], q[3])
        out.update({"order_uncertainty": abs(p - p2), "uncertainty": abs(q_inf - q_inf2),
                    "order_coarser_triple": p2})
    else:
        out.update({"order_uncertainty": float("nan"), "uncertainty": abs(q_inf - q[0])})
    return out


def converged_entry(rows: list[dict], command: str) -> dict:
    """The reference entry for one side-wall case: per-level rows and the extrapolations of each quantity."""
    h = [r["dx"] for r in rows]
    return {"command": command, "levels": rows,
            **{q: richardson(h, [r[q] for r in rows]) for q in (*QUANTITIES, "energy_budget_relative")}}


def main(argv=None) -> int:
    """python -m continuum.fd.convergence CASE ... --out data/reference/book-2.12-fd-converged.json"""
    import argparse
    import json
    import sys
    from pathlib import Path

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("cases", nargs="+", choices=list(CASES))
    ap.add_argument("--levels", default="40x20,80x40,160x80,320x160")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    levels = [tuple(int(n) for n in lv.split("x")) for lv in args.levels.split(",")]
    out = Path(args.out)
    data = json.loads(out.read_text()) if out.is_file() else {
        "source": "ours: continuum.fd (book 2.12 scheme), the scene's box refined; time.safety = 1.0", "cases": {}}
    command = "python -m continuum.fd.convergence " + " ".join(sys.argv[1:] if argv is None else argv)
    for case in args.cases:
        rows = sweep(CASES[case], levels, changes={"time.safety": 1.0})
        data["cases"][case] = converged_entry(rows, command)
        out.write_text(json.dumps(data, indent=1))
        print(json.dumps({case: {q: data["cases"][case][q] for q in QUANTITIES}}, indent=1), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
