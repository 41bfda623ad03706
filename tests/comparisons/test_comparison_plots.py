"""The comparison plots say what they show: the KE history's time axis and reference follow the runs' start, every
work-precision point is labelled and the stored grid study is marked as stored, the convergence plot keeps the
errors' signs; drawn from small synthetic rows (no solver runs)."""

from types import SimpleNamespace

import numpy as np
import pytest

from comparisons.figures.comparison_plots import comparison_plot, comparison_plots
from comparisons.rayleigh_benard.report import work_precision

GRID = SimpleNamespace(nx=100, ny=50, wall_seconds=10.0, ke_book=25.6, ke_limit=25.5,
                       time=np.linspace(0.0, 500.0, 11), ke_history_book=np.linspace(0.0, 25.6, 11),
                       converged={"levels": [{"nx": 50, "ny": 25, "kinetic_energy": 26.0, "wall_seconds": 3.0},
                                             {"nx": 100, "ny": 50, "kinetic_energy": 25.6, "wall_seconds": 7.0}]})


def _rows(start):
    """Two runs at h/dx = 3 whose KE errors change sign with N, and one at h/dx = 4."""
    base = {"solver": "spam", "start": start, "walls": "dynamic", "remedy": "book", "integrator": "rk4", "dt": 0.2,
            "temperature_l2": 0.01}
    return [{**base, "N": 1250, "h_dx": 3.0, "wall_seconds": 50.0, "ke_error": -0.2, "ke_error_converged": -0.19,
             "ke_field_error": -0.3, "velocity_l2": 0.3},
            {**base, "N": 5000, "h_dx": 3.0, "wall_seconds": 400.0, "ke_error": 0.05, "ke_error_converged": 0.06,
             "ke_field_error": 0.02, "velocity_l2": 0.1},
            {**base, "N": 5000, "h_dx": 4.0, "wall_seconds": 800.0, "ke_error": 0.1, "ke_error_converged": 0.11,
             "ke_field_error": 0.04, "velocity_l2": 0.12, "remedy": "recommended", "integrator": "leapfrog"}]


def _plots(tmp_path, start):
    rows = _rows(start)
    histories = {f"SPAM N = {r['N']}": (np.linspace(0.0, 100.0, 5), np.full(5, 20.0)) for r in rows}
    figures = comparison_plots(tmp_path, histories, GRID, rows, work_precision(rows, GRID))
    for name in ("ke_history.png", "ke_history.csv", "work_precision.png", "convergence.png"):
        assert (tmp_path / name).stat().st_size > 0
    return figures


def test_runs_from_the_grid_are_drawn_since_that_start_against_its_steady_value(tmp_path):
    ax = _plots(tmp_path, "grid")["ke_history"].axes[0]
    assert "since the start from the grid" in ax.get_xlabel() and "5.12" not in ax.get_title()
    grid_lines = [line for line in ax.get_lines() if line.get_label().startswith("grid")]
    assert len(grid_lines) == 1 and set(grid_lines[0].get_ydata()) == {GRID.ke_history_book[-1]}


def test_runs_from_rest_keep_the_grid_history_and_the_book_title(tmp_path):
    ax = _plots(tmp_path, "rest")["ke_history"].axes[0]
    assert "since" not in ax.get_xlabel() and "Fig. 5.12" in ax.get_title()
    grid_line = next(line for line in ax.get_lines() if line.get_label().startswith("grid"))
    assert list(grid_line.get_ydata()) == list(GRID.ke_history_book)


def test_work_precision_labels_every_point_and_marks_the_stored_study(tmp_path):
    table = work_precision(_rows("grid"), GRID)
    spam = [r for r in table if r["solver"] == "spam"]
    assert [r["wall_seconds_with_start"] - r["wall_seconds"] for r in spam] == [GRID.wall_seconds] * 3
    stored = [r for r in table if r["source"].startswith("stored")]
    assert [r["wall_seconds_with_start"] for r in stored] == [3.0, 10.0]  # each level started from the coarser
    ax, key = _plots(tmp_path, "grid")["work_precision"].axes
    assert [t.get_text() for t in ax.texts] == [str(n) for n in range(1, len(table) + 1)]
    runs = key.texts[0].get_text().splitlines()
    assert len(runs) == len(table) == 6 and sum("zones" in run for run in runs) == 3
    spam = [run for run in runs if "h/dx" in run]
    assert len(spam) == 3 and all("+ 10 s for its start" in run for run in spam)
    assert any("leapfrog, recommended" in run for run in spam)
    assert sum(run.endswith("stored: 7 s + 3 s for its start") for run in runs) == 1
    legend = [t.get_text() for t in key.get_legend().get_texts()]
    assert any("stored" in t and "not measured in this run" in t for t in legend)
    assert any("without the start it needed" in t for t in legend)


def test_convergence_has_a_panel_per_measure_and_keeps_the_sign(tmp_path):
    fig = _plots(tmp_path, "grid")["convergence"]
    assert fig.get_suptitle() and [ax.get_title() for ax in fig.axes] == [
        "ke_error", "ke_field_error", "velocity_l2", "temperature_l2"]
    for ax in fig.axes[:2]:
        assert ax.get_yscale() == "symlog" and ax.get_ylim()[0] < 0
        assert min(min(line.get_ydata()) for line in ax.get_lines()) == pytest.approx(
            -0.2 if ax.get_title() == "ke_error" else -0.3)
    assert all(ax.get_yscale() == "log" and ax.get_xscale() == "log" for ax in fig.axes[2:])
    assert len(fig.axes[0].get_legend().get_texts()) == 2  # one line per h/dx (and walls, remedy, ...)


def test_solid_comparison_plots_signed_labelled_differences(tmp_path):
    rows = [{"method": "fe", "resolution": "96x24", "dx": 1.0, "N": 2304, "wall_s": 5.0, "yield_strain_diff": 0.0},
            {"method": "spam", "resolution": "dx=2", "dx": 2.0, "h_dx": 3.0, "N": 576, "wall_s": 2.0,
             "yield_strain_diff": -0.004},
            {"method": "spam", "resolution": "dx=1", "dx": 1.0, "h_dx": 3.0, "N": 2304, "wall_s": 9.0,
             "yield_strain_diff": 0.001},
            {"method": "spam", "resolution": "dx=0.5", "dx": 0.5, "h_dx": 3.0, "N": 9216, "wall_s": float("nan")}]
    curve = {"strain": [0.0, 0.01], "stress": [0.0, 0.02]}
    fig = comparison_plot(tmp_path, "tension", rows, {"fe-1": curve, "spam-dx2": curve, "spam-dx1": curve,
                                                      "spam-dx0.5": {}}, "yield_strain")
    assert (tmp_path / "compare-tension.png").stat().st_size > 0
    ax = fig.axes[1]
    assert ax.get_yscale() == "symlog" and ax.get_ylim()[0] < 0 and "signed" in ax.get_ylabel()
    notes = [t.get_text() for t in ax.texts]
    assert notes == ["96x24 elements", "dx = 2, h/dx = 3, N = 576", "dx = 1, h/dx = 3, N = 2304"]
