"""docs/architecture.md against the code: every `module:object` it names exists, and the import arrows point down
(the core imports nothing else of spam, continuum imports from spam only the core, nothing below the command line
imports comparisons)."""

import ast
import importlib
import re

import pytest

from tests.conftest import ROOT

DOC = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
REFERENCES = sorted(set(re.findall(r"`([a-z_][\w.]*):([A-Za-z_][\w.]*)`", DOC)))


def imports(folder: str):
    """(file, imported module) for every import statement under `folder`, function-level ones included."""
    for path in sorted((ROOT / folder).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    yield path.relative_to(ROOT), alias.name
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                yield path.relative_to(ROOT), node.module
                for alias in node.names:  # `from spam import solver` imports spam.solver
                    yield path.relative_to(ROOT), f"{node.module}.{alias.name}"


def test_the_doc_names_objects():
    assert len(REFERENCES) >= 20


@pytest.mark.parametrize("module, name", REFERENCES, ids=[f"{m}:{n}" for m, n in REFERENCES])
def test_every_named_object_exists(module, name):
    obj = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)


def _outside(folder: str, allowed) -> list[str]:
    return [f"{path}: {module}" for path, module in imports(folder) if not allowed(module)]


def _is(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def test_the_core_imports_nothing_else_of_spam():
    assert _outside("spam/core", lambda m: not _is(m, "spam") or m == "spam" or _is(m, "spam.core")) == []


def test_continuum_imports_from_spam_only_the_core():
    assert _outside("continuum", lambda m: not _is(m, "spam") or m == "spam" or _is(m, "spam.core")) == []


@pytest.mark.parametrize("folder", ["spam", "continuum"])
def test_nothing_below_the_command_line_imports_it(folder):
    assert _outside(folder, lambda m: not any(_is(m, top) for top in ("comparisons", "benchmarks", "tests"))) == []


def _function_sizes():
    """{path:name: (parameters, lines)} of every function in spam/, continuum/ and comparisons/ (self and cls
    not counted)."""
    sizes = {}
    for folder in ("spam", "continuum", "comparisons"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    a = node.args
                    names = [x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)]
                    n = len(names) - (names[:1] in (["self"], ["cls"])) + bool(a.vararg) + bool(a.kwarg)
                    sizes[f"{path.relative_to(ROOT)}:{node.name}"] = (n, node.end_lineno - node.lineno + 1)
    return sizes


def test_no_function_outgrows_ten_parameters_or_sixty_lines():
    """Issue 11's limits, numba kernels included: they take their read-only inputs in tuples (spam/passes.py)."""
    over = {name: size for name, size in _function_sizes().items() if size[0] > 10 or size[1] > 60}
    assert not over, f"over 10 parameters or 60 lines (parameters, lines): {over}"


def test_numba_still_loses_prange_writes_to_arrays_unpacked_from_a_tuple():
    """Why the arrays a kernel writes stay flat arguments. When this fails, numba has fixed it: pack them too."""
    import numba
    import numpy as np

    @numba.njit(parallel=True)
    def fill(arrays, n):
        a, b = arrays
        for i in numba.prange(n):
            a[i] = 1.0
            b[i] = 2.0

    @numba.njit(parallel=True)
    def fill_flat(a, b, n):
        for i in numba.prange(n):
            a[i] = 1.0
            b[i] = 2.0

    packed, flat = (np.zeros(100), np.zeros(100)), (np.zeros(100), np.zeros(100))
    fill(packed, 100)
    fill_flat(*flat, 100)
    assert flat[0].sum() == 100.0 and flat[1].sum() == 200.0
    assert packed[0].sum() == 0.0 and packed[1].sum() == 0.0, f"numba {numba.__version__} keeps them now"
