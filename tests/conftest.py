"""Shared test helpers: reference numbers from data/reference, scene loading with overrides."""

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "data" / "scenes"


@pytest.fixture(scope="session")
def book():
    """Book reference numbers for the SPAM core (data/reference/book-spam-core.json)."""
    return json.loads((ROOT / "data" / "reference" / "book-spam-core.json").read_text())


def scene_path(name: str) -> Path:
    return SCENES / name
