"""Steady-state detection: every watched series stays within a relative tolerance over a time window."""

from __future__ import annotations

from collections import deque


class SteadyStateDetector:
    """Steady once, over the last `window` time units, each watched quantity q satisfies
    max |q(t') - q(t)| <= tolerance * max(|q(t)|, floor)."""

    def __init__(self, names: tuple[str, ...], tolerance: float, window: float, floor: float = 1e-12):
        self.names = names
        self.tolerance = tolerance
        self.window = window
        self.floor = floor
        self.history: deque = deque()
        self.reached_at: float | None = None

    def update(self, t: float, values: dict) -> bool:
        self.history.append((t, tuple(values[n] for n in self.names)))
        while len(self.history) > 1 and self.history[1][0] <= t - self.window:
            self.history.popleft()
        if self.reached_at is None and self.history[0][0] <= t - self.window and self.is_steady():
            self.reached_at = t
        return self.reached_at is not None

    def is_steady(self) -> bool:
        now = self.history[-1][1]
        for k, q in enumerate(now):
            scale = self.tolerance * max(abs(q), self.floor)
            if any(abs(past[k] - q) > scale for _, past in self.history):
                return False
        return True
