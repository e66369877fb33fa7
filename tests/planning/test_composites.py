"""Composite operations made of picks and places: swapping tops, reversing a stack, moving a whole stack."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import PlanResult
from langrobot.world.scene import scene_from_dict

SCENE = {
    "storage area": ["blue", "red", "green"],
    "red plane": ["red", "blue"],
    "center": ["green"],
}


def plan(text: str) -> PlanResult:
    return RulesPlanner(scene_from_dict({"cubes": SCENE})).plan(text, None)


def final(result: PlanResult) -> dict[str, list[str]]:
    assert not result.refused, result.plan
    assert result.validation is not None and result.validation["ok"]
    return result.validation["predicted_final"]


def test_swap_the_tops_of_two_plates():
    got = final(plan("Swap the top cubes of the red plate and the storage area."))
    assert got["storage area"] == ["blue", "red", "blue"]
    assert got["red plane"] == ["red", "green"]
    assert sorted(got["center"]) == ["green"]


def test_reverse_a_stack():
    got = final(plan("Reverse the stack on the storage area."))
    assert got["storage area"] == ["green", "red", "blue"]
    assert got["red plane"] == ["red", "blue"]


@pytest.mark.parametrize(
    "text",
    [
        "Move the whole stack from the storage area to the blue plate.",
        "Move the whole stack from the storage area to the blue plate, keeping its order.",
        "Move the entire storage stack to the blue plate in the same order.",
    ],
)
def test_move_a_whole_stack_keeping_its_order(text: str):
    got = final(plan(text))
    assert got["storage area"] == [] and got["blue plane"] == ["blue", "red", "green"]


@pytest.mark.parametrize(
    "text",
    [
        "Move the entire storage stack to the blue plate upside down.",
        "Move the whole stack from the storage area to the blue plate, reversing its order.",
    ],
)
def test_move_a_whole_stack_reversing_it(text: str):
    result = plan(text)
    got = final(result)
    assert got["blue plane"] == ["green", "red", "blue"]
    assert len(result.validation["predicted_moves"]) == 3  # each top straight across


def test_nothing_to_swap_or_reverse_is_refused():
    assert (
        "empty"
        in plan("Swap the top cubes of the green plate and the storage area.").plan["warning"]
    )
    assert plan("Reverse the stack on the blue plate.").refused


def test_swap_two_cubes_in_zones_and_on_a_plate():
    scene = {"center": ["green"], "right": ["blue"], "storage area": ["red", "blue"]}
    planner = RulesPlanner(scene_from_dict({"cubes": scene}))
    result = planner.plan("Swap the green cube in the center with the blue cube in the right zone.")
    got = final(result)
    assert got["center"] == ["blue"] and got["right"] == ["green"]
    result = planner.plan(
        "Swap the green cube in the center with the blue cube on top of the storage stack."
    )
    got = final(result)
    assert got["storage area"] == ["red", "green"] and sorted(got["center"]) == ["blue"]
    same = planner.plan(
        "Swap the blue cube in the right zone with the blue cube on the storage area."
    )
    assert same.refused and "same colour" in same.plan["warning"]
