"""Book 5.8, "Heat Transfer in One Dimension with SPAM": `spamcv reproduce ex5.8` (the section has no figure).

Steady conduction between a hot wall (x = 0, T = 1.5) and a cold one (x = L, T = 0.5), particles at rest on a unit
lattice, unit diffusivity and heat capacity (data/scenes/book-5.8-heat-1d-{dynamic,static,fixed}.toml), by the
book's two passes (Q_i from the difference sum, T_dot from the symmetric divergence; `form = "gradient"`) and by
the pair form (`form = "pair"`), a second difference like the book's own remedy T_dot = C sum_j (T_j - T_i) w_ij.
Fluxes are in units of the continuum's kappa0 dT / L, kappa0 = rho0 c_v D_T = 1 (one particle per unit length):

* dynamic mirrors continue the linear profile, so it stays steady and each particle's flux is the book's lattice
  sum 1 - h^-4; the heat the walls pass, sum over wall pairs of the divergence term, is (1 - h^-4)^2 / rho^2 with
  the summed density rho = 1 + h^-4 / 4 [book 3.6]: both converge at order 4 in h;
* static mirrors and fixed particles hold the wall temperature; with the two-pass form they excite the
  alternating mode that the flux cannot see [book 5.8: "no heat flux divergence to cause the decay of this mode"];
* with the pair form the static walls add a wall resistance that falls like h / L.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons.convergence import observed_order
from comparisons.figures.plot import plt, save
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import solver
from spam.core.paths import REFERENCE

BOOK = json.loads((REFERENCE / "book-spam-core.json").read_text())["heat_flux_1d"]
WALLS = ("dynamic", "static", "fixed")
FORMS = {"gradient": "book's two passes", "pair": "pair form"}


def conduct(wall: str, form: str, h: float, L: int, t_end: float) -> dict:
    """Run the book-5.8 scene with these walls, conduction form, h and L (= N) to t_end, from the linear profile:
    its particles (x, T, Q) and the heat per unit time the hot and cold walls pass, over kappa0 dT / L."""
    scene = load_scene(f"book-5.8-heat-1d-{wall}", {
        "resolution.h": h, "effects.heat_conduction.form": form, "domain.upper": [float(L)], "initial.counts": [L],
        "time.t_end": t_end})
    b = scene.boundaries
    unit = (b.x_lower.T - b.x_upper.T) / L  # kappa0 dT / L
    r = solver.run(scene, progress=False)
    f = r.rates.evaluate(r.state, r.series["time"][-1])
    n = r.rates.m.n_mobile
    x = f["x"][:n, 0]
    return {"wall": wall, "form": form, "h": h, "L": L, "x": x, "T": f["T"][:n],
            "linear": b.x_lower.T + (b.x_upper.T - b.x_lower.T) * x / L,
            "Q": f["heat_flux"][:n, 0] / unit if "heat_flux" in f else np.full(n, np.nan),
            "hot": r.series["heat_x_lower"][-1] / unit, "cold": -r.series["heat_x_upper"][-1] / unit}


def dynamic_heat(h: float) -> float:
    """The dynamic-mirror wall heat of the two-pass form over kappa0 dT / L: (1 - h^-4)^2 / rho^2, rho = 1 + h^-4/4."""
    return (1.0 - h ** -4) ** 2 / (1.0 + 0.25 * h ** -4) ** 2


def figure_ex_5_8(out: Path, quick: bool) -> list[dict]:
    """Steady 1D conduction between walls with the book's three boundary treatments [book 5.8, 5.10]; quick: L = 10
    for the profiles, h = 2, 3, 4 for the flux, L = 8, 12, 16 at h = 2 for the wall resistance (full: L = 20,
    h = 2 ... 5, L = 20, 40, 80)."""
    L = 10 if quick else 20
    profiles = [conduct(w, form, 2.0, L, (2.0 if quick else 5.0) * L * L) for form in FORMS for w in WALLS]
    hs = (2.0, 3.0, 4.0) if quick else (2.0, 3.0, 4.0, 5.0)
    flux = {form: [conduct("dynamic", form, h, L, 20.0) for h in hs] for form in FORMS}
    Ls = (8, 12, 16) if quick else (20, 40, 80)
    resistance = [conduct("static", "pair", 2.0, n, 1.5 * n * n) for n in Ls]
    bulk = flux["pair"][0]["hot"]  # dynamic mirrors, pair form, h = 2: the same form's bulk conductance
    runs = {"L": L, "profiles": profiles, "hs": hs, "flux": flux, "Ls": Ls, "resistance": resistance, "bulk": bulk}
    _draw(out, runs)
    return _entries(runs)


def _draw(out: Path, runs: dict):
    """ex5.8.png and its CSV: the steady profiles, the dynamic mirrors' flux against h, the wall resistance."""
    L, profiles, hs, flux, Ls, resistance, bulk = (runs[k] for k in ("L", "profiles", "hs", "flux", "Ls",
                                                                     "resistance", "bulk"))
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.5))
    for p in profiles:
        a1.plot(p["x"], p["T"], "o-" if p["form"] == "gradient" else "s--", ms=3, lw=0.8,
                label=f"{p['wall']}, {FORMS[p['form']]}: heat {p['hot']:.3f}")
    a1.plot([0.0, L], [1.5, 0.5], "k:", lw=1, label="continuum: linear, heat 1")
    a1.set(xlabel="x", ylabel="T", title=f"steady profiles, h = 2, L = {L}")
    a1.legend(fontsize=6)
    for form, style in (("gradient", "o"), ("pair", "s")):
        a2.loglog(hs, [1.0 - c["hot"] for c in flux[form]], style, label=f"wall heat, {FORMS[form]}")
    a2.loglog(hs, [1.0 - np.mean(c["Q"]) for c in flux["gradient"]], "^", label="particle flux Q, book's two passes")
    hh = np.linspace(2.0, hs[-1], 50)
    a2.loglog(hh, hh ** -4, "k:", label="book: Q = 1 - h^-4")
    a2.loglog(hh, 1.0 - dynamic_heat(hh), "k--", lw=0.8, label="(1 - h^-4)^2 / rho^2")
    a2.set(xlabel="h", ylabel="1 - flux / (kappa0 dT / L)", title="dynamic mirrors: the linear profile")
    a2.legend(fontsize=7)
    a3.loglog(Ls, [1.0 - c["hot"] / bulk for c in resistance], "s-", label="static mirrors, pair form, h = 2")
    a3.loglog(Ls, (1.0 - resistance[0]["hot"] / bulk) * Ls[0] / np.asarray(Ls, float), "k:", label="~ 1 / L")
    a3.set(xlabel="L = N", ylabel="1 - heat / bulk heat", title="wall resistance")
    a3.legend(fontsize=7)
    fig.suptitle("Book 5.8: heat transfer in one dimension with SPAM, walls at T = 1.5 and 0.5")
    rows = [{"case": f"{c['wall']}-{c['form']}", "h": c["h"], "L": c["L"], "x": xi, "T": Ti, "T_linear": li, "Q": qi,
             "wall_heat": c["hot"]}
            for c in profiles + flux["gradient"] + flux["pair"] + resistance
            for xi, Ti, li, qi in zip(c["x"], c["T"], c["linear"], c["Q"])]
    save(fig, out / "ex5.8.png", rows)


def _entries(runs: dict) -> list[dict]:
    """The summary's rows: the book's lattice flux, the wall heat and its order in h, each wall's heat, the wall
    resistance's order in L."""
    L, profiles, hs, flux, Ls, resistance, bulk = (runs[k] for k in ("L", "profiles", "hs", "flux", "Ls",
                                                                     "resistance", "bulk"))
    entries = []
    for c in flux["gradient"]:
        h = c["h"]
        book = BOOK.get(f"h{h:g}")
        entries.append(book_entry(f"dynamic mirrors, h = {h:g}: particle flux Q / (kappa0 dT / L)",
                                  -book[0] / book[1] if book else 1.0 - h ** -4,
                                  float(np.mean(c["Q"])), f"book: 1 - h^-4; spread over the particles "
                                  f"{np.ptp(c['Q']):.1e}"))
        entries.append(book_entry(f"dynamic mirrors, h = {h:g}: wall heat / (kappa0 dT / L)", dynamic_heat(h),
                                  c["hot"], "(1 - h^-4)^2 / rho^2 with rho = 1 + h^-4/4; continuum 1"))
    for form in FORMS:
        fit = observed_order(hs, [1.0 - c["hot"] for c in flux[form]])
        entries.append(book_entry(f"dynamic mirrors, {FORMS[form]}: observed order in h of 1 - wall heat", 4.0,
                                  fit["order"], f"+- {fit['order_sigma']:.2g}; book: the flux error is h^-4"))
    limits = {("dynamic", "gradient"): "(15/16)^2 / (65/64)^2", ("dynamic", "pair"): "(15/16) / (65/64) = 12/13",
              ("static", "gradient"): "0: for even N every Q_i vanishes in the steady state"}
    for p in profiles:
        exact = limits.get((p["wall"], p["form"]))
        entries.append(book_entry(f"{p['wall']} walls, {FORMS[p['form']]}, h = 2, L = {L}: wall heat", 1.0, p["hot"],
                                  f"continuum 1{'; exact steady state ' + exact if exact else ''}; largest |T - "
                                  f"linear| {np.abs(p['T'] - p['linear']).max():.3f}; cold wall {p['cold']:.4f}"))
    fit = observed_order(Ls, [1.0 - c["hot"] / bulk for c in resistance])
    entries.append(book_entry("static mirrors, pair form, h = 2: observed order in L of the wall resistance "
                              "1 - heat / bulk heat", 1.0, fit["order"], f"+- {fit['order_sigma']:.2g}; L = {Ls}"))
    return entries
