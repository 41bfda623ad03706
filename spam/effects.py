"""The physical terms a scene can list, with their parameters and the intermediate fields each one needs.

The right-hand side is built from the listed effects only: a field that no listed effect needs (velocity
gradient, temperature gradient, averaged velocity, density rate) is never allocated and the pass that would
compute it is skipped [DESIGN: simulate only the effects a scene calls for].
"""

from __future__ import annotations

from dataclasses import dataclass

from spam.core.loads import WINDOWS_SCHEMA
from spam.core.scene.schema import Key, non_negative, positive
from spam.shifting import SCHEMA as SHIFTING_SCHEMA


@dataclass(frozen=True)
class Effect:
    """One physical term: its scene parameters, what it needs computed first, and what it adds."""

    doc: str
    schema: dict
    needs: tuple = ()  # intermediate fields: "grad_v", "grad_T", "temperature", "v_average", "div_v"
    adds: tuple = ()  # "acceleration", "energy_rate", "position_rate"


def transport_form(book: str, pair: str) -> Key:
    """The `form` key of a transport effect: the book's two passes, or the direct pair difference
    (spam/pair_forms.py), which damps particle-scale noise."""
    return Key(str, "gradient", f"gradient: the book's two passes, {book}; pair: the direct pair difference of "
                                f"{pair}, which damps particle-scale noise (spam/pair_forms.py)",
               choices=("gradient", "pair"))


EFFECTS: dict[str, Effect] = {
    "pressure": Effect(
        "pressure force and compression work: the book's symmetric (P/rho^2)_i + (P/rho^2)_j [book 3.9], or the "
        "difference form",
        {"form": Key(str, "symmetric", "symmetric: the book's (P/rho^2)_i + (P/rho^2)_j, exactly conservative; "
                                       "difference: -(P_j - P_i)/(rho_i rho_j), free of the error proportional to "
                                       "P on a disordered arrangement (spam/pair_forms.py)",
                     choices=("symmetric", "difference")),
         "images": Key(str, "state", "pressure of mirror images: state, from the equation of state of the image's "
                                     "density and temperature (book 5.4, 5.10); hydrostatic, the twin's pressure "
                                     "continued by rho g . (x_image - x_twin) (Adami, Hu and Adams 2012), which a "
                                     "dynamic temperature image cannot push below zero",
                       choices=("state", "hydrostatic")),
         "correction": Key(str, "none", "kernel-gradient correction of the difference form: none; kernel, "
                                        "gradients multiplied by the inverse moment matrix so that a linear "
                                        "pressure (hydrostatic) pushes exactly on any arrangement (Bonet and Lok "
                                        "1999; spam/gradient_correction.py)",
                           choices=("none", "kernel")),
         "energy": Key(str, "galilean", "compression work of the difference form: galilean, -(P/rho) sum_j V_j "
                                        "v_ji . grad w, invariant under a uniform velocity; conservative, the "
                                        "force's adjoint -(P/rho) sum_j V_j (v_i + v_j) . grad w, total energy "
                                        "exact, frame-dependent through the zeroth moment (spam/pair_forms.py)",
                       choices=("galilean", "conservative"))},
        adds=("acceleration", "energy_rate")),
    "viscosity": Effect(
        "Newtonian viscous stress sigma = lambda div(v) I + eta (grad v + grad v^T), lambda = -eta (2D) [book 2.5]",
        {"nu": Key(float, 0.0, "kinematic viscosity (eta = rho nu); give nu or eta", check=non_negative),
         "eta": Key(float, 0.0, "shear viscosity", check=non_negative),
         "lambda_": Key(float, float("nan"), "second viscosity; default -eta in 2D, -2 eta/3 in 3D (no bulk viscosity)"),
         "form": transport_form("grad v then div sigma [book 3.12]", "Morris (1997) and Espanol-Revenga (2003)")},
        needs=("grad_v",), adds=("acceleration", "energy_rate")),
    "heat_conduction": Effect(
        "Fourier heat flux Q = -kappa grad T, by the book's symmetric (Q/rho^2) divergence [book 2.5, 3.9, 5.8] or the "
        "pair difference",
        {"D_T": Key(float, 0.0, "thermal diffusivity (kappa = rho c_v D_T); give D_T or kappa", check=non_negative),
         "kappa": Key(float, 0.0, "thermal conductivity", check=non_negative),
         "form": transport_form("grad T then div Q [book 5.8]", "Cleary and Monaghan (1999)")},
        needs=("grad_T", "temperature"), adds=("energy_rate",)),
    "gravity": Effect(
        "uniform gravitational acceleration, potential energy -m g.r [book 2.2, 3.14]",
        {"g": Key(list, doc="acceleration vector, e.g. [0.0, -0.05]", item=float)},
        adds=("acceleration",)),
    "body_force_windows": Effect(
        "interior body-force windows pulling the two halves apart, a_x = sign(x) dF(t) tri(x), dF growing "
        "linearly in time, at the particles' reference positions [book 9.4, Fig. 9.2]; shared with the finite "
        "elements", WINDOWS_SCHEMA, adds=("acceleration",)),
    "surface_tension": Effect(
        "density-gradient surface potential Phi = c sum_i |grad rho_i|^2 / 2 [book 8.2]; 2D, no images",
        {"coefficient": Key(float, doc="c (book 8.2: 1; 9.6 and 9.12: 1/20)", check=positive)},
        adds=("acceleration",)),
    "curvature": Effect(
        "invariant-curvature strength potential Phi = c sum_i [(rho_xx - rho_yy)^2 / 2 + 2 rho_xy^2], a shear "
        "modulus for a lattice solid (w4 at h = 2.30: G = 0.5 c) [book 5.7, 9.6]; 2D, no images",
        {"coefficient": Key(float, 1.0, "c (book: 1)", check=positive)},
        adds=("acceleration",)),
    "damping": Effect(
        "relaxation drag -v/tau [book 2.3, 3.14]",
        {"tau": Key(float, doc="relaxation time", check=positive),
         "start": Key(float, 0.0, "time from which the damping acts (an undamped phase first, book 5.3)",
                      check=non_negative),
         "frame": Key(str, "lab", "drag relative to the lab, -v/tau, or to the local stream velocity, "
                                  "-(v - <v>)/tau (book 9.7)", choices=("lab", "stream"))},
        adds=("acceleration",)),
    "core": Effect(
        "pair core repulsion phi = epsilon (1 - r^2/sigma^2)^4 for r < sigma [book 3.14, 3.15, 5.3]",
        {"epsilon": Key(float, doc="core energy scale", check=positive),
         "sigma": Key(float, doc="core range (<= h)", check=positive)},
        adds=("acceleration",)),
    "artificial_viscosity": Effect(
        "von Neumann-Richtmyer viscosity in compression, DeltaP = alpha rho h c |div v| + beta rho h^2 (div v)^2 "
        "[book 2.6, 3.13]",
        {"form": Key(str, "pair", "per particle from div v, or per approaching pair", choices=("particle", "pair")),
         "linear": Key(float, 1.0, "coefficient alpha of the linear term (book: 1)", check=non_negative),
         "quadratic": Key(float, 1.0, "coefficient beta of the quadratic term (book: 1)", check=non_negative)},
        adds=("acceleration", "energy_rate")),
    "artificial_stress": Effect(
        "Monaghan's (2000) artificial stress against the tensile instability, beyond the book (cited in 8.3): "
        "R_ij (w_ij / w(dp))^n added to the pair pressure, R_i = epsilon |P_i| / rho_i^2 where P_i < 0",
        {"epsilon": Key(float, 0.2, "strength epsilon (Monaghan: 0.2)", check=positive),
         "n": Key(float, 4.0, "exponent n (Monaghan: 4)", check=positive),
         "spacing": Key(float, 0.0, "particle spacing dp (0: the initial lattice's)", check=non_negative)},
        adds=("acceleration", "energy_rate")),
    "elasticity": Effect(
        "hypoelastic stress deviator s, s_dot = 2 eta (eps_dot - tr(eps_dot) I / 2), sigma = -P I + s; 2D "
        "[book 8.6, 9.7]",
        {"shear_modulus": Key(float, doc="shear modulus eta (Lame constant; book 9.7: 1/2)", check=positive)},
        needs=("grad_v",), adds=("acceleration", "stress_rate")),
    "jaumann": Effect(
        "Jaumann rotation of the stress deviator, (-2 omega s_xy, 2 omega s_xx) [book 8.6, 8.8]; needs elasticity",
        {}, needs=("grad_v",), adds=("stress_rate",)),
    "plasticity": Effect(
        "perfectly plastic yield by radial return of the deviator, the rule shared with the finite elements "
        "[book 2.9, 9.7, 9.13]; needs elasticity",
        {"yield_stress": Key(float, doc="yield strength Y", check=positive),
         "rule": Key(str, "shear", "yield invariant: shear (book 9.13, sigma_xx = 2 Y in tension) or "
                                   "longitudinal_2d (book 2.9)", choices=("shear", "longitudinal_2d"))},
        adds=("stress_rate",)),
    "tensile_failure": Effect(
        "tensile failure: where the mean stress -P exceeds the limit, the particle carries no stress and its "
        "deviator (and continuity density) is reset [book 9.13]",
        {"stress": Key(float, doc="tensile strength sigma_tensile", check=positive),
         "plastic_strain": Key(float, 0.0, "also fail where the equivalent plastic strain exceeds this (0: never; "
                                           "the finite elements' second rule, book 9.10; needs plasticity)",
                               check=non_negative),
         "density": Key(float, 0.0, "stress-free density to reset a continuity density to (0: material.rho0)",
                        check=non_negative)},
        adds=("acceleration",)),
    "torque_correction": Effect(
        "pairwise corrective torques that cancel the angular-momentum change of the non-central SPAM pair forces, "
        "each pair in proportion to its own torque (Hoover, Hoover and Merritt 2004) [book 8.9]; 2D, tensor stress",
        {}, adds=("acceleration",)),
    "xsph": Effect(
        "Monaghan's averaged velocity for the particle motion, r_dot = <v> [book 8.3, 8.4]", {},
        needs=("v_average",), adds=("position_rate",)),
    "particle_shifting": Effect(
        "shifting velocity down the particle-concentration gradient, dv = -beta h c grad C, with the convective "
        "corrections dv . grad of v and e (Lind et al. 2012; delta+-SPH, Sun et al. 2017); beyond the book, "
        "against the particle noise of a lattice fluid under pressure [book 6.11]", SHIFTING_SCHEMA,
        adds=("position_rate", "acceleration", "energy_rate")),
}


def effect_schemas() -> dict:
    return {name: e.schema for name, e in EFFECTS.items()}


def needed_fields(listed, artificial_viscosity_form: str | None = None, damping_frame: str = "lab",
                  convected: tuple = (), pair_forms: tuple = ()) -> set:
    """Intermediate fields required by the listed effects; `convected` names the gradients ("grad_v",
    "grad_T") whose convective corrections particle shifting adds; effects in `pair_forms` (viscosity or heat
    conduction as direct pair sums) need no gradient pass."""
    needs = set(convected)
    for name in listed:
        if name not in pair_forms:
            needs |= set(EFFECTS[name].needs)
    if artificial_viscosity_form == "particle":
        needs.add("div_v")
    if damping_frame == "stream":
        needs.add("v_average")
    return needs
