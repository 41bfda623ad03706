"""Guards before work: memory, time-step stability and run length judged from the scene alone, so that an
impossible run is refused in a fraction of a second with one line, and every bundled scene passes."""

import resource

import pytest

from comparisons.cli import main
from comparisons.solvers import load_scene
from spam import limits
from spam.core.scene import SceneError
from tests.conftest import SCENES

SHEAR = "book-5.9-periodic-shear-flow"
SPAM_SCENES = sorted(p.name for p in SCENES.glob("*.toml") if 'solver = "spam"' in p.read_text())


def _refused(argv, capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    return err


def test_a_billion_particles_are_refused_without_allocating(capsys):
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    err = _refused(["scene", SHEAR, "--set", "initial.N=1000000000"], capsys)
    assert "1000000000 particles" in err and "available memory" in err
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200_000  # kB: nothing near 16 GB


def test_max_memory_caps_the_estimate(capsys):
    assert "--max-memory" in _refused(["scene", SHEAR, "--max-memory", "100K"], capsys)
    assert main(["scene", SHEAR, "--max-memory", "1G"]) == 0


def test_a_comparison_too_big_for_the_machine_is_refused_before_the_grid(tmp_path, capsys):
    err = _refused(["compare", "rayleigh-benard", "--N", "200000000", "--out", str(tmp_path / "c")], capsys)
    assert "200000000 particles" in err and not (tmp_path / "c").exists()


def test_an_unstable_time_step_names_the_key_the_value_and_the_limit(capsys):
    err = _refused(["run", SHEAR, "--set", "time.dt=3", "--set", "time.t_end=300"], capsys)
    assert "time.dt" in err and "3.0" in err and "acoustic stability limit 0.6" in err and "unchecked_dt" in err
    assert main(["scene", SHEAR, "--set", "time.dt=3", "--set", "time.unchecked_dt=true"]) == 0


def test_viscous_and_conductive_limits():
    scene = load_scene(SCENES / "verify-heat-mode.toml")
    lim = limits.dt_limits(scene)
    h = scene.resolution.h
    assert lim["viscous"][0] == pytest.approx(limits.DIFFUSIVE * h * h / scene.effects.viscosity.nu)
    assert lim["conductive"][0] == pytest.approx(limits.DIFFUSIVE * h * h / scene.effects.heat_conduction.D_T)
    with pytest.raises(SceneError, match="viscous stability limit"):
        scene.replace({"effects.viscosity.nu": 10.0})


def test_an_absurd_run_length_is_refused(capsys):
    assert "days" in _refused(["run", SHEAR, "--set", "time.dt=1e-12"], capsys)


def test_the_memory_estimate_matches_the_benchmark():
    """The 2D unit lattice at h = 3 with pressure only, where `spamcv bench --only spam` measured 494-573 bytes
    per particle (README)."""
    scene = load_scene(SCENES / "verify-sound-wave.toml", ["effects.viscosity=false", "effects.heat_conduction=false"])
    per_particle = limits.memory_bytes(scene) / limits.particle_count(scene)
    assert 494 * 0.8 < per_particle < 573 * 1.2


@pytest.mark.parametrize("name", SPAM_SCENES)
def test_every_bundled_scene_steps_below_its_limits(name):
    scene = load_scene(SCENES / name)
    assert not scene.time.unchecked_dt
    assert all(scene.time.dt < limit for limit, _ in limits.dt_limits(scene).values())


def test_a_missing_positions_file_names_the_key(capsys):
    err = _refused(["scene", SHEAR, "--set", "initial.lattice='file'", "--set", "initial.file='/nonexistent.npz'"],
                   capsys)
    assert "initial.file" in err

