"""Scenes: the one description of a problem, validated once at the edge (TOML or a dict in, typed `Section`s out)."""

from spam.core.scene.schema import REQUIRED, Key, SceneError, Section, Table, document, scene_meta, validate
from spam.core.scene.load import Draft, Scene, load_scene, parse_override, read_scene

__all__ = [
    "REQUIRED", "Key", "SceneError", "Section", "Table", "document", "scene_meta", "validate",
    "Draft", "Scene", "load_scene", "parse_override", "read_scene",
]
