"""Conservation diagnostics [book 4.7]: mass, momentum, angular momentum, energies, pressure tensor."""

from __future__ import annotations

import numpy as np


def diagnostics(model, fields: dict) -> dict:
    """Global quantities from the per-particle fields of `Rates.evaluate(..., with_energies=True)`.

    In a periodic or sheared box the pressure tensor is P V = sum_i m_i v_i v_i + 1/2 sum_ij r_ij F_ij
    (peculiar velocities; the pair virial includes every SPAM pair force, stress and core alike).
    """
    m = model.mass
    x, v = fields["x"], fields["v"]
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
    internal = float((m * fields["e"]).sum())
    gravitational = -float((m[:, None] * x * model.gravity).sum()) if model.gravity is not None else 0.0
    core = float(fields["core_energy"].sum()) if fields["core_energy"].size else 0.0
    mirror = float(fields["mirror_energy"].sum()) if fields["mirror_energy"].size else 0.0
    out.update(kinetic=kinetic, internal=internal, gravitational=gravitational, core=core, mirror=mirror,
               total=kinetic + internal + gravitational + core + mirror)
    out["neighbours"] = float(fields["count"].mean())
    if "rho" in fields:
        out.update(rho_min=float(fields["rho"].min()), rho_max=float(fields["rho"].max()))
    if "T" in fields:
        out["T_mean"] = float(fields["T"].mean())
    if all(k in ("periodic", "sheared") for k in b.kinds):
        volume = float(np.prod(b.length))
        P = (np.einsum("i,ia,ib->ab", m, v, v) + fields["virial"].sum(axis=0)) / volume
        for a in range(D):
            for c in range(a, D):
                out[f"P_{'xyz'[a]}{'xyz'[c]}"] = float(P[a, c])
    return out


def health(fields: dict) -> str | None:
    """None while the state is physical; otherwise what went wrong and at which particle."""
    for name in ("x", "v"):
        bad = ~np.isfinite(fields[name]).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            return f"non-finite {name} at particle {i} (position {fields['x'][i].tolist()})"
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
