"""Images for mirror and sheared-periodic boundaries [book 5.4, 5.9, 5.10; SPEC A.14]."""

import numpy as np

from spam.boundaries import Boundaries, Ghosts, Wall, wrap_sheared


def _box(**walls):
    lower, upper = np.zeros(2), np.full(2, 10.0)
    w = (Wall(0, 0.0, **walls.get("left", {})), Wall(0, 10.0), Wall(1, 0.0, **walls.get("bottom", {})),
         Wall(1, 10.0))
    return Boundaries(kinds=("mirror", "mirror"), lower=lower, upper=upper, walls=w)


def test_a_corner_particle_has_three_images():
    g = Ghosts(_box(), h=3.0)
    gx = g.build(np.array([[0.5, 1.0], [5.0, 5.0], [5.0, 9.0]]), 0.0)
    corner = sorted(map(tuple, gx[g.twin == 0].round(12)))
    assert corner == [(-0.5, -1.0), (-0.5, 1.0), (0.5, -1.0)]
    assert (g.twin == 1).sum() == 0 and (g.twin == 2).sum() == 1


def test_wall_rules_on_image_values():
    """Dynamic mirror: (T, v)_image = 2 (T, v)_wall - (T, v)_interior [book 5.10]; free slip reverses the normal
    velocity; an insulated wall copies T; in the corner the two rules compose."""
    g = Ghosts(_box(bottom={"velocity": "dynamic", "temperature": "dynamic", "T": 1.5},
                    left={"velocity": "free_slip", "temperature": "insulated"}), h=3.0)
    x = np.array([[0.5, 1.0]])
    g.build(x, 0.0)
    v = g.velocity(np.array([[0.2, 0.3]]))[1:]
    T = g.temperature(np.array([1.2]))[1:]
    by_position = {tuple(p.round(12)): (tuple(vv), t) for p, vv, t in zip(g.build(x, 0.0), v, T)}
    assert by_position[(-0.5, 1.0)] == ((-0.2, 0.3), 1.2)  # left, free slip, insulated
    assert by_position[(0.5, -1.0)][0] == (-0.2, -0.3)  # bottom, no slip
    assert abs(by_position[(0.5, -1.0)][1] - 1.8) < 1e-15  # 2 * 1.5 - 1.2
    assert by_position[(-0.5, -1.0)][0] == (0.2, -0.3)  # both
    assert abs(by_position[(-0.5, -1.0)][1] - 1.8) < 1e-15


def test_sheared_images_and_crossing():
    """Images above/below a sheared box are shifted by +-eps_dot L t in x [book 5.9]."""
    b = Boundaries(kinds=("periodic", "sheared"), lower=np.zeros(2), upper=np.full(2, 10.0), shear_rate=0.1)
    g = Ghosts(b, h=2.0)
    gx = g.build(np.array([[1.0, 0.5], [9.5, 9.0]]), t=3.0)  # offset = 0.1 * 10 * 3 = 3
    assert np.allclose(sorted(map(tuple, gx)), [(4.0, 10.5), (6.5, -1.0)])
    x = np.array([[1.0, 10.2], [1.0, -0.2]])
    wrap_sheared(x, b.lower, b.upper, 3.0)
    assert np.allclose(x, [[8.0, 0.2], [4.0, 9.8]])
