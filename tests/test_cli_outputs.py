"""Outputs that lose nothing: a run writes into a folder beside --out that takes its place when done, an --out
holding files needs --overwrite (and then keeps no stale file), a failed run leaves the earlier result as it was."""

import json

import pytest

from comparisons.cli import main
from comparisons.outputs import Staged
from tests.conftest import SCENES
from tests.test_cli import UNSTABLE

MD = str(SCENES / "book-1.9-molecular-dynamics.toml")


def _run(out, *more):
    return main(["run", MD, "--set", "time.t_end=0.2", "--out", str(out), "--quiet", *more])


def test_an_out_with_files_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "r"
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    assert _run(out) == 2
    err = capsys.readouterr().err
    assert "--overwrite" in err and len(err.strip().splitlines()) == 1
    assert [p.name for p in out.iterdir()] == ["mine.txt"]


def test_overwrite_leaves_no_stale_file(tmp_path):
    out = tmp_path / "r"
    (out / "fields").mkdir(parents=True)
    (out / "fields" / "fields_99999.vtu").write_text("stale")
    assert _run(out, "--overwrite") == 0
    assert not (out / "fields" / "fields_99999.vtu").exists()
    assert json.loads((out / "result.json").read_text())["status"] == "finished"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]  # no partial folder left beside it


def test_a_failed_run_keeps_the_earlier_result(tmp_path, capsys):
    out = tmp_path / "r"
    assert _run(out) == 0
    before = (out / "result.json").read_text()
    scene = tmp_path / "unstable.toml"
    scene.write_text(UNSTABLE)
    assert main(["run", str(scene), "--set", "output.every=1", "--out", str(out), "--overwrite", "--quiet"]) == 3
    assert (out / "result.json").read_text() == before
    failed = tmp_path / "r.failed"
    assert json.loads((failed / "result.json").read_text())["status"] == "blown-up"
    assert str(failed) in capsys.readouterr().err


def test_a_kept_cache_is_linked_not_moved(tmp_path):
    out = tmp_path / "c"
    (out / "cache").mkdir(parents=True)
    (out / "cache" / "grid.npz").write_bytes(b"grid")
    (out / "rows.csv").write_text("old")
    with pytest.raises(KeyboardInterrupt), Staged(out, keep=("cache",)) as tmp:
        assert (tmp / "cache" / "grid.npz").read_bytes() == b"grid"
        raise KeyboardInterrupt
    assert (out / "rows.csv").read_text() == "old" and (out / "cache" / "grid.npz").exists()
    with Staged(out, keep=("cache",)) as tmp:
        (tmp / "rows.csv").write_text("new")
    assert (out / "rows.csv").read_text() == "new" and (out / "cache" / "grid.npz").read_bytes() == b"grid"


def test_a_rejected_comparison_touches_nothing(tmp_path):
    """`compare rayleigh-benard --quick --t-end -1 --out EXISTING` used to rewrite rows.csv before failing."""
    out = tmp_path / "c"
    out.mkdir()
    (out / "rows.csv").write_text("earlier")
    try:
        code = main(["compare", "rayleigh-benard", "--quick", "--t-end", "-1", "--out", str(out), "--overwrite"])
    except SystemExit as stop:
        code = stop.code
    assert code == 2
    assert [p.name for p in tmp_path.iterdir()] == ["c"] and (out / "rows.csv").read_text() == "earlier"
