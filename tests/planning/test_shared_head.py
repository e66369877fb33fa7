"""A head noun shared across a list of colours (issue 21, fifth round, branch reach2).

"Put the red, then the blue cubes in storage": the bare colours of a list whose last member
carries a plural noun share that noun ("the red [cubes], then the blue cubes"), so every cube
of each colour moves, as for "the red and blue cubes" (main moved one red cube and every blue
cube: a wrong plan). The same noun carries forward: "move the red cubes to storage, then the
blue to the blue plate" is every blue cube. A list whose last member is counted ("then two
blue cubes") says nothing about how many of the first colour are meant, and "the red or the
blue cubes" is a choice the planner does not make: both are refused.

Also ", the blue ones on top" (with a comma, with or without "with") after a move onto one
plate of cubes that include the blue ones: it orders that move (the blue ones last), as
"with the blue ones on top" does; after a move of other cubes it is one more item.

Written before the rules for them."""

from __future__ import annotations

from typing import Any

import planning_support as support
import pytest
from planning_support import plan_on, predicted_end

from langrobot.world.locations import Plate
from langrobot.world.state import WorldState

SCENES: dict[str, dict[str, Any]] = {
    # one cube on each colour plate, none of its own colour, none covered; storage empty
    "occupied": {
        "seed": 12,
        "cubes": {
            "red plane": ["green"],
            "green plane": ["blue"],
            "blue plane": ["red"],
            "right": ["red", "green"],
            "left": ["blue"],
        },
    },
    # three of one colour, one of another, none of the third
    "uneven": {
        "seed": 31,
        "cubes": {
            "center": ["red", "red"],
            "left": ["red"],
            "right": ["blue"],
        },
    },
    # one cube of each colour
    "single": {"seed": 32, "cubes": {"bottom": ["red", "green"], "center": ["blue"]}},
}


def state_of(scene: str) -> WorldState:
    return support.state_of(scene, SCENES)


def plan(text: str, scene: str):
    return plan_on(text, scene, SCENES)


def planned(text: str, scene: str) -> tuple[dict[str, Any], WorldState, list[str], WorldState]:
    """The program, the start, the colours of the cubes moved (in order) and the end."""
    start, result = plan(text, scene)
    end = predicted_end(result, start)
    moved = [m["cube"] for m in result.validation["predicted_moves"]]
    for cube in start.cubes:
        if start.location_of(cube) != end.location_of(cube):
            assert cube in moved, cube
    return result.program, start, [c.split("-")[0] for c in moved], end


def every_cube_of(start: WorldState, end: WorldState, colours: set[str], place: Plate) -> None:
    for cube in start.cubes:
        if cube.split("-")[0] in colours:
            assert end.location_of(cube) == place, cube


# --- the head noun of the list's last member, shared by the bare colours before it ---------

SHARED_LATER = [
    ("Put the red, then the blue cubes in storage.", "default", ["red", "blue"]),
    ("Put the red, then the blue cubes in storage.", "occupied", ["red", "blue"]),
    ("Put the red and then the green cubes in storage.", "default", ["red", "green"]),
    ("Put the red, and then the blue cubes on the storage area.", "uneven", ["red", "blue"]),
    (
        "Move the red, the green and the blue cubes to the storage area.",
        "occupied",
        ["red", "green", "blue"],
    ),
    (
        "Put the red, then the green, then the blue cubes in storage.",
        "default",
        ["red", "green", "blue"],
    ),
    ("Move the red and the blue ones to the storage area.", "default", ["red", "blue"]),
    ("Put red, then blue blocks in the storage area.", "uneven", ["red", "blue"]),
    ("Put the green and the red cubes on the storage area.", "occupied", ["green", "red"]),
]


@pytest.mark.parametrize(("text", "scene", "colours"), SHARED_LATER)
def test_bare_colours_share_the_head_noun_of_the_last_member(text, scene, colours):
    program, start, moved, end = planned(text, scene)
    every_cube_of(start, end, set(colours), Plate.STORAGE)
    wanted = [c for c in start.cubes if c.split("-")[0] in colours]
    assert len(moved) == len(wanted), moved


@pytest.mark.parametrize(
    "text",
    [
        "Put the red, then the blue cubes in storage.",
        "Put the red and then the blue cubes in storage.",
        "Put the red, then the blue ones in storage.",
    ],
)
def test_then_keeps_every_cube_of_the_first_colour_first(text):
    _, _, moved, _ = planned(text, "default")
    assert moved == ["red", "red", "blue", "blue"], moved


def test_shared_head_onto_a_colour_plate():
    _, start, moved, end = planned(
        "Put the red, then the blue cubes on the green plate.", "default"
    )
    every_cube_of(start, end, {"red", "blue"}, Plate.GREEN)
    assert moved[:2] == ["red", "red"], moved


# --- the head noun carried forward to a bare colour after it -------------------------------

SHARED_EARLIER = [
    (
        "Move the red cubes to storage, then the blue to the storage area.",
        "default",
        {"red", "blue"},
    ),
    ("Put the red cubes and the blue on the storage area.", "default", {"red", "blue"}),
    ("Move the blue cubes to the storage area, then the red.", "uneven", {"red", "blue"}),
    ("Put the green cubes in storage and then the red.", "occupied", {"green", "red"}),
]


@pytest.mark.parametrize(("text", "scene", "colours"), SHARED_EARLIER)
def test_a_bare_colour_after_a_plural_phrase_is_every_cube_of_it(text, scene, colours):
    _, start, moved, end = planned(text, scene)
    every_cube_of(start, end, colours, Plate.STORAGE)


def test_forward_head_to_another_plate():
    _, start, _, end = planned(
        "Move the red cubes to storage, then the blue to the blue plate.", "default"
    )
    every_cube_of(start, end, {"red"}, Plate.STORAGE)
    every_cube_of(start, end, {"blue"}, Plate.BLUE)


# --- one cube stays one cube ------------------------------------------------------------------


def test_a_singular_member_is_not_widened():
    # "the red one": one red cube, and only one (the uneven scene has three)
    _, start, moved, end = planned("Put the red one, then the blue cubes in storage.", "single")
    assert sorted(moved) == ["blue", "red"], moved
    _, result = plan("Put one red cube, then the blue cubes in storage.", "uneven")
    assert not result.refused, result.plan.get("warning")
    colours = [m["cube"].split("-")[0] for m in result.validation["predicted_moves"]]
    assert colours == ["red", "blue"], colours


def test_a_singular_shared_noun_is_one_cube_of_each():
    _, _, moved, _ = planned("Put the red, then the blue cube in storage.", "single")
    assert moved == ["red", "blue"], moved
    # "the red cube" of three is not one cube the text singles out
    _, result = plan("Put the red, then the blue cube in storage.", "uneven")
    assert result.refused, result.program


# --- unclear: refused, never guessed --------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        # a choice between two sets of cubes
        "Put the red or the blue cubes in storage.",
        # "the red" of how many? the last member is counted
        "Put the red, then two blue cubes in storage.",
        "Put the red and then one blue cube in storage.",
    ],
)
def test_unclear_lists_are_refused(text):
    _, result = plan(text, "default")
    assert result.refused, result.program


# --- ", the blue ones on top" after a move onto one plate ------------------------------------


@pytest.mark.parametrize(
    ("text", "scene", "last"),
    [
        ("Put all the cubes in storage, the blue ones on top.", "default", "blue"),
        ("Move every cube to the storage area, reds on top.", "default", "red"),
        ("Put all the cubes in storage, with the blue ones on top.", "default", "blue"),
        ("Put every cube on the storage area, the green ones on top.", "occupied", "green"),
    ],
)
def test_comma_on_top_orders_the_move(text, scene, last):
    _, start, moved, end = planned(text, scene)
    n = moved.count(last)
    assert n >= 1 and moved[-n:] == [last] * n, moved
    assert all(end.location_of(c) == Plate.STORAGE for c in start.cubes)


def test_comma_with_at_the_bottom_orders_the_move():
    _, _, moved, _ = planned(
        "Put all the cubes in storage, with the green ones at the bottom.", "default"
    )
    assert moved[:2] == ["green", "green"], moved


def test_on_top_of_other_cubes_stays_an_item():
    # the blue ones are not among the cubes moved: they are one more item, put on top
    _, start, moved, end = planned(
        "Put the red cubes on the storage area, the blue ones on top.", "default"
    )
    assert moved == ["red", "red", "blue", "blue"], moved
    every_cube_of(start, end, {"red", "blue"}, Plate.STORAGE)


@pytest.mark.parametrize(
    "text",
    [
        # a zone has no top: its cubes stand side by side
        "Put all the cubes in the left zone, the blue ones on top.",
        # after a sort no plate holds two colours
        "Sort the cubes, the blue ones on top.",
    ],
)
def test_on_top_that_cannot_order_a_stack_is_refused(text):
    _, result = plan(text, "default")
    assert result.refused, result.program


# written with the fix: the shared noun was first read after no colour at all, so "move then
# green block ..." had an empty first item, and a typo of "the" ("theg") was asked about
# (the/then) where main read it (the typo benchmark showed 20 more questions)


def test_a_shared_noun_needs_the_colour_it_goes_with():
    _, result = plan("Move then green block from the right zone to the red plate.", "default")
    assert result.refused, result.program
    _, typed = plan("Move theg green block from the right zone to the red plate.", "default")
    _, clean = plan("Move the green block from the right zone to the red plate.", "default")
    assert not typed.refused, typed.plan.get("warning")
    assert typed.program["steps"] == clean.program["steps"]


# written with the rule's last change: a colour without "the" after a plural phrase is a
# colour used as a noun (one cube, main's reading: "then blue on top"); "the blue" shares the
# plural noun


def test_a_colour_without_the_after_a_plural_phrase_stays_one_cube():
    _, _, moved, _ = planned("Put the red cubes on the storage area, then blue on top.", "default")
    assert moved == ["red", "red", "blue"], moved
    _, _, moved, _ = planned("Put the red cubes in storage and the blue on top.", "default")
    assert moved == ["red", "red", "blue", "blue"], moved
