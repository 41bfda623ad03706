"""PNG picture of a Rayleigh-Benard state: temperature with velocity streamlines (Fig. 2.10)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_fields(model, y, path, title: str = ""):
    """Temperature (colour) and velocity (streamlines, width ∝ speed) at the nodes."""
    rho, vx, vy, e, _ = model.split(y)
    g = model.grid
    seam = (lambda f: np.concatenate([f, f[:, :1]], axis=1)) if g.periodic else (lambda f: f)
    x = g.lower[0] + g.dx * np.arange(g.nx + 1)
    yy = g.lower[1] + g.dy * np.arange(g.ny + 1)
    u, w, T = seam(vx), seam(vy), seam(e)
    fig, ax = plt.subplots(figsize=(8, 4.4))
    im = ax.pcolormesh(x, yy, T, shading="gouraud", cmap="coolwarm")
    speed = np.hypot(u, w)
    ax.streamplot(x, yy, u, w, color="k", density=1.2, linewidth=0.4 + 2.0 * speed / max(speed.max(), 1e-30))
    ax.set_aspect("equal")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(yy[0], yy[-1])
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(title)
    fig.colorbar(im, ax=ax, label="T", shrink=0.7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
