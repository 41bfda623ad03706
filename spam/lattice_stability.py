"""Lattice stability of the Lucy fluid P = rho^2/2 [book 6.11, Figs. 6.4-6.6]: lattice dynamics and the runs.

With P = (B0/2)(rho/rho0)^2 the SPAM force is that of molecular dynamics with the pair potential
phi = m^2 (B0/rho0^2) w(r) [book 3.11], so a perfect periodic lattice at rest is an equilibrium and its harmonic
modes are the eigenvalues omega^2 of the dynamical matrix of phi. A negative eigenvalue is an unstable mode growing
as exp(gamma t), gamma = sqrt(-omega^2), and the kinetic energy as exp(2 gamma t).

A run starts from the lattice at rest with random displacements and measures, from its own trajectory:

* the verdict: a lattice that is a minimum of the potential energy can never hold more kinetic energy than the
  excitation E - E_lattice; the unstable ones release lattice energy, so KE exceeds it;
* the vibration frequency omega = v_rms / u_rms, omega^2 = <sum v^2> / <sum u^2> (time averages, u the
  displacement from the site), which for harmonic motion from rest is the Rayleigh quotient u0.K.u0 / u0.u0 of the
  initial displacement, of expectation the Einstein frequency omega_E^2 = mean omega^2; on the unit 1D chain
  omega_E^2 = 15 (h - 1) / h^4 at integer h, the book's -w''(0) = 15/h^3 (omega ~ sqrt(w'') ~ h^(-3/2)) times
  1 - 1/h;
* the energy drift max |E - E0| / |E0| (book: ten digits).
"""

from __future__ import annotations

import numpy as np

from spam import solver
from spam.diagnostics import diagnostics
from spam.kernels import Kernel
from spam.stability import growth_rate


def _lattice(scene):
    """The perfect lattice of the scene: (state, model, rates) at rest on the sites."""
    return solver.initial_state(scene.replace({"initial.displacement": 0.0}))


def _sites(scene):
    """Site positions, box lengths and particle mass of the scene's perfect lattice."""
    y0, model, _ = _lattice(scene)
    return y0[:, :model.dim], np.asarray(model.boundaries.length[:model.dim], float), float(model.mass[0])


def dynamical_matrix(scene) -> np.ndarray:
    """The (N D x N D) force-constant matrix K of the scene's perfect periodic lattice divided by the mass, for the
    pair potential phi = m^2 (B0/rho0^2) w of the equation of state P = (B0/2)(rho/rho0)^2: u_ddot = -K u."""
    if scene.material.eos != "polytropic":
        raise ValueError(f"lattice dynamics needs material.eos = 'polytropic' (P = rho^2/2), not "
                         f"{scene.material.eos!r}")
    x, L, m = _sites(scene)
    n, dim = x.shape
    w = Kernel(scene.resolution.kernel, dim, scene.resolution.h)
    scale = m * m * scene.material.B0 / scene.material.rho0 ** 2
    r = x[:, None, :] - x[None, :, :]
    r -= L * np.round(r / L)
    d = np.linalg.norm(r, axis=2)
    near = (d > 0) & (d < scene.resolution.h)
    i, j = np.nonzero(near)
    dist = d[i, j]
    e = r[i, j] / dist[:, None]
    d1, d2 = scale * w.dw(dist), scale * w.d2w(dist)
    eye = np.eye(dim)
    phi = d2[:, None, None] * e[:, :, None] * e[:, None, :] + \
        (d1 / dist)[:, None, None] * (eye - e[:, :, None] * e[:, None, :])
    K = np.zeros((n, dim, n, dim))
    np.add.at(K, (i, slice(None), j, slice(None)), -phi)
    np.add.at(K, (i, slice(None), i, slice(None)), phi)
    return K.reshape(n * dim, n * dim) / m


def harmonic_analysis(scene) -> dict:
    """The lattice's harmonic modes: omega^2 of every mode, the Einstein frequency sqrt(mean omega^2), how many
    modes are unstable and the fastest growth rate gamma (0 when stable)."""
    omega2 = np.linalg.eigvalsh(dynamical_matrix(scene))
    scale = max(abs(omega2).max(), 1e-300)
    unstable = omega2 < -1e-10 * scale
    return {"omega2": omega2, "einstein_frequency": float(np.sqrt(omega2.mean())),
            "unstable_modes": int(unstable.sum()), "modes": int(omega2.size),
            "growth_rate": float(np.sqrt(-omega2.min())) if unstable.any() else 0.0}


def _displacements(x, sites, L):
    u = x - sites
    u -= L * np.round(u / L)
    return u - u.mean(axis=0)


def run(scene, snapshots: int = 10, progress: bool = False) -> dict:
    """Run a lattice-stability scene, keeping a snapshot every `snapshots` steps, and measure it (module doc)."""
    scene = scene.replace({"output.snapshots": snapshots})
    y0, model, rates = _lattice(scene)
    sites, L = y0[:, :model.dim], np.asarray(model.boundaries.length[:model.dim], float)
    e_lattice = diagnostics(model, rates.evaluate(y0, 0.0, with_energies=True))["total_energy"]
    result = solver.run(scene, progress=progress)
    t, ke, energy = (np.asarray(result.series[k]) for k in ("time", "kinetic_energy", "total_energy"))
    frames = [result.snapshot_arrays(i) for i in range(len(result.snapshots))]
    u = np.array([_displacements(f["x"], sites, L) for f in frames])
    v = np.array([f["v"] for f in frames])
    u0, K = u[0].ravel(), dynamical_matrix(scene)
    excitation = float(energy[0] - e_lattice)
    return {"scene": scene.name, "h": scene.resolution.h, "time": t, "kinetic_energy": ke, "total_energy": energy,
            "excitation_energy": excitation, "energy_release": float(ke.max() / excitation),
            "stable": bool(ke.max() <= excitation), "growth_rate": growth_rate(t[1:], ke[1:]),
            "energy_drift": float(np.abs(energy - energy[0]).max() / abs(energy[0])),
            "frequency": float(np.sqrt((v ** 2).sum() / (u ** 2).sum())),
            "harmonic_frequency": float(np.sqrt(u0 @ K @ u0 / (u0 @ u0))),
            "rms_displacement": float(np.sqrt((u[-1] ** 2).sum(axis=1).mean())),
            "displacements": u, "sites": sites, "result": result}
