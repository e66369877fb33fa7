"""The opposite of "its own colour" (issue 21): "a plate of a different colour", "the wrong
plates", "a plate that is not its own colour" put every selected cube on a plate of another
colour, as a goal step (SortedGoal, mismatched) the goal solver plans."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.plans.validator import validate_plan
from langrobot.world.locations import Plate, plate_for
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState


def _mismatched_end(text: str, scene=DEFAULT_SCENE) -> tuple[dict, WorldState]:
    result = RulesPlanner(scene).plan(text)
    assert not result.refused, result.plan["warning"]
    verdict = validate_plan(result.plan, WorldState.from_scene(scene))
    assert verdict.ok, verdict.errors
    return result.program, verdict.predicted


@pytest.mark.parametrize(
    "text",
    [
        "Put every cube on a plate of a different colour.",
        "Put the cubes on the plates with mismatched colours.",
        "Put each cube on a plate that is not its own colour.",
        "Put all the cubes on a different-coloured plate.",
        "Put every cube on a plate other than its own.",
    ],
)
def test_every_cube_ends_on_a_plate_of_another_colour(text):
    program, end = _mismatched_end(text)
    (step,) = program["steps"]
    assert step["op"] == "goal"
    assert step["conditions"] == [{"kind": "sorted", "mismatched": True}]
    for cube in end.cubes.values():
        where = end.location_of(cube.id)
        assert isinstance(where, Plate) and where != plate_for(cube.color), (cube.id, where)


def test_a_colour_goes_to_the_wrong_plates_and_the_rest_stay():
    start = WorldState.from_scene(DEFAULT_SCENE)
    program, end = _mismatched_end("Move the red cubes to the wrong plates.")
    assert program["steps"][0]["conditions"] == [
        {"kind": "sorted", "colors": ["red"], "mismatched": True}
    ]
    for cube in end.cubes.values():
        where = end.location_of(cube.id)
        if cube.color.value == "red":
            assert isinstance(where, Plate) and where != plate_for(cube.color)
        else:
            assert where == start.location_of(cube.id)


def test_the_one_cube_of_a_colour_may_be_named_as_the_cube():
    scene = scene_from_dict({"seed": 1, "cubes": {"center": ["red", "green"]}})
    _, end = _mismatched_end("Move the red cube to a plate of another colour.", scene)
    assert end.location_of("red-1") not in (plate_for(end.cubes["red-1"].color), None)


@pytest.mark.parametrize(
    ("text", "said"),
    [
        # one of two red cubes: which cube is not a whole colour
        ("Move the red cube to a plate of another colour.", "only every cube"),
        ("Move one blue cube to the wrong plate.", "only every cube"),
    ],
)
def test_what_the_goal_cannot_say_is_refused(text, said):
    result = RulesPlanner().plan(text)
    assert result.refused and said in result.plan["warning"]


def test_a_different_plate_is_not_a_colour_relation():
    # "a different plate" says nothing of colours: not read as the mismatched goal
    result = RulesPlanner().plan("Put every cube on a different plate.")
    assert result.refused
