"""Verification flows for the SPAM fluid: flows with known solutions, each scaled to a lattice size n.

Every flow is a scene in data/scenes/verify-*.toml at its base size n0. `Flow.scene(n, h_dx, remedy, walls)`
scales it by s = n/n0 in the book's way (lengths, viscosity, diffusivity and run time grow like n, so the same
physical flow is resolved by more particles; book 5.10 scaling), `Flow.start` writes the known initial state into
the solver's state, and `Flow.measure` compares the final state with the known solution. The solutions:

* shear wave: u_x = U sin(k y) decays like exp(-nu k^2 t) exactly (the transverse mode of the linearised
  compressible equations does not couple to the pressure) [book 2.5];
* heat mode and sound wave: the eigenvalues s of the linearised Navier-Stokes-Fourier equations of an ideal gas
  for a mode exp(i k x + s t), `linear_modes` (the real root is the entropy mode, the complex pair the sound);
* Couette and Poiseuille: the steady profiles 2 U y / H - U and g y (H - y) / (2 nu);
* conducting rest state: at rest with the linear temperature and the heat flux kappa Delta T / H [book 5.10];
* lid-driven cavity at Re = 100: no closed form; Ghia, Ghia & Shin's (1982) centreline velocities and primary
  vortex (data/reference/ghia-1982-re100.json), where the particles must put a vortex's centre.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

SCENES = Path(__file__).resolve().parents[2] / "data" / "scenes"
GHIA = Path(__file__).resolve().parents[2] / "data" / "reference" / "ghia-1982-re100.json"

from comparisons.walls import WALLS, wall_choice


def linear_modes(k: float, rho0: float, T0: float, gamma: float, nu: float, D_T: float) -> np.ndarray:
    """Eigenvalues and eigenvectors of d/dt (rho', u', T') for a longitudinal mode exp(i k x) of an ideal gas
    P = rho T with heat capacity c_v = 1/(gamma - 1), kinematic viscosity nu (longitudinal: (2 eta + lambda)/rho
    = nu with lambda = -eta, the 2D default) and diffusivity D_T (kappa = rho c_v D_T) [book 2.5]:

        s rho' = -i k rho0 u',  s u' = -i k (T0 rho' + rho0 T') / rho0 - nu k^2 u',
        s T' = -i k (P0 / (rho0 c_v)) u' - D_T k^2 T'.

    Returns (s, vectors) with the real (entropy) root first, then the sound root with positive frequency."""
    cv = 1.0 / (gamma - 1.0)
    P0 = rho0 * T0
    M = np.array([[0.0, -1j * k * rho0, 0.0],
                  [-1j * k * T0 / rho0, -nu * k * k, -1j * k],
                  [0.0, -1j * k * P0 / (rho0 * cv), -D_T * k * k]])
    s, vec = np.linalg.eig(M)
    order = [int(np.argmin(np.abs(s.imag))), int(np.argmax(s.imag))]
    return s[order], vec[:, order]


def mode_amplitude(values: np.ndarray, x: np.ndarray, k: float) -> complex:
    """(2/N) sum_i values_i exp(-i k x_i): the complex amplitude of the mode exp(i k x)."""
    return complex(2.0 * np.mean(values * np.exp(-1j * k * x)))


@dataclass(frozen=True)
class Flow:
    """One verification flow: its scene, its size n0 in the scene, which wall rules it runs with, and its
    known solution (start and measure)."""

    name: str
    scene_name: str
    n0: int
    scale: tuple  # scene keys multiplied by s = n / n0 (viscosities, diffusivities, run times)
    resolutions: tuple  # full sweep sizes n
    quick: tuple  # quick sizes n (CI)
    start: Callable  # start(flow, scene, y, model, rates): the known initial state, written into y
    measure: Callable  # measure(flow, run) -> {"error": ..., ...}
    walls: tuple = ("periodic",)
    amplitude: float = 0.1
    scaled_axes: tuple = (0, 1)  # box axes that grow with n
    gravity_scaled: bool = False  # g ~ 1/s: g H fixed (book scaling), or Poiseuille's g ~ nu / H^2
    also_ordered: tuple = ()  # measures besides the error whose observed order the sweep reports
    samples: int = 1  # states a steady flow is measured on, evenly over the last fifth of the run

    def scene(self, n: int, h_dx: float, remedy: str = "book", walls: str | None = None):
        """The flow's scene at lattice size n with h/dx, the named particle scheme and wall rule."""
        from spam.remedies import remedy_changes
        from comparisons.solvers import load_scene

        base = load_scene(SCENES / f"{self.scene_name}.toml")
        s = n / self.n0
        upper = list(base.domain.upper)
        counts = list(base.initial.counts)
        for a in self.scaled_axes:
            upper[a] *= s
            counts[a] = int(round(counts[a] * s))
        changes = {"resolution.h": h_dx, "output.snapshots": 0,
                   "scene.name": f"{self.name}-n{n}-h{h_dx:g}-{remedy}" + (f"-{walls}" if walls else ""),
                   "domain.upper": upper, "initial.counts": counts}
        for key in self.scale:
            section, *parts = key.split(".")
            value = getattr(base, section)
            for part in parts:
                value = value[part]
            changes[key] = value * s
        if self.gravity_scaled:
            changes["effects.gravity.g"] = [v / s for v in base.effects.gravity.g]
        if walls and walls != "periodic":
            changes.update(wall_choice(walls).changes(base.material.eos == "ideal_gas"))
        return base.replace({**changes, **remedy_changes(remedy, base.effects.keys())})


@dataclass
class Run:
    """What a measure needs of a finished run: its scene, the states at the start and the end, the model and
    right-hand side, the run time t, the diagnostic series, and the states sampled over the run's last part
    (`Flow.samples`; the end state alone by default)."""

    scene: object
    y0: np.ndarray
    y: np.ndarray
    model: object
    rates: object
    t: float
    series: dict
    samples: tuple = ()


# ---- the known solutions: initial states and measures --------------------------------------------------

def shear_wave_start(flow, scene, y, model, rates):
    L = scene.domain.upper[1] - scene.domain.lower[1]
    D = model.dim
    y[:, D] = flow.amplitude * np.sin(2.0 * np.pi * y[:, 1] / L)


def shear_wave_measure(flow, run) -> dict:
    scene, y, model, t = run.scene, run.y, run.model, run.t
    L = scene.domain.upper[1] - scene.domain.lower[1]
    k, D = 2.0 * np.pi / L, model.dim
    nu = scene.effects.viscosity.nu
    A = mode_amplitude(y[:, D], y[:, 1], k)
    rate = -np.log(abs(A) / flow.amplitude) / t
    residual = y[:, D] - (A * np.exp(1j * k * y[:, 1])).real
    noise = np.sqrt(np.mean(residual ** 2 + y[:, D + 1] ** 2)) / flow.amplitude
    return {"error": rate / (nu * k * k) - 1.0, "measured": rate, "exact": nu * k * k, "noise": float(noise)}


def _gas_mode(scene, model):
    L = scene.domain.upper[0] - scene.domain.lower[0]
    k = 2.0 * np.pi / L
    nu = scene.effects.viscosity.nu
    D_T = scene.effects.heat_conduction.D_T
    T0 = (model.gamma - 1.0) * scene.initial.e
    s, vec = linear_modes(k, scene.initial.density, T0, model.gamma, nu, D_T)
    return k, T0, s, vec


def _eigen_start(flow, scene, y, model, rates, which: int, size_of):
    """Put the eigenvector `which` (0 entropy, 1 sound) of `_gas_mode` on the lattice: particles displaced by
    xi with rho' = -rho0 d xi/dx, then u' and T' at the displaced positions; scaled so that size_of(vector) =
    amplitude."""
    k, T0, s, vec = _gas_mode(scene, model)
    v = vec[:, which] * (flow.amplitude / size_of(vec[:, which], T0))
    rho0, D = scene.initial.density, model.dim
    x = y[:, 0]
    xi = (-v[0] / (1j * k * rho0) * np.exp(1j * k * x)).real
    y[:, 0] = x + xi
    phase = np.exp(1j * k * y[:, 0])
    y[:, D] = (v[1] * phase).real
    rates.internal_energy(y)[:] = (T0 + (v[2] * phase).real) * model.cv
    return v


def heat_mode_start(flow, scene, y, model, rates):
    _eigen_start(flow, scene, y, model, rates, 0, lambda vec, T0: abs(vec[2]) / T0)


def _entropy_amplitude(scene, y, model, rates, k):
    """|mode| of the entropy per unit mass s = c_v ln T - ln rho: the entropy mode alone (sound is isentropic to
    first order, so a sound wave the start excites does not enter)."""
    f = rates.evaluate(y, 0.0)
    T = f["T"][: model.n_mobile]
    entropy = model.cv * np.log(T) - np.log(f["rho"])
    return abs(mode_amplitude(entropy - entropy.mean(), f["x"][:, 0], k))


def heat_mode_measure(flow, run) -> dict:
    scene, model, rates = run.scene, run.model, run.rates
    k, T0, s, vec = _gas_mode(scene, model)
    start = _entropy_amplitude(scene, run.y0, model, rates, k)
    end = _entropy_amplitude(scene, run.y, model, rates, k)
    rate = -np.log(end / start) / run.t
    return {"error": rate / (-s[0].real) - 1.0, "measured": rate, "exact": float(-s[0].real)}


def sound_wave_start(flow, scene, y, model, rates):
    c = np.sqrt(model.gamma * (model.gamma - 1.0) * scene.initial.e)
    _eigen_start(flow, scene, y, model, rates, 1, lambda vec, T0: abs(vec[1]) / c)


def sound_wave_measure(flow, run) -> dict:
    scene, model, y, y0, t = run.scene, run.model, run.y, run.y0, run.t
    k, T0, s, vec = _gas_mode(scene, model)
    D = model.dim
    a0 = mode_amplitude(y0[:, D], y0[:, 0], k)
    a1 = mode_amplitude(y[:, D], y[:, 0], k)
    ratio = a1 / a0
    omega_exact, gamma_exact = s[1].imag, -s[1].real
    turns = np.round((omega_exact * t - np.angle(ratio)) / (2.0 * np.pi))
    omega = (np.angle(ratio) + 2.0 * np.pi * turns) / t
    damping = -np.log(abs(ratio)) / t
    return {"error": omega / omega_exact - 1.0, "measured": omega / k, "exact": omega_exact / k,
            "damping_error": damping / gamma_exact - 1.0, "damping": damping, "damping_exact": gamma_exact}


def _height(scene):
    return scene.domain.upper[1] - scene.domain.lower[1]


def couette_profile(scene, yy):
    U = scene.boundaries.y_upper.wall_velocity[0]
    return U * (2.0 * yy / _height(scene) - 1.0)


def on_profile(profile):
    """A start that puts the moving particles on the steady profile u_x = profile(scene, y)."""
    def start(flow, scene, y, model, rates):
        n = model.n_mobile
        y[:n, model.dim] = profile(scene, y[:n, 1])
    return start


def couette_measure(flow, run) -> dict:
    scene, model, y = run.scene, run.model, run.y
    n, D, H = model.n_mobile, model.dim, _height(scene)
    yy, vx = y[:n, 1], y[:n, D]
    U = scene.boundaries.y_upper.wall_velocity[0]
    inner = np.abs(yy - 0.5 * H) < 0.25 * H
    slope = np.polyfit(yy[inner], vx[inner], 1)[0]
    exact = 2.0 * U / H
    noise = np.sqrt(np.mean((vx - couette_profile(scene, yy)) ** 2)) / U
    return {"error": slope / exact - 1.0, "measured": slope, "exact": exact, "noise": float(noise)}


def poiseuille_profile(scene, yy):
    g, nu, H = scene.effects.gravity.g[0], scene.effects.viscosity.nu, _height(scene)
    return g * yy * (H - yy) / (2.0 * nu)


def poiseuille_measure(flow, run) -> dict:
    scene, model, y = run.scene, run.model, run.y
    n, D, H = model.n_mobile, model.dim, _height(scene)
    yy, vx = y[:n, 1], y[:n, D]
    centre = np.abs(yy - 0.5 * H) <= 1.0  # the rows next to the centreline, against the profile's mean there
    exact = float(np.mean(poiseuille_profile(scene, yy[centre])))
    peak = scene.effects.gravity.g[0] * H * H / (8.0 * scene.effects.viscosity.nu)
    profile = np.sqrt(np.mean((vx - poiseuille_profile(scene, yy)) ** 2)) / peak
    return {"error": float(np.mean(vx[centre])) / exact - 1.0, "measured": float(np.mean(vx[centre])),
            "exact": exact, "profile_l2": float(profile)}


def scene_start(flow, scene, y, model, rates):
    pass  # the scene's own start: the rest state's linear temperature, the cavity at rest


def rest_state_measure(flow, run) -> dict:
    scene, model, rates, y, series = run.scene, run.model, run.rates, run.y, run.series
    n, D, H = model.n_mobile, model.dim, _height(scene)
    T = rates.evaluate(y, run.t)["T"][:n]
    Tb, Tt = scene.initial.temperature
    deviation = np.sqrt(np.mean((T - (Tb + (Tt - Tb) * y[:n, 1] / H)) ** 2)) / abs(Tb - Tt)
    speed = float(np.sqrt((y[:n, D:2 * D] ** 2).sum(axis=1)).max())
    width = scene.domain.upper[0] - scene.domain.lower[0]
    kappa = scene.effects.heat_conduction.D_T * model.cv  # unit mean density
    heat_exact = width * kappa * (Tb - Tt) / H
    tail = slice(len(series["time"]) // 2, None)
    heat = float(np.mean(np.asarray(series["heat_y_lower"])[tail]))
    # the velocity scale is the free-fall speed sqrt(g H) = sqrt(Delta T) of the book scaling
    return {"error": heat / heat_exact - 1.0, "measured": heat, "exact": heat_exact,
            "nusselt": float(np.mean(np.asarray(series["nusselt_bottom"])[tail])),  # the solver's own, tested
            "spurious_speed": speed / np.sqrt(abs(Tb - Tt)), "temperature_deviation": float(deviation)}


def _vortex_centre(sampler, v, L: float, h: float, m: int):
    """The primary vortex of the f0-averaged flow on an m x m mesh of cell centres: the point of least speed within
    h of the minimum of the stream function psi = int_0^y u dy' (psi = 0 on the floor; sought more than h from
    every wall, as the averaged u near the lid does not carry the flux across a vertical line to the precision of
    psi's minimum), placed by a parabola through its mesh neighbours; (x, y) in L and psi there over U L. The least
    speed, not psi's minimum, places it: psi from u alone moves with the averaged field's small divergence."""
    centres = (np.arange(m) + 0.5) / m
    X, Y = np.meshgrid(centres * L, centres * L, indexing="ij")
    points = np.column_stack([X.ravel(), Y.ravel()])
    u, w = (sampler.average(points, v[:, a]).reshape(m, m) for a in (0, 1))
    psi = (np.cumsum(u, axis=1) - 0.5 * u) * (L / m)
    inside = (np.minimum(X, L - X) > h) & (np.minimum(Y, L - Y) > h)
    i, j = np.unravel_index(int(np.argmin(np.where(inside, psi, np.inf))), psi.shape)
    speed = u * u + w * w
    near = np.hypot(X - X[i, j], Y - Y[i, j]) < h
    i, j = np.unravel_index(int(np.argmin(np.where(near, speed, np.inf))), speed.shape)

    def vertex(a, b, c):  # offset of the parabola's vertex through (-1, a), (0, b), (1, c)
        return 0.5 * (a - c) / (a - 2.0 * b + c)

    di, dj = vertex(*speed[i - 1:i + 2, j]), vertex(*speed[i, j - 1:j + 2])
    return (i + 0.5 + di) / m, (j + 0.5 + dj) / m, float(psi[i, j])


def cavity_measure(flow, run) -> dict:
    """Against Ghia et al. (1982) at Re = 100, on the f0-averaged flow of each sampled state (the particle flow's
    own unsteadiness averaged out): the RMS over their interior points of the mean u along the vertical centreline
    and of the mean v along the horizontal one, over the lid speed U (`error`: both lines together); the primary
    vortex's mean place (`_vortex_centre`), its distance from theirs in L (their centre is given to their grid's
    1/128) and the spread of its place over the samples, and its mean stream function against theirs."""
    from spam.interpolation import ParticleSampler

    scene, L = run.scene, _height(run.scene)
    U = scene.boundaries.y_upper.wall_velocity[0]
    ghia = json.loads(GHIA.read_text(encoding="utf-8"))
    yu, u_ref = (np.asarray(ghia["u_vertical_centreline"][k])[1:-1] for k in ("y", "u"))
    xv, v_ref = (np.asarray(ghia["v_horizontal_centreline"][k])[1:-1] for k in ("x", "v"))
    m = 4 * int(round(L / scene.initial.spacing))
    u, w, centres = [], [], []
    for y in run.samples or (run.y,):
        sampler = ParticleSampler(run.rates, y, run.t)
        v = sampler.sources()[1]
        u.append(sampler.average(np.column_stack([np.full_like(yu, 0.5 * L), yu * L]), v[:, 0]) / U)
        w.append(sampler.average(np.column_stack([xv * L, np.full_like(xv, 0.5 * L)]), v[:, 1]) / U)
        centres.append(_vortex_centre(sampler, v, L, scene.resolution.h, m))
    u, w = np.mean(u, axis=0), np.mean(w, axis=0)
    x0, y0, psi = np.mean(centres, axis=0)
    spread = float(np.sqrt(np.mean(np.sum((np.asarray(centres)[:, :2] - (x0, y0)) ** 2, axis=1))))
    vortex = ghia["primary_vortex"]
    return {"error": float(np.sqrt(np.mean(np.concatenate([u - u_ref, w - v_ref]) ** 2))),
            "u_error": float(np.sqrt(np.mean((u - u_ref) ** 2))), "v_error": float(np.sqrt(np.mean((w - v_ref) ** 2))),
            "centre_x": float(x0), "centre_y": float(y0),
            "centre_offset": float(np.hypot(x0 - vortex["x"], y0 - vortex["y"])), "centre_spread": spread,
            "stream_function_error": float(psi / (U * L) / vortex["stream_function"] - 1.0)}


FLOWS = {flow.name: flow for flow in (
    Flow("shear-wave", "verify-shear-wave", 32, ("effects.viscosity.nu", "time.t_end"), (32, 48, 64),
         (16, 24, 32), shear_wave_start, shear_wave_measure, amplitude=0.1),
    Flow("heat-mode", "verify-heat-mode", 32, ("effects.viscosity.nu", "effects.heat_conduction.D_T", "time.t_end"),
         (32, 48, 64), (16, 24, 32), heat_mode_start, heat_mode_measure, amplitude=0.01),
    Flow("sound-wave", "verify-sound-wave", 32,
         ("effects.viscosity.nu", "effects.heat_conduction.D_T", "time.t_end"), (32, 48, 64), (16, 24, 32),
         sound_wave_start, sound_wave_measure, amplitude=1e-3),
    Flow("couette", "verify-couette", 24, ("effects.viscosity.nu", "time.t_end"), (24, 36, 48), (12, 18, 24),
         on_profile(couette_profile), couette_measure, walls=WALLS, amplitude=0.05, scaled_axes=(1,)),
    Flow("poiseuille", "verify-poiseuille", 24, ("effects.viscosity.nu", "time.t_end"), (24, 36, 48), (12, 18, 24),
         on_profile(poiseuille_profile), poiseuille_measure, walls=WALLS, amplitude=0.05, scaled_axes=(1,),
         gravity_scaled=True),
    Flow("rest-state", "verify-rest-state", 25, ("effects.viscosity.nu", "effects.heat_conduction.D_T", "time.t_end"),
         (25, 37, 50), (12, 18, 25), scene_start, rest_state_measure, walls=WALLS, amplitude=0.0,
         gravity_scaled=True),
    Flow("cavity", "verify-cavity", 32, ("effects.viscosity.nu", "time.t_end"), (24, 32, 48), (16, 24, 32),
         scene_start, cavity_measure, walls=("dynamic",), amplitude=0.1,
         also_ordered=("centre_offset", "stream_function_error"), samples=8),
)}
