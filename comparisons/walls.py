"""The wall choice of book Fig. 5.11 for a floor and ceiling, written once: its word (the `--walls` choice of
`spamcv compare` and `spamcv verify`, and the suffix of the 5.10 scene files
book-5.10-rayleigh-benard-spam-<word>.toml) and the boundary kind and wall rules of the scene it stands for
(`spam.boundaries` turns those into the affine image maps)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class WallChoice:
    """One wall treatment: mirror images with the dynamic (2 wall - particle) or static (the wall's own) values,
    or fixed wall particles at rest and at the wall temperature."""

    word: str
    kind: str  # boundaries.y: "mirror" or "fixed"
    rule: str  # the velocity rule of both walls, and the temperature rule of an ideal gas

    def changes(self, gas: bool) -> dict:
        """The scene changes that give the y walls this treatment (temperature rules only for an ideal gas)."""
        out = {"boundaries.y": self.kind}
        for side in ("y_lower", "y_upper"):
            out[f"boundaries.{side}.velocity"] = self.rule
            if gas:
                out[f"boundaries.{side}.temperature"] = self.rule
        return out


WALL_CHOICES = {c.word: c for c in (WallChoice("dynamic", "mirror", "dynamic"), WallChoice("static", "mirror", "static"),
                                     WallChoice("fixed", "fixed", "static"))}
#: the words, in the order the tables list them
WALLS = tuple(WALL_CHOICES)


def wall_choice(word: str) -> WallChoice:
    """The wall choice named `word`; a ValueError naming the choices there are otherwise."""
    if word not in WALL_CHOICES:
        raise ValueError(f"walls = {word!r}: expected one of {', '.join(WALLS)}")
    return WALL_CHOICES[word]
