"""Hoover's portable random-number generator, which reproduces the book's sequences exactly [book 4.5]."""

from __future__ import annotations

import numpy as np


class PortableRandom:
    """randnum(intx, inty) of book 4.5: two 11-bit integers, cycle 2^22, values in [0, 1)."""

    def __init__(self, intx: int = 0, inty: int = 0):
        self.intx, self.inty = int(intx), int(inty)

    def next(self) -> float:
        i = 1029 * self.intx + 1731
        j = i + 1029 * self.inty + 507 * self.intx - 1731
        self.intx = i % 2048
        j += (i - self.intx) // 2048
        self.inty = j % 2048
        return (self.intx + 2048 * self.inty) / 4194304.0

    def uniform(self, n: int) -> np.ndarray:
        return np.array([self.next() for _ in range(n)])
