"""References to earlier instructions in a place or a cube phrase (issue 21, family 2):
"on top of it / them" with no earlier clause is the plate on which the latest instruction's
cubes stand; "the last cube you moved" is the latest move's cube. Where the history gives
no one place, or no one cube, the instruction is refused.

Written with the rules for "on top of it" (probed first) and before the rule for "the last
cube you moved" (branch reach)."""

from __future__ import annotations

from typing import Any

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

# after "move one red and one blue cube from the center to storage" (job a), then
# "move the green cube from the right zone to the red plane" (job b)
HISTORY = [
    {"cube": "red-1", "color": "red", "from": "center", "to": "storage area", "job": "a"},
    {"cube": "blue-1", "color": "blue", "from": "center", "to": "storage area", "job": "a"},
    {"cube": "green-2", "color": "green", "from": "right", "to": "red plane", "job": "b"},
]
SCENE = {
    "cubes": {
        "storage area": ["red", "blue"],
        "center": ["red", "green"],
        "red plane": ["green"],
        "right": ["blue"],
    }
}
# job a only: red-1 and blue-1 stacked on the storage area
AFTER_A = {
    "cubes": {
        "storage area": ["red", "blue"],
        "center": ["red", "green"],
        "right": ["green", "blue"],
    }
}
# job a put its two cubes in two places
SPLIT_HISTORY = [
    {"cube": "red-1", "color": "red", "from": "center", "to": "storage area", "job": "a"},
    {"cube": "blue-1", "color": "blue", "from": "center", "to": "left", "job": "a"},
]
SPLIT = {
    "cubes": {
        "storage area": ["red"],
        "left": ["blue"],
        "center": ["red", "green"],
        "right": ["green", "blue"],
    }
}


def moves(text: str, scene: dict[str, Any], history: list[dict[str, Any]]):
    start = WorldState.from_scene(scene_from_dict(scene))
    result = RulesPlanner().plan(text, start.to_dict(), history)
    if result.refused:
        return result.plan["warning"]
    return [(m["cube"], m["to"]) for m in result.validation["predicted_moves"]]


@pytest.mark.parametrize(
    ("text", "scene", "history", "want"),
    [
        (
            "Put the blue cube from the right on top of it.",
            SCENE,
            HISTORY,
            [("blue-2", "red plane")],
        ),
        ("Put the blue cube from the right on it.", SCENE, HISTORY, [("blue-2", "red plane")]),
        (
            "Put the green cube from the right on top of them.",
            AFTER_A,
            HISTORY[:2],
            [("green-2", "storage area")],
        ),
        (
            "Put the green cube from the right on top of it.",
            AFTER_A,
            HISTORY[:2],
            [("green-2", "storage area")],
        ),
    ],
)
def test_on_top_of_it_after_an_earlier_instruction(text, scene, history, want):
    assert moves(text, scene, history) == want


@pytest.mark.parametrize(
    ("text", "scene", "history"),
    [
        # the latest instruction's cubes stand in two places
        ("Put the green cube from the right on top of them.", SPLIT, SPLIT_HISTORY),
        ("Put the green cube from the right on top of it.", SPLIT, SPLIT_HISTORY),
        # no earlier instruction
        ("Put the green cube from the right on top of it.", AFTER_A, []),
        # the history no longer describes the scene
        ("Put the blue cube from the right on top of it.", AFTER_A, HISTORY),
    ],
)
def test_on_top_of_it_with_no_one_place_is_refused(text, scene, history):
    got = moves(text, scene, history)
    assert isinstance(got, str), got


def test_an_earlier_clause_still_wins():
    got = moves(
        "Put the red cube from the center on the blue plate, then put the blue cube from the "
        "right on top of it.",
        SCENE,
        HISTORY,
    )
    assert got == [("red-2", "blue plane"), ("blue-2", "blue plane")]


@pytest.mark.parametrize(
    ("text", "want"),
    [
        ("Move the last cube you moved to the blue plate.", [("green-2", "blue plane")]),
        ("Put the latest cube you moved on the storage area.", [("green-2", "storage area")]),
    ],
)
def test_the_last_cube_you_moved_is_the_latest_move(text, want):
    assert moves(text, SCENE, HISTORY) == want


def test_the_first_cube_you_moved_is_not_guessed():
    # the first of the latest instruction, or of the whole history: refused
    got = moves("Move the first cube you moved to the blue plate.", SCENE, HISTORY)
    assert isinstance(got, str), got


# written with the rule: after a clause of the same instruction, "the cube you just moved"
# may be that clause's cube or the latest move before the instruction (main took the latter)


@pytest.mark.parametrize(
    "text",
    [
        "Move the red cube from the center to the blue plate, then move the cube you just "
        "moved to the green plate.",
        "Move the red cube from the center to the blue plate, then move the last cube you "
        "moved to the green plate.",
    ],
)
def test_the_cube_just_moved_after_a_clause_is_not_guessed(text):
    got = moves(text, SCENE, HISTORY)
    assert isinstance(got, str) and "earlier clause" in got, got


def test_the_cube_just_moved_alone_is_the_latest_move():
    assert moves("Move the cube you just moved to the blue plate.", SCENE, HISTORY) == [
        ("green-2", "blue plane")
    ]


# --- fifth round (branch reach2), written before the rule: "the first cube you moved" where
# --- the history holds one instruction (its first move); with several, it is refused ---------


@pytest.mark.parametrize(
    ("text", "want"),
    [
        ("Move the first cube you moved to the blue plate.", [("red-1", "blue plane")]),
        ("Put the one you moved first on the green plate.", [("red-1", "green plane")]),
        ("Put the cube you moved first on the green plate.", [("red-1", "green plane")]),
    ],
)
def test_the_first_cube_you_moved_in_a_history_of_one_instruction(text, want):
    assert moves(text, SPLIT, SPLIT_HISTORY) == want


@pytest.mark.parametrize(
    "text",
    [
        "Put the one you moved first on the green plate.",
        "Move the cube you moved first to the blue plate.",
    ],
)
def test_the_one_moved_first_over_several_instructions_is_refused(text):
    # the first of the latest instruction (green-2) or of the whole history (red-1)?
    got = moves(text, SCENE, HISTORY)
    assert isinstance(got, str), got


def test_the_first_cube_you_moved_after_a_clause_is_refused():
    # that clause's cube, or the history's first move?
    got = moves(
        "Move the green cube from the right to the storage area, then move the first cube "
        "you moved to the blue plate.",
        SPLIT,
        SPLIT_HISTORY,
    )
    assert isinstance(got, str), got


def test_the_first_cube_you_moved_with_no_history_is_refused():
    got = moves("Move the first cube you moved to the blue plate.", SPLIT, [])
    assert isinstance(got, str), got
