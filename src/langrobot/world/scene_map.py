"""The world state a scene map describes.

A scene map reaches the planners and the views in one of three forms: the
executor's persisted scene map (the state under ``state``), a
``WorldState.to_dict()`` form, or a scene file's form.
"""

from __future__ import annotations

from langrobot.runtime import JSON
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState


def state_from_scene_map(scene_map: JSON) -> WorldState:
    """A world state from a scene map: the executor's persisted scene map (with ``state``),
    a ``WorldState.to_dict()`` form, or a scene file's form."""
    if isinstance(scene_map.get("state"), dict):
        scene_map = scene_map["state"]
    if "piles" in scene_map:
        return WorldState.from_dict(scene_map)
    return WorldState.from_scene(scene_from_dict(scene_map))
