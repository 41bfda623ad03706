"""What the two transport effects (viscosity, heat conduction) share: the choice between the book's two passes
and the direct pair difference of spam/pair_forms.py [book 3.12, 5.8]."""

from __future__ import annotations

from spam.core.scene.schema import Key


def transport_form(book: str, pair: str) -> Key:
    """The `form` key of a transport effect: the book's two passes, or the direct pair difference
    (spam/pair_forms.py), which damps particle-scale noise."""
    return Key(str, "gradient", f"gradient: the book's two passes, {book}; pair: the direct pair difference of "
                                f"{pair}, which damps particle-scale noise (spam/pair_forms.py)",
               choices=("gradient", "pair"))


def exactly_one(scene, effect: str, a: str, b: str) -> None:
    """A transport coefficient is given once: as a diffusivity or as a conductivity/viscosity, not both."""
    from spam.core.scene.schema import SceneError

    p = getattr(scene.effects, effect)
    if (getattr(p, a) > 0) == (getattr(p, b) > 0):
        raise SceneError(f"key 'effects.{effect}': give exactly one of {a} or {b} > 0 "
                         f"({a} = {getattr(p, a)!r}, {b} = {getattr(p, b)!r})")
