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
