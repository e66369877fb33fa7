"""Wordings of issue 21's families, fifth round (branch reach2), written before their rules:
"completely" after or before a clear (every cube of the place, which a clear moves
anyway), and "another" (one more cube of the colour than the clauses before moved)."""

from __future__ import annotations

from typing import Any

import planning_support as support
import pytest
from planning_support import BURIED, plan_on

from langrobot.plans.validator import validate_plan
from langrobot.world.locations import Plate, Zone
from langrobot.world.state import WorldState

SCENES: dict[str, dict[str, Any]] = {
    "buried": BURIED,
    "spread": {
        "seed": 41,
        "cubes": {"center": ["red", "blue"], "right": ["red", "green"], "left": ["red"]},
    },
}


def state_of(scene: str) -> WorldState:
    return support.state_of(scene, SCENES)


def plan(text: str, scene: str):
    return plan_on(text, scene, SCENES)


# --- "completely" ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "plain", "scene", "place"),
    [
        ("Clear the red plate completely.", "Clear the red plate.", "buried", Plate.RED),
        ("Completely clear the storage area.", "Clear the storage area.", "buried", Plate.STORAGE),
        (
            "Empty the storage area completely onto the blue plate.",
            "Empty the storage area onto the blue plate.",
            "buried",
            Plate.STORAGE,
        ),
        ("Clear the right zone completely.", "Clear the right zone.", "spread", Zone.RIGHT),
        ("Fully clear the red plane.", "Clear the red plane.", "buried", Plate.RED),
    ],
)
def test_completely_clear_is_clear(text, plain, scene, place):
    start, result = plan(text, scene)
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok and verdict.predicted is not None
    assert verdict.predicted.stack(place) == []
    _, same = plan(plain, scene)
    assert result.program["steps"] == same.program["steps"]


@pytest.mark.parametrize(
    "text",
    [
        # a move is not done "completely": no rule gives the word a meaning there
        "Move the red cubes completely to the storage area.",
        "Completely put the blue cube on the blue plate.",
    ],
)
def test_completely_elsewhere_is_refused(text):
    _, result = plan(text, "spread")
    assert result.refused, result.program


# --- "another" ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "scene"),
    [
        ("Put a red cube on the storage area, then put another red cube on it.", "spread"),
        (
            "Move one red cube to the blue plate and then another red cube to the blue plate.",
            "spread",
        ),
        ("Put a red cube in storage, then another red cube on top.", "default"),
    ],
)
def test_another_is_one_more_cube_of_the_colour(text, scene):
    start, result = plan(text, scene)
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok and verdict.predicted is not None
    moved = [m["cube"] for m in result.validation["predicted_moves"]]
    assert len(moved) == 2 and len(set(moved)) == 2, moved
    assert all(c.startswith("red") for c in moved), moved


def test_another_needs_a_cube_before_it():
    # with no earlier clause, "another" than which? (the move history is not read for it)
    _, result = plan("Put another red cube on the storage area.", "spread")
    assert result.refused, result.program


def test_another_beyond_the_cubes_there_is_refused():
    # the default scene has two red cubes: a third is not there
    _, result = plan(
        "Put a red cube in storage, then another red cube on it, then another red cube on it.",
        "default",
    )
    assert result.refused, result.program


# --- the possessive "the storage stack's top cube" ------------------------------------------

SCENES["tall"] = {
    "seed": 13,
    "cubes": {
        "storage area": ["red", "blue", "green", "red"],
        "green plane": ["blue", "green"],
        "top": ["blue"],
    },
}


@pytest.mark.parametrize(
    ("text", "plain", "scene"),
    [
        (
            "Move the storage stack's top cube to the green plate.",
            "Move the top cube of the storage stack to the green plate.",
            "buried",
        ),
        (
            "Move the red plate's top cube to the green plate.",
            "Move the top cube of the red plate to the green plate.",
            "buried",
        ),
        (
            "Put the green stack's top cube on the red plate.",
            "Put the top cube of the green stack on the red plate.",
            "tall",
        ),
        (
            "Move the storage area's top cube to the blue plate.",
            "Move the top cube of the storage area to the blue plate.",
            "tall",
        ),
    ],
)
def test_a_stack_s_top_cube_is_the_top_cube_of_the_stack(text, plain, scene):
    start, result = plan(text, scene)
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok
    _, same = plan(plain, scene)
    assert not same.refused
    assert result.program["steps"] == same.program["steps"]
    assert len(result.validation["predicted_moves"]) == 1


def test_the_top_cube_of_an_empty_stack_is_refused():
    _, result = plan("Move the red stack's top cube to the storage area.", "default")
    assert result.refused, result.program
