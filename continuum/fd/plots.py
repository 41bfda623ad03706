"""PNG pictures of Rayleigh-Benard states: temperature with velocity streamlines (Fig. 2.10), kinetic-energy history."""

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


def plot_history(curves: dict, path, ylabel: str = "kinetic energy", book: dict | None = None):
    """Time series curves {label: (t, q)}, with horizontal lines for the book's values {label: value}."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, (t, q) in curves.items():
        ax.plot(t, q, label=label)
    for label, value in (book or {}).items():
        ax.axhline(value, ls="--", color="gray", lw=0.8)
        ax.text(0.0, value, f" book: {label} = {value:g}", va="bottom", fontsize=8, color="gray")
    ax.set_xlabel("t")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
