"""Ambiguity: readings that lead to different plans are refused with the readings named;
readings that lead to the same plan are fine.

The offline grammar reads a source written once at the end of a list ("one red cube and
one blue cube from the right zone") in two ways: every item takes it, or only the item it
follows. The planner compiles both readings.
"""

from __future__ import annotations

from langrobot.planning.rules import RulesPlanner
from langrobot.planning.understand import understand
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState

TWO_REDS = {"center": ["red", "green"], "right": ["red", "blue"]}


def test_readings_with_different_plans_are_refused_and_named():
    planner = RulesPlanner(scene_from_dict({"cubes": TWO_REDS}))
    result = planner.plan(
        "Move one red cube and one blue cube from the right zone to the storage area."
    )
    assert result.refused
    warning = result.plan["warning"]
    assert "more than one way" in warning
    assert "(1) 'from right zone' also applies to 'one red cube'" in warning
    assert "(2) 'from right zone' applies only to the item it follows" in warning
    assert "red-2 right -> storage area" in warning  # reading 1 takes the right zone's red
    assert "red-1 center -> storage area" in warning  # reading 2 the center's


def test_readings_with_the_same_plan_are_fine():
    """On the default scene the center's green is the one either reading takes."""
    text = "Move one green cube and one blue cube from center zone to storage area."
    got = understand(text, WorldState.from_scene(DEFAULT_SCENE))
    assert got.alternatives, "the text has a second reading"
    result = RulesPlanner().plan(text, None)
    assert not result.refused, result.plan
    moved = [(m["cube"], m["from"]) for m in result.validation["predicted_moves"]]
    assert sorted(moved) == [("blue-1", "center"), ("green-1", "center")]


def test_a_source_per_item_is_not_ambiguous():
    text = "Move one red cube from the right zone and one blue cube from the right zone to the storage area."
    got = understand(text, WorldState.from_scene(scene_from_dict({"cubes": TWO_REDS})))
    assert got.program is not None and not got.alternatives
    result = RulesPlanner(scene_from_dict({"cubes": TWO_REDS})).plan(text)
    assert not result.refused, result.plan


def test_a_shared_destination_has_one_reading():
    """ "to the storage area" at the end must apply to every item (the first has no other)."""
    got = understand(
        "Move one red cube from the center and one blue cube from the right to the storage area.",
        WorldState.from_scene(DEFAULT_SCENE),
    )
    assert got.program is not None and not got.alternatives
