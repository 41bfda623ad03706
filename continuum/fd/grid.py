"""The staggered square mesh of book 2.12: density at zone centres, velocity and energy at the nodes (zone corners).

Zone (j, i) spans nodes (j, i), (j, i+1), (j+1, i), (j+1, i+1). With periodic sides there are nx node columns
(column nx is column 0); with rigid sides there are nx + 1. Rows: ny zones, ny + 1 nodes (walls at rows 0 and ny).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Grid:
    """A box [x0, x1] x [y0, y1] cut into nx x ny square-or-rectangular zones."""

    nx: int
    ny: int
    lower: tuple[float, float]
    upper: tuple[float, float]
    periodic: bool

    @property
    def dx(self) -> float:
        return (self.upper[0] - self.lower[0]) / self.nx

    @property
    def dy(self) -> float:
        return (self.upper[1] - self.lower[1]) / self.ny

    @property
    def width(self) -> float:
        return self.upper[0] - self.lower[0]

    @property
    def height(self) -> float:
        return self.upper[1] - self.lower[1]

    @property
    def node_columns(self) -> int:
        return self.nx if self.periodic else self.nx + 1

    @property
    def zone_shape(self) -> tuple[int, int]:
        return (self.ny, self.nx)

    @property
    def node_shape(self) -> tuple[int, int]:
        return (self.ny + 1, self.node_columns)

    def node_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, y) of every node, each of node_shape."""
        x = self.lower[0] + self.dx * np.arange(self.node_columns)
        y = self.lower[1] + self.dy * np.arange(self.ny + 1)
        return np.meshgrid(x, y)

    def interpolate(self, node_field: np.ndarray, points) -> np.ndarray:
        """Bilinear values of a nodal field at points (n x 2); points beyond the box are moved onto its edge."""
        from scipy.interpolate import RegularGridInterpolator

        xs = self.lower[0] + self.dx * np.arange(self.nx + 1)
        ys = self.lower[1] + self.dy * np.arange(self.ny + 1)
        pts = np.column_stack([np.clip(points[:, 1], ys[0], ys[-1]), np.clip(points[:, 0], xs[0], xs[-1])])
        f = np.concatenate([node_field, node_field[:, :1]], axis=1) if self.periodic else node_field
        return RegularGridInterpolator((ys, xs), f)(pts)

    def zone_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, y) of every zone centre, each of zone_shape."""
        x = self.lower[0] + self.dx * (np.arange(self.nx) + 0.5)
        y = self.lower[1] + self.dy * (np.arange(self.ny) + 0.5)
        return np.meshgrid(x, y)

    def zone_average(self, node_field: np.ndarray) -> np.ndarray:
        """Four-corner average of a nodal field, at the zone centres."""
        f = node_field if not self.periodic else np.concatenate([node_field, node_field[:, :1]], axis=1)
        return 0.25 * (f[:-1, :-1] + f[:-1, 1:] + f[1:, :-1] + f[1:, 1:])

    def mesh(self, node_fields: dict, zone_fields: dict):
        """A meshio quad mesh of the full box (periodic seam duplicated) carrying node and zone data."""
        import meshio

        cols = self.nx + 1
        x = self.lower[0] + self.dx * np.arange(cols)
        y = self.lower[1] + self.dy * np.arange(self.ny + 1)
        X, Y = np.meshgrid(x, y)
        points = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
        j, i = np.meshgrid(np.arange(self.ny), np.arange(self.nx), indexing="ij")
        sw = (j * cols + i).ravel()
        quads = np.column_stack([sw, sw + 1, sw + 1 + cols, sw + cols])

        def full(f):
            f = np.asarray(f)
            return np.concatenate([f, f[:, :1]], axis=1) if self.periodic else f

        point_data = {k: np.ascontiguousarray(full(v).reshape(X.size, *np.shape(v)[2:])) for k, v in
                      node_fields.items()}
        cell_data = {k: [np.ascontiguousarray(np.asarray(v).reshape(self.nx * self.ny, *np.shape(v)[2:]))]
                     for k, v in zone_fields.items()}
        return meshio.Mesh(points, [("quad", quads)], point_data=point_data, cell_data=cell_data)
