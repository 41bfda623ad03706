"""The Rayleigh-Benard model of book 2.12: state layout, right-hand side, stable time step and diagnostics.

State vector y = [rho (zones), v_x, v_y, e (nodes), budget]: the budget integrates the heat that entered through
each wall (floor, ceiling, left and right side), the work done by gravity and the heat of a source, so RK4
integrates the energy budget with the same accuracy as the fields.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from continuum.fd import rates as kernels
from continuum.fd.grid import Grid

#: 2D ideal gas with k = m = 1 (book 2.12; SPEC B.6.12): c_v = 1, c_p = 2, adiabatic index 2
C_V = 1.0
C_P = 2.0
GAMMA = C_P / C_V
#: RK4 stability limits on the negative real axis and on the imaginary axis (SPEC A.13.4)
RK4_REAL_LIMIT = 2.7853
RK4_IMAGINARY_LIMIT = 2.0 * np.sqrt(2.0)
#: the time integrals carried in the state, each the integral of the rate of the same name without `budget_`: the
#: heat entering the fluid through each wall (the per-wall names of every solver's series), gravity's work, the
#: source's heat
BUDGET_TERMS = ("budget_heat_y_lower", "budget_heat_y_upper", "budget_heat_x_lower", "budget_heat_x_upper",
                "budget_gravity_work", "budget_source_heat")
BUDGET = len(BUDGET_TERMS)


@dataclass
class Model:
    """Grid, transport and gravity of one scene, with preallocated work arrays."""

    grid: Grid
    nu: float | None = None        # kinematic viscosity (eta = rho nu), book choice
    eta: float | None = None       # or constant shear viscosity
    diffusivity: float | None = None  # D_T (kappa = rho c_v D_T), book choice
    kappa: float | None = None     # or constant conductivity
    gravity: tuple[float, float] = (0.0, 0.0)
    side_conducting: bool = False  # rigid sides: hold T (True) or insulate (False)
    heat_source: float = 0.0       # uniform heat per unit volume and time, on every node whose T is not held
    zone: np.ndarray = field(init=False, repr=False)
    _out: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        self.zone = np.zeros((kernels.ZONE_FIELDS, *self.grid.zone_shape))
        self._out = np.zeros(self.size)

    # -- layout -------------------------------------------------------------------------------
    @property
    def size(self) -> int:
        nz = self.grid.nx * self.grid.ny
        nn = int(np.prod(self.grid.node_shape))
        return nz + 3 * nn + BUDGET

    def split(self, y: np.ndarray):
        """Views (rho, vx, vy, e, budget) into a state or rate vector."""
        g = self.grid
        nz = g.nx * g.ny
        nn = int(np.prod(g.node_shape))
        rho = y[:nz].reshape(g.zone_shape)
        vx, vy, e = (y[nz + k * nn: nz + (k + 1) * nn].reshape(g.node_shape) for k in range(3))
        return rho, vx, vy, e, y[nz + 3 * nn:]

    def pack(self, rho, vx, vy, e) -> np.ndarray:
        return np.concatenate([np.ravel(rho), np.ravel(vx), np.ravel(vy), np.ravel(e), np.zeros(BUDGET)])

    # -- right-hand side -------------------------------------------------------------------------
    def rates(self, y: np.ndarray, t: float = 0.0) -> np.ndarray:
        """dy/dt (book 2.12, three steps); the returned buffer is reused by the next call."""
        rho, vx, vy, e, _ = self.split(y)
        drho, dvx, dvy, de, dbudget = self.split(self._out)
        g = self.grid
        zone_pass, node_pass = kernels.kernels_for(g.nx * g.ny)
        grid = (g.dx, g.dy, g.periodic, self.side_conducting)
        gravity = (float(self.gravity[0]), float(self.gravity[1]))
        viscosity = (self.viscous, self.nu is not None, self.nu if self.nu is not None else (self.eta or 0.0))
        conduction = (self.conducting, self.diffusivity is not None,
                      C_V * self.diffusivity if self.diffusivity is not None else (self.kappa or 0.0))
        dbudget[:5] = zone_pass(rho, vx, vy, e, grid, viscosity, conduction, gravity, self.zone, drho)
        node_pass(rho, vx, vy, self.zone, grid, gravity, dvx, dvy, de)
        dbudget[5] = self._add_heat_source(rho, de) if self.heat_source else 0.0
        return self._out

    def _add_heat_source(self, rho, de) -> float:
        """de/dt += q / rho_node on the nodes whose temperature is not held (not the walls, nor conducting sides);
        returns the heat it adds per unit time, by the zone sums the energy is measured with."""
        g = self.grid
        padded = np.pad(rho, ((1, 1), (0, 0)), mode="edge")
        padded = np.concatenate([padded[:, -1:], padded], axis=1) if g.periodic else \
            np.pad(padded, ((0, 0), (1, 1)), mode="edge")
        node_rho = 0.25 * (padded[1:, 1:] + padded[1:, :-1] + padded[:-1, 1:] + padded[:-1, :-1])
        source = np.zeros(g.node_shape)
        inner = slice(1, -1) if (self.side_conducting and not g.periodic) else slice(None)
        source[1:-1, inner] = self.heat_source / node_rho[1:-1, inner]
        de += source
        return float(np.sum(rho * g.zone_average(source))) * g.dx * g.dy

    @property
    def viscous(self) -> bool:
        return self.nu is not None or self.eta is not None

    @property
    def conducting(self) -> bool:
        return self.diffusivity is not None or self.kappa is not None

    # -- time step ----------------------------------------------------------------------------------
    def stable_dt(self, y: np.ndarray) -> dict:
        """Acoustic and diffusive RK4 limits for the state y (SPEC A.13.4, B.6.8).

        Sound: the staggered gradient/divergence pair has the largest eigenvalue 2 (c + |v|) / h on the imaginary
        axis. Diffusion: bounded by 8 D / h^2 on the real axis (the conduction symbol alone peaks at 4 D / h^2; the
        viscous operator with its cross terms is larger). The bound is about 1.5x safe: at h = 0.5, nu = 0.4 it
        gives 0.218, and dt = 0.30 runs stably where 0.35 does not.
        """
        rho, vx, vy, e, _ = self.split(y)
        g = self.grid
        h = min(g.dx, g.dy)
        sound = np.sqrt(GAMMA * np.max(e)) + np.sqrt(np.max(vx ** 2 + vy ** 2))
        rho_min = float(np.min(rho))
        nu = self.nu if self.nu is not None else (self.eta / rho_min if self.eta is not None else 0.0)
        dt_ = self.diffusivity if self.diffusivity is not None else (
            self.kappa / (C_V * rho_min) if self.kappa is not None else 0.0)
        dmax = max(nu, dt_)
        acoustic = RK4_IMAGINARY_LIMIT * h / (2.0 * sound)
        diffusive = RK4_REAL_LIMIT * h * h / (8.0 * dmax) if dmax > 0 else np.inf
        return {"acoustic": float(acoustic), "diffusive": float(diffusive)}

    # -- diagnostics ---------------------------------------------------------------------------------
    def zone_fields(self, y: np.ndarray) -> dict:
        """Zone-centred stress and heat flux of the state y (step 2 of the right-hand side)."""
        self.rates(y)
        z = self.zone
        return {"sigma_xx": z[kernels.SXX].copy(), "sigma_xy": z[kernels.SXY].copy(),
                "sigma_yy": z[kernels.SYY].copy(), "Q_x": z[kernels.QX].copy(), "Q_y": z[kernels.QY].copy()}

    def diagnostics(self, y: np.ndarray, conduction_flux: float) -> dict:
        """Kinetic energy (book: sum over zones of rho v^2/2 dA), the heat entering through each wall now, Nusselt
        numbers, max speed, mass and the energy budget's integrals (`BUDGET_TERMS`).

        `conduction_flux` is the wall heat flux of the conducting rest state (kappa Delta T / H), so Nu = 1 at rest.
        """
        rho, vx, vy, e, budget = self.split(y)
        g = self.grid
        area = g.dx * g.dy
        v2 = g.zone_average(vx ** 2 + vy ** 2)
        kinetic = 0.5 * float(np.sum(rho * v2)) * area
        internal = C_V * float(np.sum(rho * g.zone_average(e))) * area
        heat = dict(zip(("heat_y_lower", "heat_y_upper", "heat_x_lower", "heat_x_upper"),
                        map(float, self.split(self.rates(y))[4][:4])))
        return {
            "kinetic_energy": kinetic,
            "internal_energy": internal,
            "mass": float(np.sum(rho)) * area,
            "max_speed": float(np.sqrt(np.max(vx ** 2 + vy ** 2))),
            **heat,
            "nusselt_bottom": heat["heat_y_lower"] / (g.width * conduction_flux),
            "nusselt_top": -heat["heat_y_upper"] / (g.width * conduction_flux),
            **dict(zip(BUDGET_TERMS, map(float, budget))),
        }
