"""'(Onto) the green cube' as a destination names one cube: the one an earlier clause moved,
or the only one of the scene; with several and none moved it is refused. 'A green cube' is
any exposed one."""

from __future__ import annotations

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import scene_from_dict

TWO_GREENS = scene_from_dict({"cubes": {"center": ["red", "green"], "right": ["green", "blue"]}})
ONE_GREEN = scene_from_dict({"cubes": {"center": ["red", "green"], "right": ["blue"]}})


def _final(result):
    return result.validation["predicted_final"]


def test_the_green_cube_among_two_is_refused_as_ambiguous():
    result = RulesPlanner(TWO_GREENS).plan("Put the red cube on the green cube.")
    assert result.refused
    assert (
        "'the green cube' to put a cube on is ambiguous: there are 2 green cubes"
        in (result.plan["warning"])
    )


def test_a_green_cube_and_the_only_green_cube_are_fine():
    assert not RulesPlanner(TWO_GREENS).plan("Put the red cube on a green cube.").refused
    only = RulesPlanner(ONE_GREEN).plan("Put the red cube on the green cube.")
    assert not only.refused
    assert _final(only)["center"] == ["green", "red"]


def test_the_green_cube_just_moved_is_the_one_landed_on():
    """Before, the blue cube went onto the other green cube (the one in the center)."""
    for text in (
        "Move the green cube from the right zone to the red plate, then put the blue cube on "
        "the green cube.",
        "Move the green cube from the right zone to the red plate, then put the blue cube on "
        "top of the green one.",
    ):
        result = RulesPlanner(TWO_GREENS).plan(text)
        assert not result.refused, result.plan
        assert _final(result)["red plane"] == ["green", "blue"], text
        assert _final(result)["center"] == ["red", "green"], text
