"""The stationary Lucy-fluid shockwave [book 7.9, Fig. 7.9]: `spamcv reproduce fig7.9`.

data/scenes/book-7.9-lucy-shockwave.toml: cold lattice in at u_s, hot fluid out at u_s - u_p
(spam/effects/inflow_outflow.py), SPAM with P = rho^2/2, i.e. MD with phi = w. Once the start-up piston has
stopped, snapshots are averaged in slabs of width `BIN` between the two held zones. Per slab, with the particles'
velocities v and internal energies e_i = rho_i/2 per unit mass, the pair virials W = r_ij F_ij split along each
bond by its x-overlap with the slab (`bonds`), A the slab's area and <> the slab mean:

* rho = sum m / A, u = <v_x>, kT_xx = <(v_x - u)^2>, kT_yy = <(v_y - <v_y>)^2>, T = (T_xx + T_yy)/2;
* P_ab = (sum m dv_a dv_b + sum W_ab) / A, e = (T_xx + T_yy)/2 + <e_i> (thermal kinetic + internal);
* the fluxes in the box's frame: mass rho u, momentum P_xx + rho u^2, energy
  J = sum [(m v^2/2 + m e_i) v_x + F_ij . (v_i + v_j)/2 dx_ij] / A, and the comoving heat flux
  Q_x = J - u (rho e + rho u^2/2 + P_xx) (Irving-Kirkwood);
* in the front's frame, moving at the drift w that a slightly mismatched u_s leaves, the three fluxes
  rho (u - w), P_xx + rho (u - w)^2 and (u - w)(rho e + rho (u - w)^2/2 + P_xx) + Q_x are constant through a
  stationary wave [book 7.9, p. 219].

The cold state 0 and the hot state 1 are slab averages away from the front; from them the Hugoniot
e_1 - e_0 = (1/2)(P_1 + P_0)(v_0 - v_1) and, through the whole front, the Rayleigh line
P_xx - P_0 = M^2 (v_0 - v), M = rho_0 (u_s - w), are checked [book 7.9, p. 221].
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from comparisons.figures.plot import plt, save
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import solver
from spam.core.paths import REFERENCE
from spam.kernels import Kernel

SCENE = "book-7.9-lucy-shockwave"
BOOK = json.loads((REFERENCE / "book-7.9-shockwave.json").read_text())
#: slab width of the profiles
BIN = 1.0
#: slabs in the running mean that the widths and the Fourier test read: about one wavelength of the standing
#: density wave behind the front (~6), which would otherwise flip the sign of dT/dx and Q_x slab by slab
WAVE = 7
#: the CI form: a box 6 wide (y) and 60 long (x), the piston from x = 30, to t = 120
QUICK = {"domain.lower": [-20.0, 0.0], "domain.upper": [60.0, 6.0], "initial.counts": [80, 6],
         "initial.origin": [-19.5, 0.5], "effects.inflow_outflow.piston_start": 30.0, "time.t_end": 120.0}


def run(changes: dict | None = None, every: int = 20) -> dict:
    """Run the scene with `changes`, a snapshot every `every` steps, and average its profiles once the start-up
    piston has stopped and the material it pushed has left (module doc)."""
    scene = load_scene(SCENE, {**(changes or {}), "output.snapshots": every})
    r = solver.run(scene, progress=False)
    p = scene.effects.inflow_outflow
    h = scene.resolution.h
    lo, hi = p.entrance + h, scene.domain.upper[0] - h  # between the held zones
    u_out = p.u_s - p.u_p
    t_settled = 2.0 * (hi - p.piston_start) / u_out  # the piston stopped, and what it pushed has left
    width_y = scene.domain.upper[1] - scene.domain.lower[1]
    frames = [(s["time"], r.snapshot_arrays(i)["y"]) for i, s in enumerate(r.snapshots) if s["time"] >= t_settled]
    if len(frames) < 2:
        raise ValueError(f"{SCENE}: t_end = {scene.time.t_end} leaves fewer than two snapshots after the start-up "
                         f"(t > {t_settled:.1f})")
    fields = [r.rates.evaluate(y, t, with_energies=True) for t, y in frames]
    edges = np.arange(lo, hi + 1e-9, BIN)
    kernel = Kernel(scene.resolution.kernel, 2, h)
    prof = profiles(fields, r.model.mass, edges, width_y, scene.domain.lower[1], kernel)
    prof["times"] = np.array([t for t, _ in frames])
    prof["shock_position"] = np.array([shock_position(f["x"][:, 0], lo + h, hi - h, width_y, p.u_s / u_out)
                                       for f in fields])
    prof.update(states(prof, p.u_s, u_out))
    prof.update({"u_s": p.u_s, "u_p": p.u_p, "lo": lo, "hi": hi, "N": r.model.n, "t_end": scene.time.t_end,
                 "width_y": width_y})
    return prof


def bonds(x: np.ndarray, v: np.ndarray, mass: np.ndarray, edges: np.ndarray, width_y: float, y_lower: float,
          kernel: Kernel) -> dict:
    """Slab sums of the pair terms with each pair's share split along its bond by the bond's x-overlap with the
    slab (the volume average of Irving and Kirkwood; averaged over the planes in a slab it is the method of
    planes, so that the momentum flux through a stationary front is constant slab by slab): W_xx = F_x dx,
    W_yy = F_y dy and the work flux F . (v_i + v_j)/2 dx, with the SPAM pair force of P = rho^2/2,
    F_ij = -m_i m_j w'(r) r_ij / r [book 3.11, 7.9]."""
    h = kernel.h
    shifted = np.column_stack([x[:, 0] - x[:, 0].min(), np.mod(x[:, 1] - y_lower, width_y)])
    span = shifted[:, 0].max() + 2.0 * h + 1.0
    pairs = cKDTree(shifted, boxsize=[span, width_y]).query_pairs(h, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    d = x[i] - x[j]
    d[:, 1] -= width_y * np.round(d[:, 1] / width_y)
    r = np.hypot(d[:, 0], d[:, 1])
    F = -(mass[i] * mass[j] * kernel.dw(r) / r)[:, None] * d  # on i from j
    terms = {"Wxx": F[:, 0] * d[:, 0], "Wyy": F[:, 1] * d[:, 1],
             "work": 0.5 * ((v[i] + v[j]) * F).sum(axis=1) * d[:, 0]}
    a, b = np.minimum(x[i, 0], x[j, 0]), np.maximum(x[i, 0], x[j, 0])
    nb, width = edges.size - 1, edges[1] - edges[0]
    first = np.floor((a - edges[0]) / width).astype(int)
    length = np.maximum(b - a, 1e-300)
    sums = {k: np.zeros(nb) for k in terms}
    for step in range(int(np.ceil(h / width)) + 2):
        k = first + step
        inside = (k >= 0) & (k < nb)
        lo, hi = edges[0] + k * width, edges[0] + (k + 1) * width
        share = np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0.0, None) / length
        share = np.where(b - a > 0, share, step == 0)  # a bond normal to x lies in one slab
        for name, value in terms.items():
            np.add.at(sums[name], k[inside], (share * value)[inside])
    return sums


def profiles(fields: list[dict], mass: np.ndarray, edges: np.ndarray, width_y: float, y_lower: float,
             kernel: Kernel) -> dict:
    """Slab averages over the snapshots `fields` (module doc), between `edges`."""
    nb = edges.size - 1
    sums = {k: np.zeros(nb) for k in ("m", "mvx", "mvy", "mvxx", "mvyy", "Wxx", "Wyy", "me", "convected", "work")}
    for f in fields:
        x, v, e = f["x"], f["v"], f["e"]
        for name, value in bonds(x, v, mass, edges, width_y, y_lower, kernel).items():
            sums[name] += value
        k = np.digitize(x[:, 0], edges) - 1
        inside = (k >= 0) & (k < nb)
        k, m, v, e = k[inside], mass[inside], v[inside], e[inside]
        add = lambda name, values: np.add.at(sums[name], k, values)  # noqa: E731
        add("m", m), add("mvx", m * v[:, 0]), add("mvy", m * v[:, 1])
        add("mvxx", m * v[:, 0] ** 2), add("mvyy", m * v[:, 1] ** 2), add("me", m * e)
        add("convected", (0.5 * m * (v * v).sum(axis=1) + m * e) * v[:, 0])
    area = BIN * width_y * len(fields)
    m = np.maximum(sums["m"], 1e-300)
    rho = sums["m"] / area
    u, uy = sums["mvx"] / m, sums["mvy"] / m
    Txx, Tyy = sums["mvxx"] / m - u * u, sums["mvyy"] / m - uy * uy
    Pxx, Pyy = rho * Txx + sums["Wxx"] / area, rho * Tyy + sums["Wyy"] / area
    e = 0.5 * (Txx + Tyy) + sums["me"] / m
    j, pi, J = sums["mvx"] / area, (sums["mvxx"] + sums["Wxx"]) / area, (sums["convected"] + sums["work"]) / area
    Q = J - u * (rho * e + 0.5 * rho * (u * u + uy * uy) + Pxx)  # the energy flux less its convective part
    return {"x": 0.5 * (edges[1:] + edges[:-1]), "rho": rho, "u": u, "T_xx": Txx, "T_yy": Tyy,
            "T": 0.5 * (Txx + Tyy), "P_xx": Pxx, "P_yy": Pyy, "e": e, "Q_x": Q, "mass_flux": j,
            "momentum_flux": pi, "energy_flux": J, "snapshots": len(fields)}


def shock_position(x: np.ndarray, a: float, b: float, width_y: float, compression: float) -> float:
    """Where the front stands: the x that puts the particles between a and b into a density-1 and a
    density-`compression` part (the boundaries' mass balance rho_1 / rho_0 = u_s / (u_s - u_p))."""
    count = np.count_nonzero((x > a) & (x < b)) / width_y
    return float((compression * b - a - count) / (compression - 1.0))


def smooth(y: np.ndarray, n: int) -> np.ndarray:
    """Running mean over n slabs (ends: shorter windows)."""
    k = np.ones(n)
    return np.convolve(y, k, "same") / np.convolve(np.ones_like(y), k, "same")


def states(p: dict, u_s: float, u_out: float) -> dict:
    """The cold and hot states, the front, and the conservation checks of the averaged profiles."""
    x, rho = p["x"], p["rho"]
    rho_s = smooth(rho, 5)
    rho1_bc = u_s / u_out  # what the boundaries' mass balance forces once the front stands still
    centre = float(x[np.argmax(rho_s > 0.5 * (1.0 + rho1_bc))])
    slope = np.gradient(rho_s, x)
    width_slope = float((rho1_bc - 1.0) / slope.max())
    cold = x < centre - 10.0  # the whole inflow side short of the front
    hot = x > centre + 0.5 * (x[-1] - centre)  # the downstream half of the hot side
    s0 = {k: float(p[k][cold].mean()) for k in ("rho", "u", "P_xx", "P_yy", "e", "T")}
    s1 = {k: float(p[k][hot].mean()) for k in ("rho", "u", "P_xx", "P_yy", "e", "T", "T_xx", "T_yy")}
    P0, P1 = 0.5 * (s0["P_xx"] + s0["P_yy"]), 0.5 * (s1["P_xx"] + s1["P_yy"])
    v0, v1 = 1.0 / s0["rho"], 1.0 / s1["rho"]
    hugoniot = 0.5 * (P1 + P0) * (v0 - v1)
    w = float(np.polyfit(p["times"], p["shock_position"], 1)[0])  # the front's drift
    c = p["u"] - w  # the flow speed in the front's frame
    frame = {"mass_flux": p["rho"] * c, "momentum_flux": p["P_xx"] + p["rho"] * c * c,
             "energy_flux": c * (p["rho"] * p["e"] + 0.5 * p["rho"] * c * c + p["P_xx"]) + p["Q_x"]}
    M = s0["rho"] * (s0["u"] - w)
    front = (x > centre - 10.0) & (x < x[-1] - 2.0)
    rayleigh = p["P_xx"] - s0["P_xx"] - M * M * (v0 - 1.0 / p["rho"])
    fluxes = {}
    for name, value in frame.items():
        f = smooth(value, 5)[2:-2]
        fluxes[name] = {"mean": float(f.mean()), "spread": float((f.max() - f.min()) / abs(f.mean())),
                        "cold": float(value[cold].mean()), "hot": float(value[hot].mean()), "profile": value}
    Ts, Qs = smooth(p["T"], WAVE), smooth(p["Q_x"], WAVE)
    dT = np.gradient(Ts, x)
    noneq = smooth(p["P_xx"] - p["P_yy"], WAVE)
    active = np.abs(noneq) > 0.1 * np.abs(noneq).max()
    q_active = np.abs(Qs) > 0.1 * np.abs(Qs).max()
    against = (Qs * dT > 0) & q_active
    anisotropy = smooth(p["T_xx"] - p["T_yy"], WAVE)
    t_active = anisotropy > 0.1 * anisotropy.max()
    dTxx = smooth(p["T_xx"] - p["T_yy"], 5)
    return {"cold": s0, "hot": s1, "P0": P0, "P1": P1, "centre": centre, "drift": w, "width_slope": width_slope,
            "width_stress": float(np.ptp(x[active])) if active.any() else np.nan,
            "width_heat": float(np.ptp(x[q_active])) if q_active.any() else np.nan,
            "width_temperature": float(np.ptp(x[t_active])) if t_active.any() else np.nan,
            "hugoniot_lhs": s1["e"] - s0["e"], "hugoniot_rhs": hugoniot, "mass_flux_M": M,
            "rayleigh_max": float(np.abs(rayleigh[front]).max() / (P1 - P0)), "rayleigh": rayleigh,
            "rayleigh_rms": float(np.sqrt(np.mean(rayleigh[front] ** 2)) / (P1 - P0)),
            "rayleigh_slope": float(-np.polyfit(1.0 / rho, p["P_xx"], 1)[0]),
            "fluxes": fluxes, "T_xx_excess": float(dTxx.max()), "T_xx_excess_at": float(x[np.argmax(dTxx)]),
            "T_xx_max": float(smooth(p["T_xx"], 5).max()), "against_fourier": against,
            "against_span": float(np.ptp(x[against])) if against.any() else 0.0,
            "against_fraction": float(against.sum() / max(q_active.sum(), 1)),
            "leftward_fraction": float((Qs[q_active] < 0).mean()) if q_active.any() else np.nan,
            "Q_min": float(Qs.min()), "Q_max": float(Qs.max()), "cold_mask": cold, "hot_mask": hot}


def figure_7_9(out: Path, quick: bool) -> list[dict]:
    """The book's stationary shock (quick: the 6 x 60 CI box to t = 120; full: 12 x 160 to t = 300): the kinetic
    temperatures T_xx, T_yy, T through the front (Fig. 7.9), density and stresses, heat flux against dT/dx, and
    the three fluxes with the Rayleigh line."""
    p = run(QUICK if quick else {})
    _draw(out, p)
    return _entries(p)


def _draw(out: Path, p: dict):
    """fig7.9.png and its CSV."""
    x = p["x"]
    fig, ((a1, a2), (a3, a4)) = plt.subplots(2, 2, figsize=(13, 8.5))
    for key, style in (("T_xx", "r-"), ("T_yy", "b-"), ("T", "k-")):
        a1.plot(x, smooth(p[key], 3), style, lw=1, label=f"{key} (kinetic, slab mean over 3)")
    a1.set(xlabel="x", ylabel="kT", title="Fig. 7.9: kinetic temperatures through the shock")
    a1.legend(fontsize=7)
    a2.plot(x, p["rho"], "k-", lw=1, label="rho")
    a2.plot(x, p["P_xx"], "r-", lw=1, label="P_xx")
    a2.plot(x, p["P_yy"], "b-", lw=1, label="P_yy")
    a2.axhline(7.0 / 6.0, color="0.5", ls=":", lw=1, label="book P_1 = 7/6")
    a2.axhline(1.5, color="0.5", ls="--", lw=1, label="book rho_1 = 1.5")
    a2.set(xlabel="x", ylabel="rho, P", title=f"density and pressure tensor, front at x = {p['centre']:.0f}")
    a2.legend(fontsize=7)
    Qs, dT = smooth(p["Q_x"], WAVE), np.gradient(smooth(p["T"], WAVE), x)
    a3.plot(x, p["Q_x"], "0.7", lw=0.6, label="Q_x, slabs")
    a3.plot(x, Qs, "k-", lw=1, label=f"Q_x (comoving heat flux), mean over {WAVE} slabs")
    a3.plot(x, dT * np.abs(Qs).max() / max(np.abs(dT).max(), 1e-300), "g--", lw=1,
            label=f"dT/dx (scaled), T averaged over {WAVE} slabs")
    a3.fill_between(x, Qs.min(), Qs.max(), where=p["against_fourier"], color="orange", alpha=0.3,
                    label="Q_x and dT/dx of one sign (against Fourier)")
    a3.set(xlabel="x", ylabel="Q_x", title="heat flux against the temperature gradient")
    a3.legend(fontsize=7)
    for key, style in (("mass_flux", "k-"), ("momentum_flux", "r-"), ("energy_flux", "b-")):
        a4.plot(x, smooth(p["fluxes"][key]["profile"], 5) / p["fluxes"][key]["cold"], style, lw=1,
                label=f"{key} / cold value")
    a4.plot(x, 1.0 + p["rayleigh"] / (p["P1"] - p["P0"]) * 0.1, "g:", lw=1,
            label="Rayleigh-line residual / (P_1 - P_0), x 0.1, + 1")
    a4.set(xlabel="x", ylabel="flux / upstream flux", title=f"conservation in the front's frame (drift "
                                                            f"{p['drift']:+.4f})",
           ylim=(0.95, 1.05))
    a4.legend(fontsize=7)
    fig.suptitle(f"Book 7.9: stationary Lucy-fluid shockwave, u_s = {p['u_s']:.4f}, u_p = {p['u_p']:.4f}, "
                 f"N = {p['N']}, {p['snapshots']} snapshots")
    rows = [{"x": float(x[i]), **{k: float(p[k][i]) for k in ("rho", "u", "T_xx", "T_yy", "T", "P_xx", "P_yy", "e",
                                                              "Q_x")},
             **{f"{k}_front_frame": float(p["fluxes"][k]["profile"][i]) for k in p["fluxes"]}}
            for i in range(x.size)]
    save(fig, out / "fig7.9.png", rows)


def _entries(p: dict) -> list[dict]:
    """The summary's rows: the book's numbers, then the conservation checks."""
    s0, s1, f = p["cold"], p["hot"], p["fluxes"]
    drift = p["drift"]
    e1 = BOOK["energy_estimate"]["e1"]
    P1 = BOOK["energy_estimate"]["P1"]
    entries = [
        book_entry("compression rho_1 / rho_0", BOOK["compression"]["value"], s1["rho"] / s0["rho"],
                   f"p. 223; the boundaries force u_s / (u_s - u_p) = {p['u_s'] / (p['u_s'] - p['u_p']):.4f} once "
                   f"the front stands still (its drift {drift:+.4f} per unit time)"),
        book_entry("hot pressure P_1 = (P_xx + P_yy)/2", P1[0] / P1[1], p["P1"], "p. 223: the ideal-gas Hugoniot "
                   "estimate 7/6, 'agrees very well with the measured pressure'"),
        book_entry("hot energy e_1 (thermal + rho/2)", e1[0] / e1[1], s1["e"], "p. 223: 7/9"),
        book_entry("cold energy e_0", BOOK["energy_estimate"]["e0"], s0["e"], "p. 223: (1/2) sum w ~ 0.5"),
        book_entry("hot kinetic temperature T_1 = (T_xx + T_yy)/2", BOOK["temperature"]["value"], s1["T"],
                   "p. 223 'about 0.85'; the book's own e_1 = 7/9 less the cold part rho_1/2 = 3/4 leaves a thermal "
                   "energy 1/36, so kT_1 ~ 0.028 in these units (k = m = rho_0 = 1)"),
        book_entry("hot T_xx / T_yy (anisotropy left at the analysis window's end)", 1.0,
                   s1["T_xx"] / max(s1["T_yy"], 1e-300), "1 once equilibrated"),
        book_entry("shock width: span of |P_xx - P_yy| > 10 % of its peak", BOOK["width"]["value"],
                   p["width_stress"], "p. 223: the pressure tensor and heat flux equilibrate within distances of "
                   "order 40"),
        book_entry("shock width: span of |Q_x| > 10 % of its peak", BOOK["width"]["value"], p["width_heat"],
                   "p. 223"),
        book_entry("shock width: span of T_xx - T_yy > 10 % of its peak", BOOK["width"]["value"],
                   p["width_temperature"], "Fig. 7.9: the kinetic temperatures' relaxation"),
        book_entry("shock width: density jump / its steepest slope", float("nan"), p["width_slope"], ""),
        book_entry("peak T_xx - T_yy inside the front", float("nan"), p["T_xx_excess"],
                   f"Fig. 7.9: T_xx exceeds T_yy in the front; at x = {p['T_xx_excess_at']:.1f}, front at "
                   f"{p['centre']:.1f}; peak T_xx {p['T_xx_max']:.4f} against T_1 {s1['T']:.4f}"),
        book_entry("span where Q_x and dT/dx have one sign (against Fourier)", float("nan"), p["against_span"],
                   f"p. 224: 'within much of the shockwave'; {100 * p['against_fraction']:.0f} % of the slabs where "
                   f"|Q| > 10 % of its peak; Q_x between {p['Q_min']:.4f} and {p['Q_max']:.4f}"),
        book_entry("fraction of those slabs where the heat flows to the left (Q_x < 0)", 1.0,
                   p["leftward_fraction"], "p. 224: 'always to the left, from hot to cold'"),
        book_entry("Hugoniot: e_1 - e_0 against (1/2)(P_1 + P_0)(v_0 - v_1)", p["hugoniot_rhs"], p["hugoniot_lhs"],
                   "p. 221, from the measured states"),
        book_entry("Rayleigh line: slope -dP_xx/dv of the slabs against M^2", p["mass_flux_M"] ** 2,
                   p["rayleigh_slope"], "p. 221: P_xx - P_0 = M^2 (v_0 - v), M = rho_0 (u_s - drift); a straight-"
                   "line fit through every slab of the window"),
        book_entry("Rayleigh line: rms of P_xx - P_0 - M^2 (v_0 - v) over (P_1 - P_0), front and behind", 0.0,
                   p["rayleigh_rms"], f"p. 221; slabs of width {BIN:g}, largest {p['rayleigh_max']:.3f}: the slab "
                   f"noise of the mass flux"),
    ]
    for name in ("mass_flux", "momentum_flux", "energy_flux"):
        entries.append(book_entry(f"{name.replace('_', ' ')}: hot / cold", 1.0, f[name]["hot"] / f[name]["cold"],
                                  f"p. 219; smoothed over 5 slabs its spread through the window is "
                                  f"{100 * f[name]['spread']:.2f} %"))
    return entries
