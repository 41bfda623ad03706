"""Homogeneous plastic yield, Jaumann invariants and hourglass modes in the FE element loop (issue 4)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from continuum.fe import forces
from continuum.fe.loads import EndVelocity, end_nodes
from continuum.fe.mesh import discretise, rectangle
from continuum.fe.model import Body, Material

REF = json.loads((Path(__file__).resolve().parents[3] / "data/reference/book-9.fe-solids.json").read_text())
Y = REF["yield_strength"]["value"]


def pull(rule, yield_stress, strain_end=0.04, quadrature="full"):
    """Slow homogeneous uniaxial tension of a short free-sided bar; returns (strain, centre sigma_xx) samples."""
    mesh = rectangle([-1, -0.25], [1, 0.25], 8, 2)
    left, right = end_nodes(mesh.p.T, 1e-6)
    material = Material(yield_stress=yield_stress, rule=rule, jaumann=True,
                        hourglass=0.1 if quadrature == "reduced" else 0.0)
    body = Body(discretise(mesh, quadrature), material, courant=0.8,
                end_velocity=EndVelocity(left, right, 1e-3, 2.0))
    out = []
    while True:
        body.advance()
        length = body.x[right, 0].mean() - body.x[left, 0].mean()
        eps = np.log(length / 2.0)
        out.append((eps, body.diag[:, forces.D_SXX].mean(), body.diag[:, forces.D_SYY].mean()))
        if eps > strain_end:
            return np.array(out)


@pytest.mark.parametrize("rule, flow_stress", [("longitudinal_2d", Y), ("shear", 2 * Y),
                                               ("von_mises_plane_strain", 2 / math.sqrt(3) * Y)])
def test_homogeneous_yield_then_constant_flow_stress(rule, flow_stress):
    """Elastic slope, yield at the stress the rule predicts, then flow at constant stress (book 2.9, 9.13)."""
    curve = pull(rule, Y)
    eps, sxx, syy = curve.T
    E_2D = 8.0 / 3.0  # lambda = eta = 1
    if rule == "von_mises_plane_strain":
        onset = Y / math.sqrt(3 * (1 + 0.25 ** 2 + 0.75 ** 2) / 6)  # elastic sigma_zz = sigma_xx / 4
    else:
        onset = flow_stress
    elastic = sxx < 0.5 * onset
    assert np.polyfit(eps[elastic], sxx[elastic], 1)[0] == pytest.approx(E_2D, rel=0.02)
    first = int(np.argmax(np.abs(np.diff(sxx) / np.diff(eps)) < 0.5 * E_2D))  # slope drops: yield
    assert sxx[first] == pytest.approx(onset, rel=0.02)
    late = eps > 0.75 * eps[-1]
    assert np.all(np.abs(sxx[late] / flow_stress - 1) < 0.01)
    assert np.all(np.abs(syy[late]) < 0.02 * flow_stress)


def test_jaumann_keeps_invariants_of_a_rotating_prestressed_square():
    """Rigid rotation of a pre-stressed square through a quarter turn: invariants fixed, components rotated."""
    mesh = rectangle([-1, -1], [1, 1], 2, 2)
    body = Body(discretise(mesh), Material(jaumann=True), dt=0.05)
    s0 = np.array([0.02, -0.02, 0.0, 0.01])
    body.s[:] = s0
    omega = 0.1
    steps = int(round(0.5 * math.pi / omega / body.dt))
    dt = 0.5 * math.pi / omega / steps

    def rotated(angle):
        c, s = math.cos(angle), math.sin(angle)
        return body.x0 @ np.array([[c, s], [-s, c]])

    for n in range(steps):
        mid = rotated(omega * (n + 0.5) * dt)
        body.v = omega * np.column_stack([-mid[:, 1], mid[:, 0]])
        body.x = mid + 0.5 * dt * body.v
        forces.element_forces((body.x, body.v, dt), body.elements, body.s, body.eps_p, body.elastic_work, body.q_visc,
                              body.alive, body.fe, body.diag, body.scratch)
    sxx, syy, szz, sxy = body.s.reshape(-1, 4).T
    assert np.allclose(sxx + syy, 0.0, atol=1e-12)
    invariant = (sxx - syy) ** 2 + 4 * sxy ** 2
    assert np.allclose(invariant, (s0[0] - s0[1]) ** 2 + 4 * s0[3] ** 2, rtol=1e-6)
    # a quarter turn maps xx <-> yy and flips xy; strains from the rigid motion are at round-off level
    np.testing.assert_allclose(sxx, s0[1], atol=1e-6)
    np.testing.assert_allclose(sxy, -s0[3], atol=1e-6)


@pytest.mark.parametrize("quadrature, hourglass, resists", [("reduced", 0.0, False), ("reduced", 0.1, True),
                                                            ("full", 0.0, True)])
def test_hourglass_mode_needs_control_only_with_reduced_quadrature(quadrature, hourglass, resists):
    """The x-hourglass velocity (1, -1, 1, -1) of one quad is a zero-force mode of one-point quadrature."""
    mesh = rectangle([0, 0], [1, 1], 1, 1)
    body = Body(discretise(mesh, quadrature), Material(hourglass=hourglass), dt=0.01)
    x = body.x0
    body.v = np.column_stack([1e-3 * np.sign((x[:, 0] - 0.5) * (x[:, 1] - 0.5)), np.zeros(len(x))])
    body.x = x + 0.01 * body.v
    body._update(0.01)
    work = -np.sum(body.f_int * body.v)
    assert (work > 1e-12) == resists
