"""XSPH [book 8.3, 8.4]: the particles move with Monaghan's averaged velocity
<v>_i = v_i + sum_j (m_ij / rho_ij) (v_j - v_i) w_ij instead of their own (spam/passes.py:gradients)."""

from __future__ import annotations

from spam.effects.base import Effect


class XSPH(Effect):
    """Monaghan's averaged velocity for the particle motion, r_dot = <v> [book 8.3, 8.4]."""

    name = "xsph"
    schema = {}
    needs = frozenset({"v_average"})

    def motion(self, ev):
        ev.position_rate[:] = ev.v_avg
