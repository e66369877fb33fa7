"""Putting down the cube the tool holds: the wording -> the program's first step, place_held."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.effects import pick
from langrobot.world.locations import Zone
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState


def holding() -> WorldState:
    """The default scene with the tool holding the center's first cube (red-1)."""
    state = WorldState.from_scene(DEFAULT_SCENE)
    state.selected = state.stack(Zone.CENTER)[0]
    pick(state)
    return state


@pytest.mark.parametrize(
    ("text", "to"),
    [
        ("Place the cube you are holding on the storage area.", "storage area"),
        ("Put the cube you hold on the green plate.", "green plane"),
        ("Put down the cube you are holding on its matching plate.", "matching"),
        ("Put down the cube you hold.", "origin"),
        ("Put the held cube back.", "origin"),
    ],
)
def test_the_held_cube_goes_where_the_text_says(text: str, to: str):
    state = holding()
    result = RulesPlanner().plan(text, state.to_dict())
    assert not result.refused, result.plan
    assert result.program is not None
    assert result.program["steps"] == [{"op": "place_held", "to": to}]
    final = result.validation["predicted_final"]
    held = state.cubes[state.held]
    if to == "storage area":
        assert final["storage area"] == [held.color.value]
    if to == "matching":
        assert final["red plane"] == ["red"]


def test_putting_it_down_then_sorting():
    state = holding()
    result = RulesPlanner().plan(
        "Put the cube you are holding on the storage area, then sort all cubes by colour.",
        state.to_dict(),
    )
    assert not result.refused, result.plan
    assert result.program["steps"][0] == {"op": "place_held", "to": "storage area"}
    assert result.validation["predicted_final"]["red plane"] == ["red", "red"]


def test_nothing_held_is_refused():
    result = RulesPlanner().plan("Put down the cube you are holding.", None)
    assert result.refused and "holds no cube" in result.plan["warning"]


def test_the_held_cube_cannot_come_after_other_moves():
    result = RulesPlanner().plan(
        "Sort all cubes, then put down the cube you are holding.", holding().to_dict()
    )
    assert result.refused
