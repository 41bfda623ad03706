"""Book 9.4 body-force windows and meshes read through meshio (issue 4 loads and meshes)."""

import meshio
import numpy as np
import pytest

from continuum.fe import forces
from spam.core.loads import BodyForceWindows, taper_half_width
from continuum.fe.mesh import discretise, from_file, rectangle
from continuum.fe.model import Body, Material


def test_window_profile_literal_reading():
    """Extremes +-dF at x = +-3L/16, zero at x = 0 and |x| = 3L/8, antisymmetric; amplitude linear in t."""
    L = 96.0
    w = BodyForceWindows(L, 0.0, peak=0.01, t_max=640.0)
    x = np.array([-3 * L / 16, 3 * L / 16, 0.0, 3 * L / 8, -3 * L / 8, L / 2, 3 * L / 32])
    np.testing.assert_allclose(w.profile(x), [-1, 1, 0, 0, 0, 0, 0.5], atol=1e-15)
    assert w.amplitude(320.0) == pytest.approx(0.005)
    outer = BodyForceWindows(L, 0.0, 0.01, 640.0, reading="outer")
    np.testing.assert_allclose(outer.profile(np.array([5 * L / 16, L / 8, L / 2])), [1, 0, 0], atol=1e-15)


def test_windows_pull_the_bar_apart_without_net_force():
    mesh = rectangle([-8, -1], [8, 1], 32, 4)
    windows = BodyForceWindows(16.0, 0.0, peak=2e-4, t_max=40.0)
    body = Body(discretise(mesh), Material(), courant=0.5, windows=windows)
    body.advance_to(40.0)
    assert abs(np.sum(body.mass * body.v[:, 0])) < 1e-12  # equal and opposite window loads
    centre = np.abs(body.x0[body.t_conn].mean(axis=1)[:, 0]) < 0.5
    assert body.diag[centre, forces.D_SXX].mean() > 0  # tension at the centre
    e = body.energies()
    assert abs(e["energy_error"]) < 0.01 * e["external_work"]


def test_taper_of_book_9_5():
    assert taper_half_width(0.0, 96.0, 24.0) == pytest.approx(12 * 0.93)
    assert taper_half_width(48.0, 96.0, 24.0) == pytest.approx(12 * 1.03)


def test_mesh_from_a_meshio_file_runs_like_the_generated_one(tmp_path):
    generated = rectangle([0, 0], [2, 1], 4, 2, "tri")
    path = tmp_path / "patch.vtu"
    meshio.write(path, meshio.Mesh(np.column_stack([generated.p.T, np.zeros(generated.p.shape[1])]),
                                   [("triangle", generated.t.T)]))
    read = from_file(path)
    a, b = (Body(discretise(m), Material(), dt=0.05, velocity=np.tile([0.0, 0.0], (m.p.shape[1], 1)))
            for m in (generated, read))
    for body in (a, b):
        body.v[:, 0] = 0.01 * body.x0[:, 0]
        for _ in range(10):
            body.advance()
    np.testing.assert_allclose(a.x, b.x, atol=1e-14)
    assert a.mass.sum() == pytest.approx(2.0)
