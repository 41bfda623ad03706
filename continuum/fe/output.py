"""Fields of a body as a meshio mesh (VTU time series through spam.core.result) and off-screen pyvista renders."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from continuum.fe import forces


def cell_fields(body) -> dict:
    """Per-element arrays: stresses, mean stress, plastic strain, alive flag."""
    d = body.diag
    return {
        "sigma_xx": d[:, forces.D_SXX].copy(), "sigma_yy": d[:, forces.D_SYY].copy(),
        "sigma_xy": d[:, forces.D_SXY].copy(), "mean_stress": d[:, forces.D_MEAN_STRESS].copy(),
        "plastic_strain": d[:, forces.D_PLASTIC_STRAIN].copy(), "alive": body.alive.astype(float),
    }


def to_meshio(body):
    """The current configuration with only live elements, point velocity/displacement and cell fields."""
    import meshio

    live = body.alive.astype(bool)
    kind = "quad" if body.t_conn.shape[1] == 4 else "triangle"
    points = np.column_stack([body.x, np.zeros(len(body.x))])
    cells = {k: v[live] for k, v in cell_fields(body).items()}
    return meshio.Mesh(points, [(kind, body.t_conn[live])], cell_data={k: [v] for k, v in cells.items()},
                       point_data={"velocity": body.v.copy(), "displacement": body.x - body.x0})


def state_arrays(body) -> dict:
    """Everything needed to restart or re-plot: nodes, velocities, stresses, plastic strain, alive flags."""
    arrays = {"x": body.x, "v": body.v, "s": body.s, "eps_p": body.eps_p, "alive": body.alive,
              "elastic_work": body.elastic_work}
    if body.projectile is not None:
        arrays["ball_centre"] = body.projectile.centre
        arrays["ball_velocity"] = body.projectile.velocity
    return {k: np.array(v) for k, v in arrays.items()}


def render(body, path, field: str = "plastic_strain", title: str = "", clim=None, disc_outline: bool = True):
    """Off-screen PNG of `field` on the live elements (pyvista + OSMesa), with the rigid disc if any."""
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkOSOpenGLRenderWindow")
    import pyvista as pv

    pv.OFF_SCREEN = True
    grid = pv.from_meshio(to_meshio(body))
    plotter = pv.Plotter(off_screen=True, window_size=(1200, 500))
    plotter.add_mesh(grid, scalars=field, cmap="viridis", clim=clim, show_edges=False,
                     scalar_bar_args={"title": field})
    if disc_outline and body.projectile is not None:
        c = body.projectile.centre
        plotter.add_mesh(pv.Disc(center=(c[0], c[1], 0.01), inner=0.0, outer=body.projectile.radius, c_res=64),
                         color="lightgray")
    if title:
        plotter.add_text(title, font_size=10)
    plotter.view_xy()
    plotter.camera.zoom(1.2)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    plotter.screenshot(str(path))
    plotter.close()
    return Path(path)
