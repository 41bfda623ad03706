"""What every effect unit is, and the workspace one evaluation of the right-hand side hands to the units.

An effect is one physical term [DESIGN: simulate only the effects a scene calls for]. Its class holds the
term's scene keys (`schema`), its cross-key checks (`check`), its parameters as plain values (`__init__`), the
intermediate fields it needs computed first (`needs`), and its contribution, as one method per stage of the
right-hand side that it takes part in (spam/rates.py runs the stages in this order, and in each stage the listed
effects in the order of `spam.effects:EFFECTS`):

=============  ===========================================================================================
stage          what the method does with the evaluation `ev`
=============  ===========================================================================================
pressure       sets or changes the mechanical pressure ev.P_force of every point (particles and images)
fluxes         adds to the stress tensor (ev.tensor_stress()), sets the heat flux ev.q, or hands the
               pressure to the pair forms (ev.P_pair)
pair_terms     sets its coefficients of the two fused pair passes: ev.forces_terms (spam/passes.py:forces)
               and ev.pair_form (spam/pair_forms.py)
passes         runs a pass of its own after the force passes, adding to ev.acc (and ev.e_dot)
body           adds a body acceleration to ev.acc
motion         changes the position rate ev.position_rate (and its convective corrections)
state_rates    writes the rate of a state column of its own into ev.dy
=============  ===========================================================================================

A unit whose term carries a variable of its own (a thermostat's friction, book 6.7) names its state columns in
`columns`; the right-hand side gives it the first of them as `col` (`spam.effects:state_columns`), so that the
integrators, checkpoints and a Lyapunov twin carry them with the particles.

An effect that has no method for a stage costs nothing there; an intermediate field no listed effect needs is
never allocated.
"""

from __future__ import annotations

import numpy as np

STAGES = ("pressure", "fluxes", "pair_terms", "passes", "body", "motion", "state_rates")

EMPTY1 = np.zeros(0)
EMPTY2 = np.zeros((0, 0))
EMPTY3 = np.zeros((0, 0, 0))


class Effect:
    """One physical term of a SPAM scene; subclasses set `name` and `schema` and define the stage methods they
    take part in."""

    name: str = ""
    schema: dict = {}
    #: intermediate fields computed before the stages: "grad_v", "grad_T", "temperature", "v_average", "div_v",
    #: "first_moments" (the kernel moments M_i), "concentration" (the shifting's concentration gradient, with the
    #: unit's `concentration_law`), all in the gradient pass (spam/passes.py:gradients), and "virial" (the pair
    #: virial of every evaluation, not only of the observations)
    needs: frozenset = frozenset()
    #: names of the state columns this unit integrates (a global variable repeats the same value in every row)
    columns: tuple = ()
    col: int = -1
    #: False for a unit that keeps a per-particle array from one evaluation to the next in the evaluation's
    #: numbering, which the cell order would scramble (spam/cell_order.py)
    reorderable: bool = True

    def __init__(self, params, setup):
        """`params`: the scene's table of this effect; `setup`: a `Setup` with the scene and the kernel."""
        self.params = params

    @classmethod
    def check(cls, scene) -> None:
        """Cross-key checks of this effect against the rest of the scene (raise SceneError)."""

    def __repr__(self) -> str:
        return f"<effect {self.name}>"


#: terms that may take a weight function of their own (resolution.<term>_kernel), to isolate a weight's error
TERM_WEIGHTS = {"density": "density sum [book 3.6]", "transport": "pair viscosity and conduction (spam/pair_forms.py)",
                "shifting": "particle shifting (spam/effects/particle_shifting.py)"}


class Setup:
    """What an effect may read when it is built: the scene, the dimension and the weight function."""

    def __init__(self, scene, kernel: int, norm: float, h: float):
        self.scene, self.kernel, self.norm, self.h = scene, kernel, norm, h
        self.dim = scene.domain.dimension

    def term_weight(self, term: str) -> tuple:
        """(kernel, norm) of one of TERM_WEIGHTS: its own resolution.<term>_kernel where the scene gives one, else
        the scene's weight function."""
        from spam.kernels import KERNELS, normalisation

        name = getattr(self.scene.resolution, f"{term}_kernel", "") if "resolution" in self.scene else ""
        return (KERNELS[name], normalisation(KERNELS[name], self.dim, self.h)) if name else (self.kernel, self.norm)

    def weight(self, r: float, term: str = "") -> float:
        """w(r) of the scene's weight function, or of `term`'s own."""
        from spam.kernels import kernel as kernel_value

        kind, norm = self.term_weight(term) if term else (self.kernel, self.norm)
        return float(kernel_value(kind, norm, self.h, r)[0])

    def initial_spacing(self) -> float:
        """Nearest-neighbour distance of the scene's initial lattice."""
        from spam.lattices import TRIANGULAR_SPACING

        ini = self.scene.initial
        if ini.spacing:
            return ini.spacing
        if ini.lattice == "triangular":
            return TRIANGULAR_SPACING / np.sqrt(ini.density)
        return ini.density ** (-1.0 / self.dim)


class Evaluation:
    """The fields of one evaluation of the right-hand side, shared by the stages.

    Points 0..N-1 are the particles, N..M-1 their images; `extend(how, values)` carries a per-particle field to
    the images by the wall rules (spam/boundaries.py:Ghosts)."""

    def __init__(self, rates, y, t, with_energies):
        self.rates, self.model, self.y, self.t = rates, rates.m, y, t
        self.with_energies = with_energies
        self.N, self.D = y.shape[0], rates.D
        self.extend = rates.extend
        self.reference_x = rates.m.reference_x
        self.sigma = None  # the stress tensor, made on the first contribution
        self.q = EMPTY2
        self.P_pair = EMPTY1
        self.broken = None
        self.forces_terms, self.pair_form = ForceTerms(), PairForm()
        self.outputs = {}
        self._done = set()

    def tensor_stress(self) -> np.ndarray:
        """sigma of every point, -P_force I until an effect adds to it."""
        if self.sigma is None:
            self.sigma = -self.P_force[:, None, None] * np.eye(self.D)
            self.rates.allocated.add("stress")
        return self.sigma

    def once(self, name: str) -> bool:
        """True the first time a shared pass `name` is asked for in this evaluation (two effects, one pass)."""
        if name in self._done:
            return False
        self._done.add(name)
        return True


class BodyTerms:
    """What the `body` and `state_rates` stages read and change, for a solver without the particle right-hand
    side (spam/md.py): the state y and its rates dy (set before `state_rates`), the pair virial when asked for."""

    def __init__(self, acc, v, t, N, reference_x, mass=EMPTY1, y=EMPTY2, virial=EMPTY3, with_energies=False):
        self.acc, self.v, self.t, self.N, self.reference_x = acc, v, t, N, reference_x
        self.mass, self.y, self.virial, self.with_energies = mass, y, virial, with_energies
        self.v_avg = None
        self.dy = EMPTY2


class ForceTerms:
    """The coefficients of the fused book-form pass (spam/passes.py:forces) that effects set; zero is off."""

    def __init__(self):
        self.av_linear, self.av_quadratic = 0.0, 0.0  # pair artificial viscosity [book 3.13]
        self.core_eps, self.core_sigma = 0.0, 1.0  # core potential [book 3.14]
        self.art_R, self.art_n, self.art_w = EMPTY1, 4.0, 1.0  # Monaghan's artificial stress
        self.core_energy, self.mirror_energy = EMPTY1, EMPTY1  # the core potential's energies, when asked for

    @property
    def active(self) -> bool:
        return bool(self.av_linear or self.av_quadratic or self.core_eps or self.art_R.size)

    def packed(self, is_ghost_mirror) -> tuple:
        return (self.av_linear, self.av_quadratic, self.core_eps, self.core_sigma, is_ghost_mirror, self.art_R,
                self.art_n, self.art_w)


class PairForm:
    """The terms of the direct pair pass (spam/pair_forms.py) that effects set; zero length is off."""

    def __init__(self):
        self.P, self.correction, self.conservative = EMPTY1, EMPTY3, False  # difference pressure
        self.shear, self.normal = EMPTY1, EMPTY1  # pair viscosity A_i, B_i
        self.kappa = EMPTY1  # pair conduction
        self.transport_weight = (-1, 0.0)  # (kernel, norm) of viscosity and conduction; kernel -1: the pressure's

    @property
    def active(self) -> bool:
        return bool(self.P.size or self.shear.size or self.kappa.size)

    def packed(self) -> tuple:
        return self.P, self.correction, self.conservative, self.shear, self.normal, self.kappa, self.transport_weight
