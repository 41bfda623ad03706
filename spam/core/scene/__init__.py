"""Scenes: the one description of a problem, validated once at the edge (TOML in, typed `Section`s out)."""

from spam.core.scene.schema import REQUIRED, Key, SceneError, Section, Table, document, scene_meta, validate
from spam.core.scene.load import Scene, load_scene, parse_override, solver_module

__all__ = [
    "REQUIRED", "Key", "SceneError", "Section", "Table", "document", "scene_meta", "validate",
    "Scene", "load_scene", "parse_override", "solver_module",
]
