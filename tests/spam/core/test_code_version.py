"""The code version that results, caches and the run store are keyed by (spam/core/result/provenance.py)."""

import importlib
import subprocess

provenance = importlib.import_module("spam.core.result.provenance")  # the module, not the function of that name


def _version(monkeypatch, repo) -> str:
    monkeypatch.setattr(provenance, "REPO", repo)
    provenance.code_version.cache_clear()
    try:
        return provenance.code_version()
    finally:
        provenance.code_version.cache_clear()


def test_different_uncommitted_edits_give_different_versions(tmp_path, monkeypatch):
    """A clean checkout is its commit; each different set of uncommitted edits (a changed tracked file, a new
    untracked one) gets its own version, and the same edits give the same version again."""
    git = ["git", "-C", str(tmp_path), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    (tmp_path / "rates.py").write_text("eta = 1.0\n")
    subprocess.run([*git, "add", "rates.py"], check=True)
    subprocess.run([*git, "commit", "-qm", "first"], check=True)
    clean = _version(monkeypatch, tmp_path)
    assert "dirty" not in clean
    (tmp_path / "rates.py").write_text("eta = 1.05\n")
    one = _version(monkeypatch, tmp_path)
    (tmp_path / "rates.py").write_text("eta = 2.0\n")
    two = _version(monkeypatch, tmp_path)
    assert one.startswith(clean + "-dirty-") and two.startswith(clean + "-dirty-") and one != two
    assert _version(monkeypatch, tmp_path) == two
    (tmp_path / "kernel.py").write_text("h = 3\n")
    assert _version(monkeypatch, tmp_path) not in (one, two)
    (tmp_path / "kernel.py").unlink()
    (tmp_path / "rates.py").write_text("eta = 1.0\n")
    assert _version(monkeypatch, tmp_path) == clean
