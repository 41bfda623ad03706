"""The wall choice is written once (comparisons.walls): each word's scene file says what its kind and rules say."""

import pytest

from comparisons.solvers import load_scene
from comparisons.walls import WALLS, wall_choice
from tests.conftest import SCENES


@pytest.mark.parametrize("word", WALLS)
def test_each_5_10_scene_file_is_its_wall_choice(word):
    scene = load_scene(SCENES / f"book-5.10-rayleigh-benard-spam-{word}.toml")
    for key, value in wall_choice(word).changes(gas=True).items():
        section = scene.values
        for part in key.split("."):
            section = section[part]
        assert section == value, key


def test_an_unknown_word_names_the_choices():
    with pytest.raises(ValueError, match="dynamic, static, fixed"):
        wall_choice("sticky")
