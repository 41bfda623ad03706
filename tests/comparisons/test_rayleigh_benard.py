"""SPAM against the grid on the Rayleigh-Benard problem of book 5.10: scaling, starts, fits, and a coarse
comparison (the full sweeps are `spamcv compare rayleigh-benard`, not tests)."""

import csv
import json
import math

import numpy as np
import pytest

from comparisons import rayleigh_benard as rb
from comparisons.convergence import observed_order, verdict
from comparisons.rayleigh_benard import sweep
from spam.interpolation import ParticleSampler


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """The 100 x 50 grid reference from the book's initial rolls to steady state (about 15 s)."""
    return rb.grid_reference("rigid", 100, cache=tmp_path_factory.mktemp("grid"), progress=False)


@pytest.mark.parametrize("N", [450, 1250, 5000, 20000])
def test_book_scaling_keeps_the_physical_problem(N):
    """Book 2.12/5.10 scaling: unit spacing, H = sqrt(N/2), g = 1/H, nu = D_T = H/200, so Ra = g H^3 / (nu D_T)
    = 40 000, Pr = 1, g H = 1 and the 2:1 box at every N."""
    scene = rb.spam_scene(N, 3.0)
    H = scene.domain.upper[1]
    assert scene.initial.counts == [2 * int(H), int(H)] and 2 * H * H == N
    g, nu, D = -scene.effects.gravity.g[1], scene.effects.viscosity.nu, scene.effects.heat_conduction.D_T
    assert g * H ** 3 / (nu * D) == pytest.approx(40_000, rel=1e-12)
    assert nu / D == 1.0 and g * H == pytest.approx(1.0, rel=1e-12)
    assert scene.time.t_end == pytest.approx(1000.0 * H / 50.0)


def test_grid_reference_is_the_converged_study(grid):
    """The reference is the 100 x 50 level of the recorded convergence study (KE within 0.1 % of it) and that
    study puts its own error at +0.50 % of the Richardson limit (order 2.04 +- 0.06)."""
    level = next(lv for lv in grid.converged["levels"] if lv["nx"] == 100)
    assert grid.ke_per_mass * rb.M0 == pytest.approx(level["kinetic_energy"], rel=1e-3)
    ke = grid.converged["kinetic_energy"]
    assert abs(ke["order"] - 2.0) < 0.2
    assert grid.ke_per_mass * rb.M0 / ke["extrapolated"] - 1.0 == pytest.approx(0.005, abs=0.001)


def test_start_from_grid_reproduces_the_grid_fields(grid):
    """Particles started from the grid's steady state carry it: interpolated back onto the grid (the f0 average
    with the run's h = 3), the velocity is within 6 % (L2; measured 5.2 %) at N = 1250 and the error falls by
    more than 2.8x at N = 5000 (measured 1.6 %: the kernel's smoothing, ~ (h/H)^2). That start is the measure's
    own floor on its arrangement (`sampling_floor`, reported with every row). The stretched lattice has the
    grid's density to 3 % away from the walls."""
    errors = []
    for N in (1250, 5000):
        scene = rb.spam_scene(N, 3.0)
        y, model, rates = rb.from_grid(grid)(scene)
        scale = rb.H0 / scene.domain.upper[1]
        errors.append(rb.compare_fields(rb.spam_on_grid(ParticleSampler(rates, y, 0.0), grid, scale), grid))
        floor = rb.sampling_floor(rates, y, 0.0, grid, scale)
        for name in ("velocity_l2", "temperature_l2", "ke_field_error"):
            assert floor[f"{name}_floor"] == pytest.approx(errors[-1][name], rel=1e-12, abs=1e-15)
        rho = rates.evaluate(y, 0.0)["rho"][:model.n_mobile]
        x = y[:model.n_mobile, :2] * scale
        interior = (x[:, 1] > 10) & (x[:, 1] < 40) & (x[:, 0] > 10) & (x[:, 0] < 90)
        zone = np.minimum((x[interior] / grid.model.grid.dx).astype(int), [grid.nx - 1, grid.ny - 1])
        rho_grid = grid.model.split(grid.state)[0][zone[:, 1], zone[:, 0]]
        assert np.abs(rho[interior] / rho_grid - 1.0).max() < 0.03
    assert errors[0]["velocity_l2"] < 0.06 and errors[0]["temperature_l2"] < 0.006
    assert errors[1]["velocity_l2"] < 0.35 * errors[0]["velocity_l2"]


def test_window_measures_separate_noise_from_the_mean(grid):
    """Two snapshots whose particle velocities differ by +-u from the grid's start: their time mean carries the
    start's own error and their fluctuation is the averaged +-u relative to the grid's |v|, as the same f0
    average of a uniform velocity u gives."""
    scene = rb.spam_scene(450, 3.0)
    y, model, rates = rb.from_grid(grid)(scene)
    scale = rb.H0 / scene.domain.upper[1]
    n, u = model.n_mobile, 0.01
    plus, minus = y.copy(), y.copy()
    plus[:n, 2] += u
    minus[:n, 2] -= u
    window = rb.window_measures(rates, [(0.0, plus), (0.0, minus)], grid, scale)
    start = rb.compare_fields(rb.spam_on_grid(ParticleSampler(rates, y, 0.0), grid, scale), grid)
    assert window["window_snapshots"] == 2
    assert window["velocity_l2_mean"] == pytest.approx(start["velocity_l2"], rel=1e-10)
    vx, vy, _ = grid.fields()
    shift = rb.spam_on_grid(ParticleSampler(rates, plus, 0.0), grid, scale)[0] - \
        rb.spam_on_grid(ParticleSampler(rates, y, 0.0), grid, scale)[0]
    expected = np.sqrt(np.sum(shift ** 2) / np.sum(vx ** 2 + vy ** 2))
    assert window["velocity_fluctuation"] == pytest.approx(expected, rel=1e-10)
    assert 0.5 * u < np.sqrt(np.mean(shift ** 2)) <= u * (1 + 1e-12)  # mirror images carry -u near the walls


def test_roll_shift_measures_where_the_roll_centres_lie(grid):
    """The grid's own flow has no roll shift. Warped so that its roll centres lie 1 book length nearer the side
    walls (x mapped piecewise linearly, walls fixed, the stream function carried along), its centres at x = 24.65
    and 75.35 move by 1 and its velocity differs from the grid's by 3.4 % (L2): a roll shift alone is an error of
    that size.
    The aligned error, which moves the grid's rolls back onto the warped ones, is left with the interpolation's
    0.1 %."""
    vx, vy, T = grid.fields()
    assert rb.compare_fields(grid.fields(), grid)["roll_shift"] == 0.0
    gx, gy = grid.nodes()
    centre = rb.roll_centres(vy[gy.shape[0] // 2], gx[0])
    assert centre == pytest.approx([24.65, 75.35], abs=0.01)
    warped = rb.warped_flow(grid, [centre[0] - 1.0, centre[1] + 1.0])
    # found again to the linear interpolation of the zeros between nodes 1 apart (0.036)
    assert rb.roll_centres(warped[1][gy.shape[0] // 2], gx[0]) == pytest.approx([centre[0] - 1, centre[1] + 1],
                                                                                 abs=0.05)
    errors = rb.compare_fields([*warped[:2], T], grid)
    assert errors["roll_shift"] == pytest.approx(1.0, abs=0.05)
    assert errors["velocity_l2"] == pytest.approx(0.034, abs=0.002)
    assert errors["velocity_l2_aligned"] < 0.002


def test_observed_order_and_floor():
    x = np.array([25.0, 50.0, 100.0, 200.0])
    fit = observed_order(x, 3.0 * x ** -2.0)
    assert fit["order"] == pytest.approx(2.0, abs=1e-12) and fit["order_sigma"] < 1e-10 and fit["converges"]
    floored = observed_order(x, 0.02 + 50.0 * x ** -1.5)
    assert floored["floor"] == pytest.approx(0.02, rel=1e-6) and floored["order_with_floor"] == pytest.approx(1.5)
    flat = observed_order(x[:3], [0.3, 0.31, 0.29])
    assert not flat["converges"]
    constant = observed_order(x[:3], 0.0042 * x[:3] ** -1e-9)  # p = 1e-9 +- 1e-16 is no order
    assert not constant["converges"]
    assert "does not converge" in verdict("ke", flat)
    assert "too few" in verdict("ke", observed_order(x[:2], [0.2, 0.1]))
    crossing = observed_order(x[:3], [-0.9, -0.2, 0.15])
    assert crossing["crosses_zero"] and not crossing["converges"] and "sign" in verdict("ke", crossing)


def test_predicted_cost_grows_like_n_to_the_three_halves():
    cost = rb.predicted_seconds([(1250, 3.0), (5000, 3.0), (20000, 3.0)], 1000.0, 0.2, 1e6)
    assert cost[1] / cost[0] == pytest.approx(8.0) and cost[2] / cost[1] == pytest.approx(8.0)


def test_coarse_comparison(tmp_path, grid):
    """The CI comparison [book 5.10, Fig. 5.12]: both mirrors from the book's initial rolls for 200 time units at
    N = 450 and 1250 (dynamic also at 2450). The KE history's distance from the grid's falls with N (dynamic
    mirror: measured 0.200, 0.180, 0.156); both mirrors keep every particle's mass, stay finite and positive,
    take heat in at the floor and give it out at the ceiling, and close their energy budget to 5 %; the rows
    carry every column in CSV and JSON."""
    runs = [(450, 3.0), (1250, 3.0)]
    rb.write_cache(grid, tmp_path / "cache")
    options = rb.Options("rigid", "rest", 0.2, 200.0)
    report = rb.compare(rb.cases_of(runs, ("static", "dynamic")), options, 100, tmp_path, progress=False,
                        echo=lambda *_: None)
    big = rb.run_spam(rb.Case(2450, 3.0, "dynamic"), grid, options, progress=False)["row"]
    spam = [r for r in report["rows"] if r["solver"] == "spam"]
    assert len(spam) == 4
    dynamic = sorted((r for r in spam if r["walls"] == "dynamic"), key=lambda r: r["N"]) + [big]
    difference = [r["ke_history_difference"] for r in dynamic]
    assert difference[0] > difference[1] > difference[2], difference
    for r in spam + [big]:
        assert r["window_snapshots"] == 5  # the last fifth of 20 snapshots
        assert r["mass_drift"] == 0.0
        assert math.isfinite(r["ke_book"]) and r["ke_book"] > 0
        # sampled once per book time unit, the wall powers' particle-scale oscillations limit the trapezoid
        # rule to about 2 % here (sampled every step, the account closes like dt^2: test_energy_budget_closes)
        assert abs(r["budget_residual"]) < 0.05
        assert r["heat_in"] > 0 and r["heat_out"] > 0 and r["nusselt_bottom"] > 0 and r["nusselt_top"] > 0
    with open(tmp_path / "rows.csv") as fh:
        header = next(csv.reader(fh))
    assert set(rb.COLUMNS) <= set(header)
    data = json.loads((tmp_path / "comparison.json").read_text())
    assert all(set(rb.COLUMNS) <= set(r) for r in data["rows"])
    assert data["work_precision"] and {"solver", "wall_seconds", "ke_error"} <= set(data["work_precision"][0])
    assert (tmp_path / "work_precision.png").is_file() and (tmp_path / "ke_history.png").is_file()
    rescored = rb.rescore(tmp_path, progress=False, echo=lambda *_: None)  # same code: the same field errors
    for before, after in zip(report["rows"], rescored["rows"]):
        assert after["velocity_l2"] == pytest.approx(before["velocity_l2"], rel=1e-12)


def test_interrupted_sweep_keeps_finished_rows(tmp_path, grid, monkeypatch):
    """Ctrl-C during the second run: the first run's row is already in rows.csv and comparison.json."""
    rb.write_cache(grid, tmp_path / "cache")
    real = sweep.run_spam
    calls = []

    def interrupted(*args, **kwargs):
        calls.append(args)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(sweep, "run_spam", interrupted)
    with pytest.raises(KeyboardInterrupt):
        rb.compare(rb.cases_of([(450, 3.0), (1250, 3.0)]), rb.Options(t_book=20.0), 100, tmp_path,
                   progress=False, echo=lambda *_: None)
    rows = list(csv.DictReader((tmp_path / "rows.csv").read_text().splitlines()))
    assert [r["solver"] for r in rows] == ["fd", "spam"] and rows[1]["N"] == "450"
    assert len(json.loads((tmp_path / "comparison.json").read_text())["rows"]) == 2


def test_an_interrupt_while_the_comparison_is_written_waits_for_its_end(tmp_path, grid, monkeypatch):
    """Ctrl-C in the middle of writing the rows (once: inside the first CSV) is held until rows.csv,
    work_precision.csv and comparison.json are all written, then raised (a SIGTERM during the plots' first import
    of matplotlib once left it half imported, and the exit code 1 with a traceback)."""
    import os
    import signal

    from comparisons import report

    real, calls = report.write_csv, []

    def interrupted(*args, **kwargs):
        if not calls:
            os.kill(os.getpid(), signal.SIGINT)
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(report, "write_csv", interrupted)
    table = sweep.Comparison(tmp_path, grid, rb.Options())
    with pytest.raises(KeyboardInterrupt):
        table.write()
    assert {p.name for p in tmp_path.iterdir()} >= {"rows.csv", "work_precision.csv", "comparison.json"}


def test_a_sweep_that_would_not_end_is_refused_before_its_runs(tmp_path, grid, monkeypatch):
    """At the measured speed the predicted cost of each run is checked before the first one starts."""
    from spam.core.scene import SceneError

    rb.write_cache(grid, tmp_path / "cache")
    monkeypatch.setattr(sweep, "measure_throughput", lambda *a, **k: 1.0)  # one particle-update per second
    monkeypatch.setattr(sweep, "run_spam", lambda *a, **k: pytest.fail("a run started"))
    with pytest.raises(SceneError, match="days"):
        rb.compare(rb.cases_of([(450, 3.0)]), rb.Options(), 100, tmp_path, progress=False, echo=lambda *_: None)


def test_the_predicted_cost_is_measured_per_particle_scheme(tmp_path, grid, monkeypatch):
    """Each particle scheme of a sweep is timed on its own, and its runs are costed at its own speed: a scheme
    half as fast is predicted to take twice as long (the probe once used the book's scheme for every run)."""
    rb.write_cache(grid, tmp_path / "cache")
    speeds = {"book": 2e6, "recommended": 1e6}
    probed = []

    def probe(*_, remedy="book", **__):
        probed.append(remedy)
        return speeds[remedy]

    monkeypatch.setattr(sweep, "measure_throughput", probe)
    said = []
    cost = sweep._predicted_costs(rb.cases_of([(450, 3.0)], remedies=("book", "recommended")), rb.Options(),
                                  sweep.RunStore(tmp_path / "runs"), "rest", said.append)
    assert probed == ["book", "recommended"]
    assert cost[1] == pytest.approx(2.0 * cost[0]) and cost[0] > 0.0
    assert "(recommended)" in said[0]


def test_average_uses_the_runs_weight_function():
    """The f0 average onto the grid uses the run's own kernel and h: a value carried by one particle reaches a
    point 2.5 away at h = 3 (w > 0 inside h) and not at h = 2, and a linear field is reproduced in the interior
    (to 5e-4 between lattice sites)."""
    from spam.solver import initial_state

    reach = []
    for h in (3.0, 2.0):
        y, model, rates = initial_state(rb.spam_scene(1250, h))
        sampler = ParticleSampler(rates, y, 0.0)
        X = sampler.sources()[0]
        i = int(np.argmin(np.hypot(X[:, 0] - 25.5, X[:, 1] - 12.5)))
        f = np.zeros(X.shape[0])
        f[i] = 1.0
        reach.append(sampler.average(X[i:i + 1] + [2.5, 0.0], f)[0])
        linear = sampler.average(np.array([[20.3, 11.1], [30.7, 14.2]]), X[:, 0] + 2 * X[:, 1])
        assert linear == pytest.approx([20.3 + 22.2, 30.7 + 28.4], rel=5e-4)
    assert reach[0] > 1e-3 and reach[1] == 0.0


def test_fits_report_the_joint_path():
    """Runs on the joint path get their own observed order (a joint sweep once crashed building the labels of
    the other two kinds)."""
    from comparisons.rayleigh_benard import fits, joint_h

    rows = [{"solver": "spam", "walls": "dynamic", "start": "grid", "N": N, "h_dx": joint_h(N), "ke_error": e,
             "ke_field_error": e, "velocity_l2": e, "temperature_l2": e}
            for N, e in ((1250, 0.4), (5000, 0.2), (20000, 0.1))]
    joint = [f for f in fits(rows) if f["sweep"].startswith("joint") and f["measure"] == "velocity_l2"]
    assert len(joint) == 1 and abs(joint[0]["order"] - 1.0) < 1e-9
    # --N 2500 runs the 2450-particle lattice at the h/dx of 2500: still on the joint path
    rows[1].update(N=2450, h_dx=joint_h(2500))
    (joint,) = [f for f in fits(rows) if f["sweep"].startswith("joint") and f["measure"] == "velocity_l2"]
    assert joint["points"] == 3


def test_fits_keep_each_particle_scheme_on_its_own_line():
    """An N sweep of two remedies is two lines of runs: the book scheme's error halves per doubling of 1/H
    (order 1), the remedy's quarters (order 2); mixed into one line they would give neither."""
    from comparisons.rayleigh_benard import fits

    rows = [{"solver": "spam", "walls": "dynamic", "start": "grid", "N": N, "h_dx": 3.0, "remedy": remedy,
             "ke_error": e, "ke_field_error": e, "velocity_l2": e, "temperature_l2": e}
            for remedy, p in (("book", 1.0), ("recommended", 2.0))
            for N, e in ((1250, 0.4), (5000, 0.4 * 2 ** -p), (20000, 0.4 * 4 ** -p))]
    orders = {f["sweep"]: f["order"] for f in fits(rows) if f["measure"] == "velocity_l2"}
    assert orders == pytest.approx({"N sweep at h/dx = 3, dynamic, from grid, book, rk4": 1.0,
                                    "N sweep at h/dx = 3, dynamic, from grid, recommended, rk4": 2.0})


def _same_rows(first, second, differ=("predicted_seconds",)):
    """The rows of two comparisons are equal, value for value (NaN as NaN), but for the columns `differ`."""
    assert len(first) == len(second)
    for a, b in zip(first, second):
        np.testing.assert_equal({k: v for k, v in a.items() if k not in differ},
                                {k: v for k, v in b.items() if k not in differ})


def test_a_sweep_run_again_reuses_its_runs(tmp_path, grid, monkeypatch):
    """The same sweep into the same folder takes no new step: each run comes from the run store (its result.json
    untouched) and is rescored to the same row; a changed scene, start or code version is a new run."""
    from comparisons import runstore
    from spam import solver

    rb.write_cache(grid, tmp_path / "cache")
    cases, options = rb.cases_of([(450, 3.0)]), rb.Options(t_book=20.0)
    first = rb.compare(cases, options, 100, tmp_path, progress=False, echo=lambda *_: None)
    stored = tmp_path / first["run_dirs"][cases[0].label] / "result.json"
    written = stored.stat().st_mtime_ns
    monkeypatch.setattr(solver, "run", lambda *a, **k: pytest.fail("a run started"))
    said = []
    second = rb.compare(cases, options, 100, tmp_path, progress=False, echo=said.append)
    assert stored.stat().st_mtime_ns == written and any("all reused" in line for line in said)
    assert second["run_dirs"] == first["run_dirs"]
    _same_rows(first["rows"], second["rows"])
    store, scene, start = runstore.RunStore(tmp_path / "runs"), cases[0].scene(options), sweep.start_of(options, grid)
    assert store.plan(scene, start) == ("reused", 0.0)
    assert store.plan(scene.replace({"time.dt": 0.1}), start)[0] == "new"
    assert store.plan(rb.Case(450, 3.0, remedy="recommended").scene(options), start)[0] == "new"
    assert store.plan(scene, "rest")[0] == "new"
    monkeypatch.setattr(runstore, "code_version", lambda: "another-version")
    assert store.plan(scene, start)[0] == "new"


def test_a_stopped_run_resumes_to_the_uninterrupted_end(tmp_path, grid, monkeypatch):
    """A sweep stopped after a run's first checkpoint, run again, continues that run from the checkpoint and ends
    bit for bit where the uninterrupted run ends: the same series, end state and row, with the default Verlet skin
    (the checkpoint keeps where the table was last built, and the resumed run repeats that build, so it walks the
    same pairs in the same order; rebuilt at the checkpoint instead, the sums differed in the last bits)."""
    from spam.core.result import Result, read_result

    real_scene, real_checkpoint = sweep.spam_scene, Result.write_checkpoint
    checkpointed = {"output.checkpoint_every": 10}
    monkeypatch.setattr(sweep, "spam_scene", lambda *a, **k: real_scene(*a, **k).replace(checkpointed))
    cases, options = rb.cases_of([(450, 3.0)]), rb.Options(t_book=20.0)
    for out in ("whole", "stopped"):
        rb.write_cache(grid, tmp_path / out / "cache")
    whole = rb.compare(cases, options, 100, tmp_path / "whole", progress=False, echo=lambda *_: None)
    stops = []

    def stop_after_first(self, step, arrays):
        real_checkpoint(self, step, arrays)
        if not stops:
            stops.append(step)
            raise KeyboardInterrupt

    monkeypatch.setattr(Result, "write_checkpoint", stop_after_first)
    with pytest.raises(KeyboardInterrupt):
        rb.compare(cases, options, 100, tmp_path / "stopped", progress=False, echo=lambda *_: None)
    monkeypatch.setattr(Result, "write_checkpoint", real_checkpoint)
    said = []
    resumed = rb.compare(cases, options, 100, tmp_path / "stopped", progress=False, echo=said.append)
    assert stops == [10] and any("resumed from step 10 of 30" in line for line in said)
    folders = [tmp_path / out / report["run_dirs"][cases[0].label] for out, report in
               (("whole", whole), ("stopped", resumed))]
    runs = [read_result(f) for f in folders]
    assert runs[1]["provenance"]["resumed"]["step"] == 10 and runs[1]["status"] == "finished"
    assert runs[0]["series"] == runs[1]["series"]
    ends = [np.load(f / run["snapshots"][-1]["npz"])["y"] for f, run in zip(folders, runs)]
    assert np.array_equal(ends[0], ends[1])
    _same_rows(whole["rows"], resumed["rows"], ("predicted_seconds", "wall_seconds", "particle_updates_per_second"))
