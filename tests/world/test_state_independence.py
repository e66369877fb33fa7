"""WorldState: the cube map is never mutated, and copy() is independent of the original."""

from __future__ import annotations

import pytest

from langrobot.world import effects
from langrobot.world.locations import Color, Zone
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import Cube, WorldState


def test_the_cube_map_cannot_be_changed_in_place():
    state = WorldState.from_scene(DEFAULT_SCENE)
    with pytest.raises((TypeError, AttributeError)):
        state.cubes["red-9"] = Cube("red-9", Color.RED)  # type: ignore[index]
    with pytest.raises((TypeError, AttributeError)):
        state.cubes.pop("red-1")  # type: ignore[attr-defined]
    assert len(state.cubes) == 6


def test_assigning_a_new_map_leaves_copies_alone():
    state = WorldState.from_scene(DEFAULT_SCENE)
    copy = state.copy()
    state.cubes = {k: v for k, v in state.cubes.items() if k != "blue-2"}
    assert "blue-2" not in state.cubes and "blue-2" in copy.cubes
    with pytest.raises((TypeError, AttributeError)):
        state.cubes["blue-2"] = copy.cubes["blue-2"]  # type: ignore[index]


def test_copy_is_independent_of_the_original():
    state = WorldState.from_scene(DEFAULT_SCENE)
    before = state.to_dict()
    copy = state.copy()
    effects.targeted_search(copy, Color.GREEN, "center")
    effects.pick(copy)
    effects.place(copy, "red plane")
    copy.piles[0].cubes.append("ghost")
    assert state.to_dict() == before  # the original did not change
    assert copy.location_of("green-1").value == "red plane"
    assert state.location_of("green-1") is Zone.CENTER
