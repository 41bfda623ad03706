"""Book figures made by the particle solvers: `spamcv reproduce fig1.7|fig3.7|fig3.8|fig5.9|fig8.3`.

Each function runs the book's scene from data/scenes/ (with `quick`, the shorter CI variant the tests use),
writes a PNG and the CSV behind it, and returns the quantities compared with the book.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures.plot import curves, plt, save
from comparisons.report import book_entry
from comparisons.solvers import load_scene
from spam import md, solver
from spam.core.paths import SCENES
from spam.kernels import Kernel
from spam.profiles import density_profile


def _run(name, changes: dict, out: Path, module=solver):
    return module.run(load_scene(SCENES / name, changes), out_dir=out / Path(name).stem, progress=True)


def figure_1_7(out: Path, quick: bool) -> list[dict]:
    """Energy history of the 16-particle molecular dynamics with RK4, dt = 0.002, to t = 12 [book 1.9];
    quick: to t = 3."""
    r = _run("book-1.9-molecular-dynamics.toml", {"output.every": 10, **({"time.t_end": 3.0} if quick else {})}, out,
             module=md)
    t, E, K = (np.array(r.series[k]) for k in ("time", "total_energy", "kinetic_energy"))
    curves(out / "fig1.7-energy.png", {"total": (t, E, "-"), "kinetic": (t, K, "--")}, "t", "energy",
           "Book 1.9: 16-particle MD, RK4, dt = 0.002",
           rows=[{"time": a, "total_energy": b, "kinetic_energy": c} for a, b, c in zip(t, E, K)])
    return [book_entry(f"total energy at t = {t[-1]:.3g}", 16.0, E[-1], "RK4 keeps five digits to t = 12 (book 1.9)")]


def figure_3_7(out: Path, quick: bool) -> list[dict]:
    """Density profile of the adiabatic atmosphere, N = 400 (and 1600 unless quick) [book 3.14]."""
    entries = []
    fast = {"time.dt": 0.1, "time.steps": 6000, "effects.damping.tau": 30.0}
    cases = [("book-3.14-adiabatic-atmosphere.toml", 20.0)]
    if not quick:
        cases.append(("book-3.14-adiabatic-atmosphere-1600.toml", 40.0))
    for name, n in cases:
        for label, extra in (("printed core", {}), ("sigma = 0.8", {"effects.core.sigma": 0.8})):
            r = _run(name, {**fast, **extra}, out / label.replace(" ", "_"))
            y = np.arange(0.0, 1.1 * n, 0.5)
            rho = density_profile(r.snapshot_arrays()["x"][:, 1], y, width=n, mirror_at=0.0)
            theory = np.clip(2 * (1 - y / n), 0, None)
            tag = f"fig3.7-N{int(n * n)}-{label.replace(' ', '_')}"
            curves(out / f"{tag}.png", {"SPAM": (y, rho, "-"), "2 (1 - y/n)": (y, theory, "--")}, "y", "density",
                   f"Book 3.14, N = {int(n * n)}, {label}",
                   rows=[{"y": a, "rho": b, "theory": c} for a, b, c in zip(y, rho, theory)])
            mid = np.argmin(np.abs(y - 0.5 * n))
            entries.append(book_entry(f"rho(n/2), N = {int(n * n)}, {label}", 1.0, rho[mid]))
            entries.append(book_entry(f"rho(0.05 n), N = {int(n * n)}, {label}", 1.9,
                                      rho[np.argmin(np.abs(y - 0.05 * n))],
                                      "the printed core caps the floor density (SPEC B.7)" if "printed" in label
                                      else ""))
    return entries


def figure_3_8(out: Path, quick: bool) -> list[dict]:
    """Density profile of the isothermal atmosphere [book 3.15]; quick: N = 400 with g = 1/20."""
    fast = {"time.dt": 0.05, "time.t_end": 400.0, "effects.damping.tau": 20.0, "output.every": 200}
    n = 20.0 if quick else 40.0
    if quick:
        fast.update({"initial.N": 400, "domain.upper": [20.0, 40.0], "effects.gravity.g": [0.0, -0.05]})
    r = _run("book-3.15-isothermal-atmosphere.toml", fast, out)
    y = np.arange(0.0, 2.0 * n, 0.5)
    rho = density_profile(r.snapshot_arrays()["x"][:, 1], y, width=n, mirror_at=0.0)
    theory = np.exp(-y / n)
    curves(out / "fig3.8-profile.png", {"SPAM": (y, rho, "-"), "exp(-y/n)": (y, theory, "--")}, "y", "density",
           f"Book 3.15, N = {int(n * n)}", rows=[{"y": a, "rho": b, "theory": c} for a, b, c in zip(y, rho, theory)])
    fit = (y >= 4.0) & (y <= 1.5 * n)
    slope = np.polyfit(y[fit], np.log(rho[fit]), 1)[0]
    return [book_entry("d ln rho / d y", -1.0 / n, slope)]


def figure_5_9(out: Path, quick: bool) -> list[dict]:
    """Shear stress and energy per particle of the sheared Lucy fluid, N = 2304, strain rate 0.05 [book 5.9]."""
    r = _run("book-5.9-periodic-shear-flow.toml", {"time.t_end": 30.0 if quick else 130.0, "output.every": 10}, out)
    n = r.resolution["N"]
    w0 = Kernel("lucy", 2, 3.0).w0
    t = np.array(r.series["time"])
    e = (np.array(r.series["kinetic_energy"]) + np.array(r.series["internal_energy"]) - n * w0 / 2) / n
    stress = -np.array(r.series["P_xy"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.5))
    a1.plot(t, stress)
    a1.set(xlabel="t", ylabel="-P_xy", title="shear stress")
    a2.plot(t, e)
    a2.set(xlabel="t", ylabel="energy per particle", title="energy")
    fig.suptitle("Book 5.9: N = 2304, strain rate 0.05")
    save(fig, out / "fig5.9.png", [{"time": a, "shear_stress": b, "energy_per_particle": c}
                                   for a, b, c in zip(t, stress, e)])
    entries = [book_entry("energy per particle at t = 0", 0.5, e[0])]
    early = (t >= 10) & (t <= 30)
    entries.append(book_entry("shear stress at the start (t = 10-30)", 0.025, stress[early].mean()))
    late = (e > 0.9) & (e < 1.1)
    if late.any():
        entries.append(book_entry("shear stress at energy 1.0 per particle", 0.25, stress[late].mean()))
    return entries


def figure_8_3(out: Path, quick: bool) -> list[dict]:
    """Kinetic energy of the tensile-instability lattice [book 8.3, Fig. 8.3]: seeds 2^n / 10^6 (n = 1..8; quick:
    n = 4) without a remedy, and the n = 4 seed with each remedy."""
    from spam import stability

    seeds = [2.0 ** 4 / 1e6] if quick else [2.0 ** n / 1e6 for n in range(1, 9)]
    runs = [stability.run("none", s, progress=True) for s in seeds]
    runs += [stability.run(name, 1.6e-5, progress=True) for name in stability.REMEDIES if name != "none"]
    lines, rows = {}, []
    for r in runs:
        label = f"seed {r['seed']:.1e}" if r["remedy"] == "none" else f"{r['remedy']} (seed {r['seed']:.1e})"
        lines[label] = (r["time"], r["kinetic_energy"], "-" if r["remedy"] == "none" else "--")
        rows += [{"remedy": r["remedy"], "seed": r["seed"], "time": t, "kinetic_energy": k}
                 for t, k in zip(r["time"], r["kinetic_energy"])]
    curves(out / "fig8.3-kinetic-energy.png", lines, "t", "kinetic energy",
           "Book Fig. 8.3: tensile instability, 1 % biaxial tension", rows=rows, log=True, size=(7, 4.5),
           legend={"fontsize": 7, "ncol": 2})
    rates = [r["growth_rate"] for r in runs if r["remedy"] == "none"]
    entries = [book_entry("growth rate without a remedy (mean over seeds)", 0.14, float(np.mean(rates)),
                          "book: of the order of the Einstein frequency; SPEC B.22.3 measured 0.13-0.15")]
    for r in runs:
        if r["remedy"] != "none":
            entries.append(book_entry(f"{r['remedy']}: growth rate", float("nan"), r["growth_rate"],
                                      f"largest KE / initial = {r['growth']:.3g}"))
    return entries
