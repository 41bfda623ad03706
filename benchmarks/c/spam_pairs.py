"""Build and call the C yardsticks through ctypes: the transliteration of our passes (spam_pairs.c) and the tuned
cell walk (spam_cellwalk.c).

`load()` and `load_cellwalk()` compile their source with `cc -O3 -march=native -fopenmp` into benchmarks/build/
(git-ignored) the first time, keyed by a hash of source and flags, and return a `CReference` or a `CellWalk`; they
raise `CompilerMissing` when no C compiler is on PATH.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

SOURCE = Path(__file__).resolve().with_name("spam_pairs.c")
WALK_SOURCE = Path(__file__).resolve().with_name("spam_cellwalk.c")
BUILD = Path(__file__).resolve().parents[1] / "build"
FLAGS = ("-O3", "-march=native", "-fopenmp", "-shared", "-fPIC", "-std=c99")


class CompilerMissing(RuntimeError):
    """No C compiler (cc, gcc or clang) on PATH."""


def compiler() -> str:
    for name in (os.environ.get("CC", ""), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return name
    raise CompilerMissing("no C compiler found (tried $CC, cc, gcc, clang)")


def build(source: Path = SOURCE) -> Path:
    """Path of the compiled library of `source`, compiling it if source or flags changed."""
    cc = compiler()
    key = hashlib.sha256(source.read_bytes() + " ".join((cc,) + FLAGS).encode()).hexdigest()[:16]
    lib = BUILD / f"{source.stem}-{key}.so"
    if lib.exists():
        return lib
    BUILD.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=BUILD) as tmp:  # compile aside, then rename: safe for concurrent builds
        out = Path(tmp) / lib.name
        subprocess.run([cc, *FLAGS, "-o", str(out), str(source), "-lm"], check=True, capture_output=True, text=True)
        os.replace(out, lib)
    return lib


def _arg(dtype, ndim):
    return np.ctypeslib.ndpointer(dtype=dtype, ndim=ndim, flags="C_CONTIGUOUS")


_I64, _F64 = ctypes.c_int64, ctypes.c_double
_X, _V1, _I2, _I1 = _arg(np.float64, 2), _arg(np.float64, 1), _arg(np.int32, 2), _arg(np.int32, 1)
_SIGNATURES = {
    "spam_set_threads": (None, [ctypes.c_int]),
    "spam_wrap": (None, [_I64, _X, _V1, _V1, _X]),
    "spam_neighbours": (_I64, [_I64, _X, _V1, _V1, _F64, _I64, _I2, _I1]),
    "spam_density": (None, [_I64, _X, _V1, _I2, _I64, _I1, _F64, _F64, _V1, _V1]),
    "spam_pressure": (None, [_I64, _V1, _V1, _V1]),
    "spam_forces": (None, [_I64, _X, _X, _V1, _V1, _I2, _I64, _I1, _F64, _F64, _V1, _X, _V1]),
    "spam_rhs": (_I64, [_I64, _X, _V1, _V1, _V1, _F64, _F64, _I64, _I2, _I1, _X, _X, _V1, _V1, _V1, _X, _V1, _X]),
}


class CReference:
    """The C passes for n particles of a 2D periodic box [lower, lower + length), Lucy weight with support h."""

    def __init__(self, lib: Path, n: int, lower, length, h: float, norm: float, capacity: int = 40):
        self.lib = ctypes.CDLL(str(lib))
        for name, (restype, argtypes) in _SIGNATURES.items():
            fn = getattr(self.lib, name)
            fn.restype, fn.argtypes = restype, argtypes
        self.n, self.h, self.norm = int(n), float(h), float(norm)
        self.lower = np.ascontiguousarray(lower, dtype=np.float64)
        self.length = np.ascontiguousarray(length, dtype=np.float64)
        self.nb = np.zeros((self.n, capacity), dtype=np.int32)
        self.count = np.zeros(self.n, dtype=np.int32)
        self.work = {name: np.empty(shape) for name, shape in
                     (("x", (n, 2)), ("v", (n, 2)), ("e", n), ("rho", n), ("s", n), ("acc", (n, 2)), ("e_dot", n))}

    def _grow(self, overflow: int):
        self.nb = np.zeros((self.n, overflow + 8), dtype=np.int32)

    def neighbours(self, x: np.ndarray):
        """(nb, count) of wrapped positions x, growing the table until every neighbour fits."""
        while True:
            overflow = self.lib.spam_neighbours(self.n, x, self.lower, self.length, self.h, self.nb.shape[1],
                                                self.nb, self.count)
            if overflow == 0:
                return self.nb, self.count
            self._grow(overflow)

    def density(self, x, mass, nb, count):
        rho = np.empty(self.n)
        self.lib.spam_density(self.n, x, mass, nb, nb.shape[1], count, self.norm, self.h, self.length, rho)
        return rho

    def forces(self, x, v, mass, rho, e, nb, count):
        """(acc, e_dot) of the 2D ideal gas P = rho e."""
        s, acc, e_dot = np.empty(self.n), np.empty((self.n, 2)), np.empty(self.n)
        self.lib.spam_pressure(self.n, rho, np.ascontiguousarray(e), s)
        self.lib.spam_forces(self.n, x, np.ascontiguousarray(v), mass, s, nb, nb.shape[1], count, self.norm, self.h,
                             self.length, acc, e_dot)
        return acc, e_dot

    def rhs(self, y: np.ndarray, mass: np.ndarray, dy: np.ndarray) -> np.ndarray:
        """dy = f(y) for the packed state y = (x, y, vx, vy, e) per row, as spam.rates.Rates computes it."""
        w = self.work
        while True:
            overflow = self.lib.spam_rhs(self.n, y, mass, self.lower, self.length, self.norm, self.h,
                                         self.nb.shape[1], self.nb, self.count, w["x"], w["v"], w["e"], w["rho"],
                                         w["s"], w["acc"], w["e_dot"], dy)
            if overflow == 0:
                return dy
            self._grow(overflow)

    def set_threads(self, n: int):
        """OpenMP thread count of the C passes."""
        self.lib.spam_set_threads(int(n))


def load(n: int, lower, length, h: float, norm: float) -> CReference:
    return CReference(build(), n, lower, length, h, norm)


class CellWalk:
    """The tuned C right-hand side (spam_cellwalk.c) for n particles of a 2D periodic box, Lucy weight, support h."""

    def __init__(self, lib: Path, n: int, lower, length, h: float, norm: float):
        self.lib = ctypes.CDLL(str(lib))
        self.lib.walk_set_threads.restype, self.lib.walk_set_threads.argtypes = None, [ctypes.c_int]
        self.lib.walk_rhs.restype = _I64
        self.lib.walk_rhs.argtypes = [_I64, _X, _V1, _V1, _V1, _F64, _F64, _X]
        self.n, self.h, self.norm = int(n), float(h), float(norm)
        self.lower = np.ascontiguousarray(lower, dtype=np.float64)
        self.length = np.ascontiguousarray(length, dtype=np.float64)

    def rhs(self, y: np.ndarray, mass: np.ndarray, dy: np.ndarray) -> np.ndarray:
        """dy = f(y) for the packed state y = (x, y, vx, vy, e) per row."""
        if self.lib.walk_rhs(self.n, y, mass, self.lower, self.length, self.norm, self.h, dy):
            raise ValueError(f"the cell walk needs at least 3 cells of size h = {self.h} along each axis "
                             f"(box {self.length.tolist()})")
        return dy

    def set_threads(self, n: int):
        self.lib.walk_set_threads(int(n))


def load_cellwalk(n: int, lower, length, h: float, norm: float) -> CellWalk:
    return CellWalk(build(WALK_SOURCE), n, lower, length, h, norm)
