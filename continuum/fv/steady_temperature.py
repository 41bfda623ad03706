"""Steady temperature on the FD steady flow, re-solved with FiPy's finite volumes (cross-check of book 2.12).

Given the FD steady fields rho, v (frozen), solve for T on FiPy cells (= FD zones) the steady energy equation of the
2D ideal gas (c_v = 1), written in conservative form for FiPy's terms:

    0 = div(kappa grad T) - div(c_v rho v T) + [c_v div(rho v) - rho div v] T + Phi,

with Phi = viscous dissipation from the FD velocity gradients, T fixed on the top and bottom walls, periodic or
insulated sides. The pressure work -rho T div v stays implicit in the unknown T. Central-difference convection keeps
the discretisation second order. The FD temperature at zone centres (four-node averages) is compared in L2 and max.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from continuum.fd import rates as kernels
from continuum.fd.model import C_V


def _mesh(grid):
    from fipy import Grid2D, PeriodicGrid2DLeftRight

    cls = PeriodicGrid2DLeftRight if grid.periodic else Grid2D
    return cls(dx=grid.dx, dy=grid.dy, nx=grid.nx, ny=grid.ny) + [[grid.lower[0]], [grid.lower[1]]]


def _at_faces(grid, field, faces):
    """Bilinear interpolation of a nodal FD field at FiPy face centres (periodic in x when the grid is)."""
    f = np.concatenate([field, field[:, :1]], axis=1) if grid.periodic else field
    xn = grid.lower[0] + grid.dx * np.arange(grid.nx + 1)
    yn = grid.lower[1] + grid.dy * np.arange(grid.ny + 1)
    x = faces[0]
    if grid.periodic:
        x = grid.lower[0] + np.mod(x - grid.lower[0], grid.width)
    return RegularGridInterpolator((yn, xn), f)(np.column_stack([faces[1], x]))


def fipy_temperature(model, y, t_bottom: float, t_top: float, side_conducting: bool = False) -> np.ndarray:
    """FiPy steady T at the zone centres, shape (ny, nx), on the FD flow of state y."""
    from fipy import (CellVariable, CentralDifferenceConvectionTerm, DiffusionTerm, FaceVariable,
                      ImplicitSourceTerm)

    grid = model.grid
    rho, vx, vy, e, _ = model.split(y)
    model.rates(y)
    zone = model.zone
    mesh = _mesh(grid)
    faces = np.asarray(mesh.faceCenters)
    rho_c = CellVariable(mesh=mesh, value=rho.ravel())
    v_face = FaceVariable(mesh=mesh, rank=1, value=np.vstack([_at_faces(grid, vx, faces),
                                                            _at_faces(grid, vy, faces)]))
    rho_face = rho_c.arithmeticFaceValue
    mass_flux = rho_face * v_face
    if model.diffusivity is not None:
        kappa = C_V * model.diffusivity * rho_face
    else:
        kappa = model.kappa
    div_v = (zone[kernels.VXX] + zone[kernels.VYY]).ravel()
    pressure = rho.ravel() * grid.zone_average(e).ravel()
    dissipation = zone[kernels.WORK].ravel() + pressure * div_v
    T = CellVariable(mesh=mesh, value=grid.zone_average(e).ravel() / C_V)
    T.constrain(t_bottom, mesh.facesBottom)
    T.constrain(t_top, mesh.facesTop)
    if side_conducting and not grid.periodic:
        ys = np.asarray(mesh.faceCenters[1])
        linear = t_bottom + (t_top - t_bottom) * (ys - grid.lower[1]) / grid.height
        sides = mesh.facesLeft | mesh.facesRight
        T.constrain(linear * np.asarray(sides), sides)
    coeff = C_V * mass_flux.divergence - rho_c * v_face.divergence
    eq = (DiffusionTerm(coeff=kappa) - CentralDifferenceConvectionTerm(coeff=C_V * mass_flux)
          + ImplicitSourceTerm(coeff=coeff) + CellVariable(mesh=mesh, value=dissipation)) == 0
    eq.solve(var=T)
    return np.asarray(T.value).reshape(grid.zone_shape)


def compare(model, y, t_bottom: float, t_top: float, side_conducting: bool = False) -> dict:
    """L2 (root mean square over zones) and max differences between the FiPy and FD zone temperatures."""
    fd = model.grid.zone_average(model.split(y)[3]) / C_V
    fv = fipy_temperature(model, y, t_bottom, t_top, side_conducting)
    d = fv - fd
    return {"l2": float(np.sqrt(np.mean(d ** 2))), "max": float(np.max(np.abs(d))),
            "temperature_range": float(np.ptp(fd))}
