"""Coarse chapter 9 comparisons in CI: finite elements against SPAM on one scene (book 9.4-9.5 tension, 9.10
penetration). The particle results approach the FE results as N grows; the 0.25 ball dents the plate and the 0.5
ball perforates it, in both methods."""

import json

import numpy as np
import pytest

from comparisons import solids


def _quiet(*_):
    pass


@pytest.fixture(scope="module")
def penetration(tmp_path_factory):
    """Both speeds to the scene's t_end = 160, FE on the mesh of the finer particle spacing (120 x 12). Measured:
    the 0.5 ball is through the SPAM plate (dx = 1) by t = 113, the FE plate by t = 100; every test here holds as
    well to t = 200 on the scene's 240 x 24 mesh."""
    out = tmp_path_factory.mktemp("penetration")
    return {v: solids.compare("penetration", (2.0, 1.0), solids.Options(fe_element=1.0, speed=v, t_end=160.0),
                              out / f"v{v}", progress=False, echo=_quiet) | {"out": out / f"v{v}"}
            for v in (0.25, 0.5)}


@pytest.fixture(scope="module")
def tension(tmp_path_factory):
    """The windows' load ramped up over t = 250, the run to t = 300. Measured: curve differences 0.066 and 0.052
    at dx = 2 and 1, yield-strain differences 3.5e-4 and 1.7e-4, FE flow stress 0.0299; the tests here hold as
    well with the ramp over t = 500."""
    out = tmp_path_factory.mktemp("tension")
    return solids.compare("tension", (2.0, 1.0), solids.Options(t_load=250.0), out, progress=False, echo=_quiet) | \
        {"out": out}


def _rows(report):
    fe = next(r for r in report["rows"] if r["method"] == "fe")
    spam = {r["dx"]: r for r in report["rows"] if r["method"] == "spam"}
    return fe, spam


@pytest.mark.parametrize("speed, perforates", [(0.25, False), (0.5, True)])
def test_perforation_regimes_agree(penetration, speed, perforates):
    """Book 9.10: the 0.25 ball does not perforate the plate and the 0.5 ball does, in FE and in SPAM (dx = 1)."""
    fe, spam = _rows(penetration[speed])
    assert fe["perforated"] is perforates
    assert spam[1.0]["perforated"] is perforates
    assert all(r["status"] == "ok" for r in penetration[speed]["rows"])


def test_particle_penetration_approaches_the_finite_elements(penetration):
    """At 0.5 the ball's residual speed and the plate's deflection move towards the FE values as N grows."""
    _, spam = _rows(penetration[0.5])
    for q in ("residual_velocity_diff", "max_deflection_diff"):
        assert abs(spam[1.0][q]) < abs(spam[2.0][q])
    _, spam = _rows(penetration[0.25])
    assert abs(spam[1.0]["max_deflection_diff"]) < abs(spam[2.0]["max_deflection_diff"])


def test_particle_tension_approaches_the_finite_elements(tension):
    """The SPAM stress-strain curve before necking moves towards the FE curve as N grows, and both bars yield at
    the flow stress Y = 0.025 within strains of each other."""
    fe, spam = _rows(tension)
    assert spam[1.0]["curve_difference"] < spam[2.0]["curve_difference"]
    assert abs(spam[1.0]["yield_strain_diff"]) < abs(spam[2.0]["yield_strain_diff"])
    # the centre's axial stress reaches the flow stress and peaks above it (measured 0.0299 = 1.20 Y; why it
    # peaks that high, the neck's triaxial tension or the loading rate, is not measured here)
    assert 0.025 <= fe["max_stress"] < 1.25 * 0.025


def test_outputs_carry_every_row_with_resolution_and_cost(tension, penetration):
    """rows.csv and comparison.json hold every run with its resolution, wall time and throughput."""
    for report in (tension, penetration[0.5]):
        data = json.loads((report["out"] / "comparison.json").read_text())
        assert len(data["rows"]) == 3
        for r in data["rows"]:
            assert r["wall_s"] > 0 and r["updates_per_second"] > 0 and r["N"] > 0
        header = (report["out"] / "rows.csv").read_text().splitlines()[0]
        assert "updates_per_second" in header and "dx" in header
        assert (report["out"] / f"compare-{data['problem']}.png").is_file()
        assert np.isfinite([f["order"] for f in data["fits"] if f["sweep"] == "N"]).all()


def test_the_finest_fe_mesh_is_the_reference():
    """With several FE meshes the differences and the curve difference are taken from the finest."""
    strain = list(np.linspace(0.0, 0.05, 51))
    curve = lambda top: {"strain": strain, "stress": [min(0.6 * e, top) for e in strain]}  # noqa: E731
    rows = [{"method": "fe", "dx": 1.0, "max_stress": 0.030}, {"method": "fe", "dx": 0.5, "max_stress": 0.029},
            {"method": "spam", "dx": 1.0, "max_stress": 0.031}]
    curves = {"fe-1": curve(0.030), "fe-0.5": curve(0.029), "spam-dx1": curve(0.029)}
    solids.score(rows, curves, "tension")
    assert rows[2]["max_stress_diff"] == pytest.approx(0.002)
    assert rows[2]["curve_difference"] == pytest.approx(0.0, abs=1e-15)


def test_fragments_are_counted():
    from comparisons.figures.solids import pieces

    block = np.array([(i, j) for i in range(10) for j in range(5)], dtype=float)
    assert pieces(block) == 1
    assert pieces(np.concatenate([block, block + [20.0, 0.0]])) == 2


def test_a_comparison_run_again_reuses_its_runs(tmp_path, monkeypatch):
    """`compare penetration` run again into its --out (--overwrite) runs neither method again: both runs come
    from the run store and give the same rows; so do those a killed comparison left in its partial folder."""
    import shutil

    from comparisons.cli import main
    from continuum.fe import solver as fe
    from spam import solver

    out = tmp_path / "pen"
    argv = ["compare", "penetration", "--dx", "2", "--fe-element", "2", "--t-end", "20", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    first = json.loads((out / "comparison.json").read_text())["rows"]
    for module in (fe, solver):
        monkeypatch.setattr(module, "run", lambda *a, **k: pytest.fail("a run started"))
    assert main(argv + ["--overwrite"]) == 0
    assert json.loads((out / "comparison.json").read_text())["rows"] == first
    killed = tmp_path / ".pen.partial-999999999"  # the folder of a comparison killed with its process (gone)
    killed.mkdir()
    shutil.move(out / "runs", killed / "runs")
    shutil.rmtree(out)
    assert main(argv) == 0
    assert json.loads((out / "comparison.json").read_text())["rows"] == first
    assert len(list((out / "runs").iterdir())) == 2


def test_a_killed_comparison_resumes_its_run_bit_for_bit(tmp_path):
    """`compare penetration` killed (SIGKILL) after its particle run's first checkpoint, run again into the same
    --out, takes the run over from the killed partial folder, continues it from the checkpoint and ends where the
    uninterrupted comparison ends, bit for bit, with the same rows (one thread, no Verlet skin: see the README on
    resume)."""
    import os
    import subprocess
    import sys

    from spam.core.result import read_result
    from tests.conftest import ROOT, kill_at_first_checkpoint

    def compare(out, wait=True):
        argv = ["compare", "penetration", "--dx", "2", "--fe-element", "2", "--t-end", "100", "--quiet",
                "--spam-set", "output.checkpoint_every=50", "--spam-set", "resolution.skin=0", "--out", str(out)]
        proc = subprocess.Popen([sys.executable, "-m", "comparisons.cli", *argv], cwd=ROOT, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True,
                                env=dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_NUM_THREADS="1"))
        if wait:
            assert proc.wait(timeout=600) == 0, proc.stdout.read()
        return proc

    kill_at_first_checkpoint(compare(tmp_path / "cut", wait=False), tmp_path, ".cut.partial-*/runs/*/checkpoint.npz")
    said = compare(tmp_path / "cut").stdout.read()
    assert "resuming the stopped run" in said
    compare(tmp_path / "whole")
    ends = []
    for out in ("cut", "whole"):
        (run,) = [f for f in (tmp_path / out / "runs").iterdir() if read_result(f)["solver"] == "spam"]
        result = read_result(run)
        ends.append((np.load(run / result["snapshots"][-1]["npz"])["y"], result))
    assert np.array_equal(ends[0][0], ends[1][0]) and ends[0][1]["series"] == ends[1][1]["series"]
    assert ends[0][1]["provenance"]["resumed"]["step"] >= 50
    rows = [[{k: v for k, v in r.items() if k not in ("wall_s", "updates_per_second")} for r in
             json.loads((tmp_path / out / "comparison.json").read_text())["rows"]] for out in ("cut", "whole")]
    assert rows[0] == rows[1]
