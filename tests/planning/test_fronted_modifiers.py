"""Modifiers before the clause they constrain (issue 21): "starting with X," "X first,"
"X last:", "with X first," and "with X at the bottom," written before a move or a sort are read as the same words
after it. They attach to the one clause that follows; one that cannot attach is refused,
and none of them ever moves a cube of its own."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, scene_from_dict

# default scene: center [red-1, red-2, green-1, blue-1], right [green-2, blue-2]
PLATES = scene_from_dict(
    {
        "seed": 1,
        "cubes": {
            "red plane": ["blue", "green"],
            "blue plane": ["red"],
            "center": ["red", "green", "blue"],
        },
    }
)


def _plan(text: str, scene: SceneSpec = DEFAULT_SCENE):
    return RulesPlanner(scene).plan(text)


def _moves(text: str, scene: SceneSpec = DEFAULT_SCENE) -> list[tuple[str, str, str]]:
    result = _plan(text, scene)
    assert not result.refused, result.plan["warning"]
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


@pytest.mark.parametrize(
    ("fronted", "after", "scene"),
    [
        (
            "Starting with the blue ones, sort the cubes.",
            "Sort the cubes, starting with the blue ones.",
            DEFAULT_SCENE,
        ),
        (
            "Beginning with the one in the center, move the blue cubes to the storage area.",
            "Move the blue cubes to the storage area, beginning with the one in the center.",
            DEFAULT_SCENE,
        ),
        (
            "The blue ones first, sort the cubes.",
            "Sort the cubes, the blue ones first.",
            DEFAULT_SCENE,
        ),
        ("Greens last: sort every cube.", "Sort every cube, greens last.", DEFAULT_SCENE),
        (
            "With the red ones first, sort all the cubes.",
            "Sort all the cubes with the red ones first.",
            DEFAULT_SCENE,
        ),
        (
            "Blue first, put all cubes into storage.",
            "Put all cubes into storage, blue first.",
            DEFAULT_SCENE,
        ),
        (
            "Starting with the red ones, sort the cubes.",
            "Sort the cubes, starting with the red ones.",
            PLATES,
        ),
        (
            "Only move the red cubes to storage.",
            "Move the red cubes to storage and nothing else.",
            DEFAULT_SCENE,
        ),
        (
            "Instead, put the green cubes on the blue plate.",
            "Put the green cubes on the blue plate instead.",
            DEFAULT_SCENE,
        ),
        (
            "With a blue cube at the bottom, put the red cubes on the storage area.",
            "Put the red cubes on the storage area with a blue cube at the bottom.",
            DEFAULT_SCENE,
        ),
        (
            "With the greens on top, stack the reds on the red plate.",
            "Stack the reds on the red plate with the greens on top.",
            DEFAULT_SCENE,
        ),
        (
            "Move the blue cube from the right zone to storage. Then, starting with the red "
            "ones, sort the rest.",
            "Move the blue cube from the right zone to storage. Then sort the rest, starting "
            "with the red ones.",
            DEFAULT_SCENE,
        ),
    ],
)
def test_a_modifier_before_its_clause_reads_as_after_it(fronted, after, scene):
    want = _plan(after, scene)
    got = _plan(fronted, scene)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: refused at the fronted words
    assert got.plan == want.plan


def test_a_fronted_starting_with_orders_the_move_and_adds_none():
    moves = _moves("Beginning with the one on the right, take the blue cubes to the red plate.")
    assert moves[0] == ("blue-2", "right", "red plane")
    assert sorted(m[0] for m in moves) == ["blue-1", "blue-2"]  # no cube of its own


def test_a_fronted_part_orders_the_colours_of_the_move():
    moves = _moves("The red ones last, put every cube from the center on the storage area.")
    assert [m[0].split("-")[0] for m in moves][-2:] == ["red", "red"]
    assert len(moves) == 4


@pytest.mark.parametrize(
    "text",
    [
        # it names no cube of the clause it opens
        "Starting with the green ones, move the blue cubes to the storage area.",
        # a stack's order is its colours: nothing to attach to
        "The blue ones first, build a stack of red, green and blue on the red plate.",
        # "the blue ones" share no verb: the clause after names other cubes
        "First the blue ones, then sort the red cubes.",
        # a note moves nothing to order
        "Starting with the blue ones, stop.",
    ],
)
def test_a_fronted_modifier_that_cannot_attach_is_refused(text):
    assert _plan(text).refused
