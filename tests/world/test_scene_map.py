"""A scene map in any of its three forms gives the world state it describes."""

from __future__ import annotations

from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, scene_from_dict
from langrobot.world.scene_map import state_from_scene_map
from langrobot.world.state import WorldState


def _moved() -> WorldState:
    """The default scene with one cube held: a state no scene file can describe."""
    state = WorldState.from_scene(DEFAULT_SCENE)
    data = state.to_dict()
    top = data["piles"][0]["cubes"].pop()
    data["held"] = top
    data["held_from"] = data["piles"][0]["location"]
    return WorldState.from_dict(data)


def test_the_executors_scene_map_gives_the_state_under_state():
    state = _moved()
    scene_map = {"version": 1, "cubes": [], "state": state.to_dict()}
    assert state_from_scene_map(scene_map).to_dict() == state.to_dict()


def test_a_state_dict_is_read_as_it_is():
    state = _moved()
    assert state_from_scene_map(state.to_dict()).to_dict() == state.to_dict()


def test_a_scene_files_form_gives_its_initial_state():
    scene: SceneSpec = scene_from_dict(DEFAULT_SCENE.to_dict())
    expected = WorldState.from_scene(scene).to_dict()
    assert state_from_scene_map(DEFAULT_SCENE.to_dict()).to_dict() == expected
    assert expected["held"] is None
