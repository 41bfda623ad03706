"""Static and dynamic linear elasticity of the FE solver (book 2.7; issue 4 verification)."""

import json
from pathlib import Path

import numpy as np
import pytest
import skfem
from skfem.models.elasticity import linear_elasticity

from continuum.fe.loads import EndVelocity, end_nodes
from continuum.fe.mesh import discretise, rectangle
from continuum.fe.model import Body, Material

REF = json.loads((Path(__file__).resolve().parents[3] / "data/reference/book-9.fe-solids.json").read_text())
LAM, ETA = REF["lame_lambda"]["value"], REF["lame_eta"]["value"]
E_2D = 4 * ETA * (LAM + ETA) / (LAM + 2 * ETA)  # book 2.7
NU_2D = LAM / (LAM + 2 * ETA)


def test_book_moduli_from_the_lame_constants():
    assert ETA * (3 * LAM + 2 * ETA) / (LAM + ETA) == pytest.approx(REF["young_modulus_3d"]["value"], rel=1e-12)
    assert LAM + ETA == pytest.approx(REF["plane_strain_bulk_modulus"]["value"], rel=1e-12)


def test_static_patch_recovers_young_and_poisson():
    """scikit-fem's linear_elasticity (plane strain) on a patch under uniaxial end traction sigma_xx = 1."""
    mesh = skfem.MeshQuad.init_tensor(np.linspace(0, 2, 9), np.linspace(0, 1, 5))
    basis = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementQuad1()))
    K = skfem.asm(linear_elasticity(LAM, ETA), basis)
    right = basis.boundary(lambda x: np.isclose(x[0], 2.0))

    @skfem.LinearForm
    def traction(v, w):
        return 1.0 * v[0]

    f = skfem.asm(traction, right)
    left = basis.get_dofs(lambda x: np.isclose(x[0], 0.0)).nodal["u^1"]
    corner = basis.get_dofs(lambda x: np.isclose(x[0], 0.0) & np.isclose(x[1], 0.0)).nodal["u^2"]
    u = skfem.solve(*skfem.condense(K, f, D=np.concatenate([left, corner])))
    ux, uy = u[basis.nodal_dofs[0]], u[basis.nodal_dofs[1]]
    p = mesh.p
    eps_xx = np.polyfit(p[0], ux, 1)[0]
    eps_yy = np.polyfit(p[1], uy, 1)[0]
    assert 1.0 / eps_xx == pytest.approx(E_2D, rel=1e-6)
    assert -eps_yy / eps_xx == pytest.approx(NU_2D, rel=1e-6)


def test_explicit_solver_relaxes_to_the_static_solution():
    """Slow pull (strain rate << c/L) of an elastic bar: centre stress and lateral strain match the static answer."""
    mesh = rectangle([-2, -0.5], [2, 0.5], 16, 4)
    disc = discretise(mesh)
    left, right = end_nodes(mesh.p.T, 1e-6)
    speed = 2e-4  # strain rate 1e-4, a traversal time is 2.3
    body = Body(disc, Material(), courant=0.8, end_velocity=EndVelocity(left, right, speed, 5.0))
    while body.time < 20.0:
        body.advance()
    length = body.x[right, 0].mean() - body.x[left, 0].mean()
    strain = np.log(length / 4.0)
    centre = np.abs(body.x0[body.t_conn].mean(axis=1)[:, 0]) < 0.5
    from continuum.fe import forces
    sigma = body.diag[centre, forces.D_SXX].mean()
    width = np.ptp(body.x[np.abs(body.x0[:, 0]) < 1e-9, 1])
    assert sigma / strain == pytest.approx(E_2D, rel=0.01)
    assert -np.log(width) / strain == pytest.approx(NU_2D, rel=0.01)


def arrival_time(times, series, level):
    """First time the series crosses `level`, linearly interpolated."""
    k = int(np.argmax(series >= level))
    return times[k - 1] + (level - series[k - 1]) * (times[k] - times[k - 1]) / (series[k] - series[k - 1])


def test_bar_wave_speed_within_one_percent():
    """A velocity step at the end of a thin bar travels at sqrt(E_2D / rho) (book 2.7, 9.2)."""
    mesh = rectangle([0, -0.125], [60, 0.125], 480, 2)
    disc = discretise(mesh)
    left, _ = end_nodes(mesh.p.T, 1e-6)
    V = 1e-3
    body = Body(disc, Material(), courant=0.9, end_velocity=EndVelocity(left, np.array([], dtype=int), -V, 0.0))
    probes = [np.flatnonzero(np.isclose(body.x0[:, 0], x)) for x in (10.0, 40.0)]
    times, vx = [], []
    while body.time < 32.0:
        body.advance()
        times.append(body.time - 0.5 * body.dt)  # v is at the half step
        vx.append([body.v[p, 0].mean() for p in probes])
    times, vx = np.array(times), np.array(vx)
    t1, t2 = (arrival_time(times, vx[:, k], 0.5 * V) for k in range(2))
    assert 30.0 / (t2 - t1) == pytest.approx(np.sqrt(E_2D / 1.0), rel=0.01)
