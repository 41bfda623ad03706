"""Where the repository and its data live: the checkout root, data/scenes/ and data/reference/."""

from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCENES = REPO / "data" / "scenes"
REFERENCE = REPO / "data" / "reference"
