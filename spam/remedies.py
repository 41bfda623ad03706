"""Named particle schemes: sets of effect options against particle noise, applied to any fluid scene.

``book`` is the book's scheme as the scene states it. Each other name switches on one remedy from modern SPH
(measured one by one and together by ``spamcv verify``; README "A SPAM fluid that converges"):

* ``difference-pressure``: the pressure force in difference form (spam/pair_forms.py), which a uniform pressure
  cannot push on a disordered arrangement;
* ``pair-viscosity``: viscosity and heat conduction as direct pair differences (spam/pair_forms.py), which damp
  particle-scale noise that the book's nested gradient form cannot see;
* ``shifting``: the delta+-SPH shifting velocity with its convective corrections (spam/effects/particle_shifting.py);
  ``shifting-lind`` the Fickian law of Lind et al. 2012 without the anti-clumping term; ``tvf`` the
  transport velocity of a background pressure p_b = 1 (Adami, Hu and Adams 2013), the mean pressure of the
  verification flows and of the Rayleigh-Benard gas;
* ``wendland-c4``: Wendland's C4 weight function instead of Lucy's (smoother pair forces, no pairing instability
  at large neighbour counts; Dehnen and Aly 2012), best with the joint limit's growing h/dx;
* ``wendland-shifting``: Wendland's C4 weight in the shifting only (resolution.shifting_kernel), the term whose
  weight moves the Rayleigh-Benard roll centres (README);
* ``gradient-correction``: the difference pressure with kernel-gradient-corrected pair gradients
  (spam/gradient_correction.py), exact for a linear (hydrostatic) pressure on any arrangement;
* ``conservative-work``: the difference pressure with the work that conserves total energy with it (its
  adjoint, frame-dependent; spam/pair_forms.py);
* ``hydrostatic-images``: mirror images carry their twin's pressure continued hydrostatically instead of the
  pressure of their image temperature;
* ``relaxed-start``: a relaxed, disordered start (``initial.lattice = "glass"``, spam/relaxation.py) instead of
  the lattice, which a fluid under pressure rearranges (book 6.11);
* ``shepard-density``: the summed density normalised by the summed volumes (Randles and Libersky 1996;
  spam/passes.py:density), which takes out its particle-to-particle part of the arrangement's error;
* ``continuity``: the density integrated by the continuity equation instead of summed [book 3.7];
  ``delta-sph`` the same with the delta-SPH density diffusion of Antuono et al. 2010
  (spam/effects/density_diffusion.py);
* ``recommended``: difference-pressure, pair-viscosity and hydrostatic-images together, the set the verification
  flows single out (README, "A SPAM fluid that converges").

Names join with '+' ("recommended+shifting").

A remedy only sets options of effects the scene already lists, or adds one of the numerical remedy units
(particle shifting, density diffusion): it never adds physics the scene does not call for.
"""

from __future__ import annotations

REMEDIES: dict[str, dict] = {
    "book": {},
    "difference-pressure": {"effects.pressure.form": "difference"},
    "gradient-correction": {"effects.pressure.form": "difference", "effects.pressure.correction": "kernel"},
    "conservative-work": {"effects.pressure.form": "difference", "effects.pressure.energy": "conservative"},
    "hydrostatic-images": {"effects.pressure.images": "hydrostatic"},
    "pair-viscosity": {"effects.viscosity.form": "pair", "effects.heat_conduction.form": "pair"},
    "shifting": {"effects.particle_shifting": {}},
    "shifting-lind": {"effects.particle_shifting": {}, "effects.particle_shifting.law": "lind"},
    "tvf": {"effects.particle_shifting": {}, "effects.particle_shifting.law": "tvf",
            "effects.particle_shifting.background_pressure": 1.0},
    "wendland-c4": {"resolution.kernel": "wendland_c4"},
    "wendland-shifting": {"resolution.shifting_kernel": "wendland_c4"},
    "relaxed-start": {"initial.lattice": "glass"},
    "shepard-density": {"resolution.density": "normalised"},
    "continuity": {"resolution.density": "continuity"},
    "delta-sph": {"resolution.density": "continuity", "effects.density_diffusion": {}},
}

#: effects a remedy may add to a scene: numerical remedies, not physics
REMEDY_UNITS = ("particle_shifting", "density_diffusion")
REMEDIES["recommended"] = {**REMEDIES["difference-pressure"], **REMEDIES["pair-viscosity"],
                           **REMEDIES["hydrostatic-images"]}


def remedy_settings(name: str) -> dict:
    """The scene settings of scheme `name`: one of REMEDIES, or several joined by '+' (for example
    'pair-viscosity+shifting')."""
    settings = {}
    for part in name.split("+"):
        if part not in REMEDIES:
            raise ValueError(f"remedy {name!r}: {part!r} is not one of {', '.join(REMEDIES)} (join several with '+')")
        settings.update(REMEDIES[part])
    return settings


def remedy_changes(name: str, listed_effects) -> dict:
    """The scene changes {dotted key: value} (for `Scene.replace`) that turn scheme `name` on for a scene listing
    `listed_effects` (effect names)."""
    return {key: value for key, value in remedy_settings(name).items()
            if not (key.startswith("effects.") and key.split(".")[1] not in (*listed_effects, *REMEDY_UNITS))}


def remedy_overrides(name: str, listed_effects) -> list[str]:
    """The same changes as `--set key=value` overrides, the form a user types."""
    return [f"{key}={{}}" if value == {} else f'{key}="{value}"' if isinstance(value, str) else f"{key}={value!r}"
            for key, value in remedy_changes(name, listed_effects).items()]
