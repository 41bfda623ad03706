"""Conservation diagnostics [book 4.7]: mass, momentum, angular momentum, energies, pressure tensor."""

from __future__ import annotations

import numpy as np


def _add_unit_accounts(model, out: dict) -> None:
    """The series some effect units keep of their own (the 7.7 walls' impulse and energy), with their energies in
    the total."""
    for effect in model.effects:
        if hasattr(effect, "series"):
            account = effect.series()
            out.update(account)
            out["total_energy"] += sum(account[k] for k in getattr(effect, "energy_keys", ()))


def _add_ball(ball: dict, out: dict) -> float:
    """The rigid ball of book 9.11: its position, velocity and momentum, its kinetic and contact energy (which
    count in the totals; returned), and the plate's deflection when measured."""
    for a in range(len(ball["x"])):
        out[f"ball_{'xyz'[a]}"], out[f"ball_v{'xyz'[a]}"] = float(ball["x"][a]), float(ball["v"][a])
        out[f"momentum_{'xyz'[a]}"] += ball["mass"] * float(ball["v"][a])
    out["ball_kinetic_energy"] = 0.5 * ball["mass"] * float(ball["v"] @ ball["v"])
    out["contact_energy"] = ball["contact_energy"]
    if "deflection" in ball:
        out["deflection"], out["body_shift"] = ball["deflection"], ball["body_shift"]
    return out["ball_kinetic_energy"] + out["contact_energy"]


def _add_wall_accounts(model, fields: dict, out: dict) -> None:
    """`heat_<wall>`, `work_<wall>` of each mirror or fixed wall (`x_lower`, ..., the names of every solver's
    series), the energy reflections gave, and the Nusselt numbers."""
    for c, (heat, work) in enumerate(zip(fields["boundary_heat"], fields["boundary_work"])):
        if model.boundaries.kinds[c // 2] in ("mirror", "fixed"):
            wall = f"{'xyz'[c // 2]}_{('lower', 'upper')[c % 2]}"
            out[f"heat_{wall}"], out[f"work_{wall}"] = float(heat), float(work)
    out["reflection_energy"] = fields["reflection_energy"]
    _add_nusselt(model, out)


def _add_nusselt(model, out: dict) -> None:
    """`nusselt_bottom`, `nusselt_top` [book 2.12, 5.10]: the heat entering through the floor (y lower) and leaving
    through the ceiling against the conducting rest state's W kappa Delta T / H, so Nu = 1 at rest, as the grid
    solver reports them; kappa = rho c_v D_T at the mean density when the scene gives D_T. Only in 2D or 3D with
    heat conduction between a floor and a ceiling held at two temperatures."""
    conduction, b = model.effect("heat_conduction"), model.boundaries
    if conduction is None or model.dim < 2:
        return
    held = {w.position: w.T for w in b.walls if w.axis == 1 and w.temperature != "insulated"}
    floor, ceiling = held.get(float(b.lower[1])), held.get(float(b.upper[1]))
    if floor is None or ceiling is None or floor == ceiling:
        return
    volume = float(np.prod(b.length))
    kappa = conduction.kappa if conduction.kappa > 0 else conduction.D_T * model.cv * out["mass"] / volume
    rest = kappa * (floor - ceiling) * volume / b.length[1] ** 2
    out["nusselt_bottom"], out["nusselt_top"] = out["heat_y_lower"] / rest, -out["heat_y_upper"] / rest


def diagnostics(model, fields: dict) -> dict:
    """Global quantities from the per-particle fields of `Rates.evaluate(..., with_energies=True)`.

    In a periodic or sheared box the pressure tensor is P V = sum_i m_i v_i v_i + 1/2 sum_ij r_ij F_ij
    (peculiar velocities; the pair virial includes every SPAM pair force, stress and core alike). Sums run
    over the moving particles (fixed wall particles are boundary, not fluid). With walls, `heat_<wall>` and
    `work_<wall>` are the rates at which each wall heats the fluid and works on it [book 5.10]; with gravity
    the total energy (gravitational included) changes by exactly their sum. Between a heated floor and a cooled
    ceiling, `nusselt_bottom` and `nusselt_top` as the grid solver has them.
    """
    n = model.n_mobile
    m = model.mass[:n]
    x, v = fields["x"][:n], fields["v"][:n]
    b = model.boundaries
    D = model.dim
    out = {"mass": float(m.sum())}
    momentum = (m[:, None] * v).sum(axis=0)
    for a in range(D):
        out[f"momentum_{'xyz'[a]}"] = float(momentum[a])
    if D == 2:
        r = x - 0.5 * (b.lower + b.upper)
        out["angular_momentum"] = float((m * (r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0])).sum())
    kinetic = 0.5 * float((m * (v * v).sum(axis=1)).sum())
    internal = float((m * fields["e"][:n]).sum())
    gravitational = -float((m[:, None] * x * model.gravity).sum()) if model.gravity is not None else 0.0
    core = float(fields["core_energy"].sum()) if fields["core_energy"].size else 0.0
    mirror = float(fields["mirror_energy"].sum()) if fields["mirror_energy"].size else 0.0
    gradient = float(fields["gradient_energy"].sum()) if "gradient_energy" in fields else 0.0
    if gradient:  # the surface and curvature potentials of book 8.2 and 5.7
        out["gradient_energy"] = gradient
    elastic = 0.0
    if "deviator" in fields:  # stored shear energy, sum of m/rho (s_xx^2 + s_xy^2) / (2 eta) [book 9.7]
        s = fields["deviator"][:n]
        elastic = float((m / fields["rho"][:n] * (s[:, 0] ** 2 + s[:, 1] ** 2)).sum()) / (2.0 * model.effect("elasticity").shear_modulus)
        out["elastic_energy"] = elastic
    ball = _add_ball(fields["ball"], out) if "ball" in fields else 0.0
    out.update(kinetic_energy=kinetic, internal_energy=internal, gravitational_energy=gravitational,
               core_energy=core, mirror_energy=mirror,
               total_energy=kinetic + internal + gravitational + core + mirror + elastic + ball + gradient)
    if "boundary_heat" in fields:
        _add_wall_accounts(model, fields, out)
    _add_unit_accounts(model, out)
    out["neighbours"] = float(fields["count"][:n].mean())
    if "rho" in fields:
        out.update(rho_min=float(fields["rho"][:n].min()), rho_max=float(fields["rho"][:n].max()))
    if "T" in fields:
        out["T_mean"] = float(fields["T"][:n].mean())
    if all(k in ("periodic", "sheared") for k in b.kinds):
        P = (np.einsum("i,ia,ib->ab", m, v, v) + fields["virial"].sum(axis=0)) / float(np.prod(b.length))
        out.update({f"P_{'xyz'[a]}{'xyz'[c]}": float(P[a, c]) for a in range(D) for c in range(a, D)})
    return out


def health(fields: dict) -> str | None:
    """None while the state is physical; otherwise what went wrong and at which particle."""
    for name in ("x", "v"):
        bad = ~np.isfinite(fields[name]).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            return f"non-finite {name} at particle {i} (position {fields['x'][i].tolist()})"
    if "ball" in fields and fields["ball"]["inside"] >= 0:
        i = fields["ball"]["inside"]
        return (f"particle {i} at {fields['x'][i].tolist()} passed the contact barrier into the ball "
                f"(centre {fields['ball']['x'].tolist()}): raise projectile.epsilon or lower the time step")
    rho = fields.get("rho", np.ones(1))
    bad = ~(np.isfinite(rho) & (rho > 0))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        return f"density {float(rho[i]):.6g} at particle {i} (position {fields['x'][i].tolist()})"
    if "T" in fields:
        bad = ~(np.isfinite(fields["T"]) & (fields["T"] >= 0))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            return f"temperature {float(fields['T'][i]):.6g} at particle {i} (position {fields['x'][i].tolist()})"
    return None


def energy_budget(series: dict) -> dict:
    """The walled fluid's energy account from a run's time series [book 5.10]: heat and work of each wall,
    integrated in time (trapezoids over the observed samples), against the change of the total energy
    (kinetic + internal + gravitational); `reflections` is the energy that particles reflected at a mirror
    gained (their position jump in the gravitational field). The residual is the quadrature's error."""
    t = np.asarray(series["time"])
    out = {}
    for key in series:
        if key.startswith(("heat_", "work_")):
            out[key] = float(np.trapezoid(series[key], t))
    out["gravity_work"] = -(series["gravitational_energy"][-1] - series["gravitational_energy"][0])
    out["energy_change"] = series["total_energy"][-1] - series["total_energy"][0]
    out["reflections"] = series["reflection_energy"][-1] - series["reflection_energy"][0]
    exchanged = sum(v for k, v in out.items() if k.startswith(("heat_", "work_"))) + out["reflections"]
    out["residual"] = out["energy_change"] - exchanged
    return out


def moment_errors(rates, y: np.ndarray, t: float) -> dict:
    """How far the arrangement is from a lattice, as the pressure forces feel it: the RMS over the particles of
    h |sum_j V_j grad_i w_ij| (the zeroth-moment error the symmetric pressure force multiplies by P, and the
    difference form's energy equation by P v) and of |M_i - I| (the first-moment error the difference form
    multiplies by grad P; spam/gradient_correction.py). Both are zero on a lattice and, at fixed h/dx, do not
    shrink with N once the particles are disordered."""
    zeroth, first = rates.kernel_moments(y, t)
    dim = first.shape[1]
    return {"zeroth_moment": float(np.sqrt(np.mean(np.sum(zeroth ** 2, axis=1))) * rates.m.h),
            "first_moment": float(np.sqrt(np.mean(np.sum((first - np.eye(dim)) ** 2, axis=(1, 2)))))}


def shifting_speed(rates, y: np.ndarray, t: float) -> float:
    """The RMS speed by which the listed particle shifting moves the particles off the flow (the position rate
    less the velocity, spam/effects/particle_shifting.py), over the RMS flow speed: how far the shift carries
    particles, their mass and what the convective corrections do not correct, per unit of the flow; NaN without
    shifting."""
    if rates.m.effect("particle_shifting") is None:
        return float("nan")
    D = rates.D
    shift = rates(y, t)[:, :D] - y[:, D:2 * D]
    return float(np.sqrt(np.mean(np.sum(shift ** 2, axis=1)) / np.mean(np.sum(y[:, D:2 * D] ** 2, axis=1))))
