"""The command-line contract: run writes result.json with provenance and fields; bad input exits with a message."""

import json

import numpy as np

from comparisons.cli import main
from tests.conftest import SCENES


def test_run_writes_result_with_provenance(tmp_path, capsys):
    out = tmp_path / "r"
    code = main(["run", str(SCENES / "book-1.9-molecular-dynamics.toml"), "--set", "time.t_end=0.2",
                 "--out", str(out), "--quiet"])
    assert code == 0
    r = json.loads((out / "result.json").read_text())
    assert r["status"] == "finished"
    prov = r["provenance"]
    assert prov["scene"]["overrides"] == ["time.t_end=0.2"]
    assert prov["scene"]["scene"]["scene"]["name"] == "book-1.9-molecular-dynamics"
    assert prov["threads"] >= 1 and prov["code_version"]
    assert prov["command"][:2] == ["spamcv", "run"] and "time.t_end=0.2" in prov["command"]
    assert prov["libraries"]["numpy"] == np.__version__ and prov["libraries"]["numba"]
    assert r["wall_seconds"] > 0
    assert len(r["series"]["time"]) == len(r["series"]["total_energy"]) >= 2
    vtu = sorted((out / "fields").glob("*.vtu"))
    assert len(vtu) == 2
    import meshio

    mesh = meshio.read(vtu[-1])
    assert mesh.points.shape == (16, 3) and "velocity" in mesh.point_data
    state = np.load(out / r["snapshots"][-1]["npz"])
    assert state["x"].shape == (16, 2)
    assert "| total_energy |" in capsys.readouterr().out


def test_invalid_scene_exits_2_with_the_key(tmp_path, capsys):
    code = main(["run", str(SCENES / "book-1.9-molecular-dynamics.toml"), "--set", "time.dt=-1",
                 "--out", str(tmp_path)])
    assert code == 2
    err = capsys.readouterr().err
    assert "time.dt" in err and "-1" in err and "> 0" in err


UNSTABLE = """
[scene]
name = "test-unstable"
solver = "spam"
[domain]
dimension = 2
lower = [0.0, 0.0]
upper = [10.0, 10.0]
[boundaries]
x = "periodic"
y = "periodic"
[material]
eos = "ideal_gas"
[initial]
lattice = "square"
counts = [10, 10]
spacing = 1.0
displacement = 0.1
velocity = "random"
velocity_amplitude = 1.0
e = 1.0
seed = 5
[resolution]
kernel = "lucy"
h = 3.0
[time]
dt = 2.0
unchecked_dt = true   # past the acoustic limit on purpose
steps = 100
[output]
every = 10
[effects.pressure]
"""


def test_blow_up_keeps_the_last_good_state(tmp_path, capsys):
    """A time step far past the stability limit: the run stops with where and when, and the last good state
    is on disk."""
    scene = tmp_path / "unstable.toml"
    # an ideal gas stepped at dt = 2 (about 3 sound-crossing times of a particle spacing per step):
    # the energy equation drives some temperature negative within a few steps
    scene.write_text(UNSTABLE)
    out = tmp_path / "b"
    code = main(["run", str(scene), "--set", "output.every=1", "--out", str(out), "--quiet"])
    assert code == 3
    err = capsys.readouterr().err
    assert "temperature -" in err and "at particle" in err and "at step" in err and "t = " in err
    r = json.loads((out / "result.json").read_text())
    assert r["status"] == "blown-up"
    assert (out / "fields" / "state_last_good.npz").exists()


def test_every_subcommand_has_help(capsys):
    import pytest

    for cmd in (["--help"], ["run", "--help"], ["bench", "--help"], ["reproduce", "--help"], ["scene", "--help"],
                ["stability", "--help"]):
        with pytest.raises(SystemExit) as e:
            main(cmd)
        assert e.value.code == 0
    assert "--set" in capsys.readouterr().out


def test_reproduce_writes_png_csv_and_summary(tmp_path, capsys):
    out = tmp_path / "fig"
    assert main(["reproduce", "fig1.7", "--quick", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    (entry,) = summary["quantities"]
    assert set(entry) >= {"name", "book", "ours", "relative_difference"}
    assert abs(entry["relative_difference"]) < 1e-5  # five digits of the book's E = 16
    assert (out / "fig1.7-energy.png").stat().st_size > 1000 and (out / "fig1.7-energy.csv").exists()


def test_compare_penetration_writes_rows_and_rejects_a_bad_particle_key(tmp_path, capsys):
    """`spamcv compare penetration`: FE and SPAM rows with cost; a bad --spam-set names the key (exit 2)."""
    import json

    out = tmp_path / "pen"
    assert main(["compare", "penetration", "--dx", "2", "--t-end", "10", "--quiet", "--out", str(out)]) == 0
    rows = json.loads((out / "comparison.json").read_text())["rows"]
    assert [r["method"] for r in rows] == ["fe", "spam"] and all(r["wall_s"] > 0 for r in rows)
    assert "| spam |" in capsys.readouterr().out
    assert main(["compare", "penetration", "--dx", "2", "--t-end", "10", "--quiet", "--out", str(out), "--overwrite",
                 "--spam-set", "effects.plasticity.yield_stress=-1"]) == 2
    assert "effects.plasticity.yield_stress" in capsys.readouterr().err


def test_a_scene_by_name(capsys):
    assert main(["scene", "book-1.9-molecular-dynamics", "--set", "time.t_end=0.2"]) == 0
    assert json.loads(capsys.readouterr().out)["time"]["t_end"] == 0.2


def test_a_comparison_with_a_blown_up_run_exits_3(tmp_path, capsys):
    """The sweep goes on past a blown-up run, whose row says so, and the exit code says it happened."""
    out = tmp_path / "pen"
    assert main(["compare", "penetration", "--dx", "2", "--fe-element", "2", "--t-end", "60", "--dt-dx", "3", "--quiet", "--out", str(out),
                 "--spam-set", "time.unchecked_dt=true"]) == 3
    rows = json.loads((out / "comparison.json").read_text())["rows"]
    assert rows[-1]["status"].startswith("blown up")
