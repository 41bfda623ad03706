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
from continuum.fd.model import BUDGET
from spam.scene import load_scene

QUANTITIES = ("kinetic_energy", "nusselt_mean", "nusselt_superadiabatic")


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


def sweep(scene_path, levels=((40, 20), (80, 40), (160, 80), (320, 160)), overrides=(), progress=False,
          out_dir=None) -> list[dict]:
    """Steady state at each resolution; one row per level with its final diagnostics and wall time."""
    rows = []
    previous = None
    for nx, ny in levels:
        scene = load_scene(scene_path, [*overrides, f"resolution.nx={nx}", f"resolution.ny={ny}"])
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


def richardson(h: np.ndarray, q: np.ndarray) -> dict:
    """Observed order p from the three finest levels (ratio 2), extrapolated limit q_inf = q_1 + (q_1 - q_2)/(2^p - 1),
    and an uncertainty: the spread of q_inf between the finest triple and the order-2 extrapolation of the finest pair.
    """
    h, q = np.asarray(h, float), np.asarray(q, float)
    order = np.argsort(h)
    h, q = h[order], q[order]
    out = {"levels": len(h)}
    if len(h) >= 3:
        d1, d2 = q[1] - q[0], q[2] - q[1]
        p = np.log(abs(d2 / d1)) / np.log(h[1] / h[0]) if d1 != 0 and d2 / d1 > 0 else float("nan")
        out["order"] = float(p)
        if len(h) >= 4:
            d3 = q[3] - q[2]
            p2 = np.log(abs(d3 / d2)) / np.log(h[2] / h[1]) if d2 != 0 and d3 / d2 > 0 else float("nan")
            out["order_coarser_triple"] = float(p2)
        r = h[1] / h[0]
        pe = p if np.isfinite(p) and p > 0.5 else 2.0
        q_inf = q[0] + (q[0] - q[1]) / (r ** pe - 1.0)
        q_inf2 = q[0] + (q[0] - q[1]) / (r ** 2 - 1.0)
        out.update({"extrapolated": float(q_inf), "uncertainty": float(abs(q_inf - q_inf2) + abs(q_inf - q[0]) * 0.1)})
    elif len(h) == 2:
        out["extrapolated"] = float(q[0] + (q[0] - q[1]) / ((h[1] / h[0]) ** 2 - 1.0))
    return out
