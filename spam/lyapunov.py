"""The largest Lyapunov exponent of a run, from a twin trajectory held at a fixed phase-space separation
[book 6.7, 6.8; Benettin et al. 1976].

A scene that lists `[diagnostics.lyapunov]` runs a twin beside the reference trajectory, offset in a random
direction of the mobile particles' (x, v) phase space by `separation`. Every `interval` steps the twin's
separation d is measured (nearest images across periodic and sheared-periodic boundaries), its growth ln(d/d0)
recorded, and the offset scaled back to d0: the discrete form of the book's constrained offset vector
delta_dot = D.delta - lambda_1(t) delta, whose multiplier lambda_1(t) averages to lambda_1. The exponent is the
total growth over the time after `transient`; its uncertainty the standard error of `blocks` block averages.
"""

from __future__ import annotations

import numpy as np

from spam.core.scene.schema import Key, SceneError, non_negative, positive

SCHEMA = {
    "separation": Key(float, 1e-7, "phase-space distance sqrt(sum dx^2 + dv^2) at which the twin is held "
                                   "(book 6.8: 10 000 times the initial 1.4e-5)", check=positive),
    "interval": Key(int, 10, "steps between renormalisations", check=positive),
    "transient": Key(float, 0.0, "time before the growth is averaged (the offset direction forgets its start "
                                 "after about 1/lambda_1)", check=non_negative),
    "blocks": Key(int, 10, "blocks of the averaging time whose spread gives the standard error",
                  check=lambda v: None if v >= 2 else "an integer >= 2"),
    "seed": Key(int, 1, "seed of the random initial offset direction"),
}


def check(scene, steps: int):
    """Enough renormalisation intervals after the transient for the block averages."""
    if "lyapunov" not in scene.diagnostics:
        return
    keys, dt = scene.diagnostics.lyapunov, scene.time.dt
    intervals = (steps - int(np.ceil(keys.transient / dt - 1e-9))) // keys.interval
    if intervals < keys.blocks:
        raise SceneError(f"key 'diagnostics.lyapunov': {intervals} renormalisation intervals after the transient "
                         f"({steps} steps, interval = {keys.interval}, transient = {keys.transient!r}) are fewer "
                         f"than blocks = {keys.blocks}")


class Twin:
    """A trajectory beside the reference, renormalised to the separation d0; `growth` holds ln(d/d0) per
    interval after the transient."""

    def __init__(self, keys, y0, model, rates, step, dt):
        self.keys, self.model, self.rates, self.step, self.dt = keys, model, rates, step, dt
        self.D, self.n = model.dim, model.n_mobile
        b = model.boundaries
        self.length = np.asarray(b.length[:self.D], float)
        self.periodic = np.asarray(b.periodic[:self.D], bool)
        self.sheared, self.shear_rate = b.sheared, b.shear_rate
        offset = np.zeros_like(y0)
        offset[:self.n, :2 * self.D] = np.random.default_rng(keys.seed).standard_normal((self.n, 2 * self.D))
        self.y = rates.post_step(y0 + offset * (keys.separation / self._norm(offset)), 0.0)
        self.steps, self.growth, self.times = 0, [], []

    def _norm(self, delta) -> float:
        return float(np.sqrt((delta[:self.n, :2 * self.D] ** 2).sum()))

    def difference(self, y_ref, t) -> np.ndarray:
        """Twin minus reference, positions taken to the nearest image."""
        delta = self.y - y_ref
        D, L = self.D, self.length
        if self.sheared:  # an image across y = +-L_y sits shifted by -+offset in x [book 5.9]
            k = np.round(delta[:, 1] / L[1])
            delta[:, 1] -= k * L[1]
            delta[:, 0] -= k * (self.shear_rate * L[1] * t)
        for a in np.flatnonzero(self.periodic):
            delta[:, a] -= L[a] * np.round(delta[:, a] / L[a])
        return delta

    def advance(self, y_ref, t):
        """Step the twin to time t (the reference is already there); renormalise every `interval` steps."""
        self.y = self.rates.post_step(self.step(self.rates, self.y, t - self.dt, self.dt), t)
        self.steps += 1
        if self.steps % self.keys.interval:
            return
        delta = self.difference(y_ref, t)
        d = self._norm(delta)
        if t > self.keys.transient + 1e-12 * self.dt:
            self.growth.append(np.log(d / self.keys.separation))
            self.times.append(t)
        self.y = self.rates.post_step(y_ref + delta * (self.keys.separation / d), t)

    def carried(self) -> dict:
        """What a checkpoint keeps of the twin besides its right-hand side's own: its state and its growth so
        far, so that a resumed run continues the same twin (`carry`)."""
        return {"y": self.y, "steps": np.int64(self.steps), "growth": np.asarray(self.growth, float),
                "times": np.asarray(self.times, float)}

    def carry(self, saved: dict):
        self.y, self.steps = saved["y"], int(saved["steps"])
        self.growth, self.times = saved["growth"].tolist(), saved["times"].tolist()

    def running(self) -> float:
        """The exponent so far (nan before the first interval after the transient)."""
        if not self.growth:
            return float("nan")
        return float(np.sum(self.growth) / (len(self.growth) * self.keys.interval * self.dt))

    def summary(self) -> dict:
        """exponent, standard error of the block averages, and what they were measured over."""
        g = np.asarray(self.growth)
        tau = self.keys.interval * self.dt
        out = {"exponent": self.running(), "standard_error": float("nan"), "blocks": self.keys.blocks,
               "separation": self.keys.separation, "interval_time": tau, "averaged_time": g.size * tau}
        if g.size >= self.keys.blocks:
            per_block = g.size // self.keys.blocks
            block = g[:per_block * self.keys.blocks].reshape(self.keys.blocks, per_block).sum(axis=1) / \
                (per_block * tau)
            out["standard_error"] = float(block.std(ddof=1) / np.sqrt(self.keys.blocks))
        return out
