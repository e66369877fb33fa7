"""Goals stated in ordinary English (issue 21, family 1): a sentence that says how the cell
should end up ("the storage area should be empty", "I want every cube to end up on the
plate of its colour", "nothing should be left in the right zone") is compiled to the goal
statements of docs/goals.md and planned by the goal solver. Each plan is checked through
the validator's prediction against what the sentence asks, on several scenes; sentences
with no one reading, or with words no rule accounts for, are refused or asked about.

Also a modifier in one more position (family 3): ", starting with <colour>" after a sort.

Written before the rules for them (branch reach)."""

from __future__ import annotations

from typing import Any

import planning_support as support
import pytest
from planning_support import BURIED, OCCUPIED, TALL, plan_on, predicted_end

from langrobot.planning.rules import RulesPlanner
from langrobot.plans.validator import validate_plan
from langrobot.world.locations import Color, Location, Plate, Zone, plate_for
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

SCENES: dict[str, dict[str, Any]] = {"buried": BURIED, "occupied": OCCUPIED, "tall": TALL}


def state_of(scene: str) -> WorldState:
    return support.state_of(scene, SCENES)


def plan(text: str, scene: str):
    return plan_on(text, scene, SCENES)


def planned(text: str, scene: str) -> tuple[dict[str, Any], WorldState, WorldState]:
    """The program, the start and the validator's predicted end state."""
    start, result = plan(text, scene)
    return result.program, start, predicted_end(result, start)


def unchanged_elsewhere(start: WorldState, end: WorldState, places: set[Location]) -> None:
    """No plate outside ``places`` changed, and no cube that started outside them moved
    onto another plate."""
    for p in Plate:
        if p not in places:
            assert end.stack(p) == start.stack(p), p


# --- a place should end empty ------------------------------------------------------------

EMPTY = [
    ("The storage area should be empty.", "buried", {Plate.STORAGE}),
    ("I want the red plane to be empty.", "buried", {Plate.RED}),
    ("Make sure the green plate is empty.", "occupied", {Plate.GREEN}),
    ("The storage area should end up empty.", "tall", {Plate.STORAGE}),
    ("Nothing should be left on the storage area.", "tall", {Plate.STORAGE}),
    ("Nothing should be left in the right zone.", "occupied", {Zone.RIGHT}),
    ("There should be nothing on the red plane.", "buried", {Plate.RED}),
    ("Leave nothing on the green plate.", "tall", {Plate.GREEN}),
    ("I want the red and green plates to be empty.", "occupied", {Plate.RED, Plate.GREEN}),
    ("All plates should be empty.", "occupied", set(Plate)),
    ("Make sure that nothing is left on the blue plate.", "occupied", {Plate.BLUE}),
]


@pytest.mark.parametrize(("text", "scene", "places"), EMPTY)
def test_a_place_that_should_be_empty_is_cleared(text, scene, places):
    program, start, end = planned(text, scene)
    assert [s["op"] for s in program["steps"]] == ["goal"]
    for loc in places:
        assert end.stack(loc) == [], loc
    unchanged_elsewhere(start, end, places)


def test_empty_goal_reads_the_same_as_clear():
    for text in ("The storage area should be empty.", "Nothing should be left in storage."):
        _, result = plan(text, "buried")
        _, clear = plan("Clear the storage area.", "buried")
        assert not result.refused, result.plan.get("warning")
        assert result.plan == clear.plan


# --- every cube on its own plate ---------------------------------------------------------

SORTED = [
    ("Every cube should end up on the plate of its colour.", "default"),
    ("Every cube should end up on the plate of its colour.", "occupied"),
    ("Each cube should be on its matching plate.", "buried"),
    ("I want every cube to end up on the plate of its own colour.", "tall"),
    ("Make sure every cube is on its matching plate.", "occupied"),
    ("All the cubes should end up on their matching plates.", "default"),
]


@pytest.mark.parametrize(("text", "scene"), SORTED)
def test_every_cube_on_its_plate_is_the_sorted_goal(text, scene):
    program, start, end = planned(text, scene)
    assert program["steps"] == [
        {"op": "goal", "conditions": [{"kind": "sorted"}], "others": "keep"}
    ]
    for cube in start.cubes:
        assert end.location_of(cube) == plate_for(Color(cube.split("-")[0])), cube


def test_the_sorted_words_after_a_sort_still_restate_it():
    program, _, _ = planned(
        "Sort the cubes so that every cube ends up on its matching plate.", "default"
    )
    assert program["steps"] == [{"op": "sort"}]


# --- a place should hold only some colours -----------------------------------------------

ONLY = [
    ("I want the storage area to hold only red cubes.", "buried", Plate.STORAGE, {"red"}),
    ("I want the green plate to contain only green cubes.", "occupied", Plate.GREEN, {"green"}),
    (
        "I need the storage area to hold only blue and red cubes.",
        "tall",
        Plate.STORAGE,
        {"blue", "red"},
    ),
]


@pytest.mark.parametrize(("text", "scene", "place", "colours"), ONLY)
def test_a_wish_that_a_place_hold_only_some_colours(text, scene, place, colours):
    program, start, end = planned(text, scene)
    assert program["steps"][0]["conditions"][0]["kind"] == "only"
    assert {end.color_of(c).value for c in end.stack(place)} <= colours
    unchanged_elsewhere(start, end, {place})


# --- a stack stated bottom to top ----------------------------------------------------------

STACKS = [
    (
        "The green plane should hold red, green and blue from the bottom up.",
        "default",
        Plate.GREEN,
        ["red", "green", "blue"],
    ),
    (
        "I want the storage area to hold blue, then red, from the bottom up.",
        "occupied",
        Plate.STORAGE,
        ["blue", "red"],
    ),
    (
        "In the end the red plane should hold green, red, from bottom to top.",
        "buried",
        Plate.RED,
        ["green", "red"],
    ),
]


@pytest.mark.parametrize(("text", "scene", "plate", "colours"), STACKS)
def test_a_stack_stated_bottom_up_is_the_stack_goal(text, scene, plate, colours):
    program, start, end = planned(text, scene)
    assert program["steps"][0]["conditions"] == [
        {"kind": "stack", "at": plate.value, "cubes": colours}
    ]
    assert [end.color_of(c).value for c in end.stack(plate)] == colours


# --- refused, or asked about ---------------------------------------------------------------

REFUSED = [
    # nothing says which order the stack has
    ("The green plane should hold red, green and blue.", "default"),
    # a cube is not a place that can be empty
    ("The blue cube should be empty.", "default"),
    # an exception no rule accounts for is never dropped
    ("Every cube should end up on the plate of its colour except one red cube.", "default"),
    # already empty: nothing to do
    ("The storage area should be empty.", "default"),
    # "each plate holds only its own colour" is no one end state: the plates holding nothing
    # foreign, or every cube on its plate; the planner asks, it never guesses
    ("I want each plate to hold only cubes of its own colour.", "default"),
    # more cubes than one plate holds
    ("All the cubes should end up on the red plate and the red plate should be empty.", "default"),
]


@pytest.mark.parametrize(("text", "scene"), REFUSED)
def test_statements_with_no_one_reading_are_refused(text, scene):
    _, result = plan(text, scene)
    assert result.refused, result.program


# --- ", starting with <colour>" after a sort -------------------------------------------------

STARTING = [
    ("Sort the cubes, starting with blue.", "Sort the cubes, starting with the blue ones."),
    (
        "Sort all the cubes, starting with green.",
        "Sort all the cubes, starting with the green ones.",
    ),
]


@pytest.mark.parametrize(("text", "same"), STARTING)
def test_starting_with_a_colour_after_a_sort(text, same):
    _, got = plan(text, "occupied")
    _, want = plan(same, "occupied")
    assert not got.refused, got.plan.get("warning")
    assert got.plan == want.plan


# --- second batch (written before their rules, except "the one ... first", which was
# --- probed first): more modifier positions and relations of set B's families ----------------

SPARSE = {"seed": 22, "cubes": {"bottom": ["red", "green"], "center": ["blue"]}}


def test_starting_with_a_colour_before_a_sort():
    _, got = plan("Starting with blue, sort the cubes.", "default")
    _, want = plan("Sort the cubes, starting with the blue ones.", "default")
    assert not got.refused, got.plan.get("warning")
    assert got.plan == want.plan


def test_starting_with_a_colour_after_a_move_orders_it():
    _, got = plan("Put all the cubes in storage, starting with green.", "default")
    assert not got.refused, got.plan.get("warning")
    moved = [m["cube"] for m in got.validation["predicted_moves"]]
    assert [c.split("-")[0] for c in moved[:2]] == ["green", "green"]
    assert len(moved) == 6


@pytest.mark.parametrize(
    ("text", "same"),
    [
        (
            "Move the blue cubes to the storage area, the one in the right zone first.",
            "Move the blue cubes to the storage area, starting with the one in the right zone.",
        ),
        (
            "Move the green cubes onto the blue plate, the one on the right first.",
            "Move the green cubes onto the blue plate, starting with the one on the right.",
        ),
    ],
)
def test_the_one_from_a_place_first_is_starting_with_it(text, same):
    _, got = plan(text, "default")
    _, want = plan(same, "default")
    assert not got.refused, got.plan.get("warning")
    assert got.plan == want.plan


def test_the_one_first_that_the_clause_does_not_move_is_refused():
    # the left zone holds no blue cube: the order names no cube of the move
    _, got = plan(
        "Move the blue cubes to the storage area, the one in the left zone first.", "default"
    )
    assert got.refused


@pytest.mark.parametrize(
    "text",
    [
        "Move the red cube to the top zone and leave the others alone.",
        "Move the red cube to the top zone, leave the others where they are.",
    ],
)
def test_leave_the_others_alone_moves_nothing_else(text):
    start = WorldState.from_scene(scene_from_dict(SPARSE))
    result = RulesPlanner().plan(text, start.to_dict())
    assert not result.refused, result.plan.get("warning")
    moves = result.validation["predicted_moves"]
    assert [(m["cube"], m["to"]) for m in moves] == [("red-1", "top")]


@pytest.mark.parametrize(
    ("text", "scene"),
    [
        ("Sort every cube onto the plate matching its colour.", "occupied"),
        # a move of every cube does not dig out buried cubes ("put each cube on its matching
        # plate" is refused on the occupied scene too), so this one on the default scene
        ("Put each cube on the plate matching its colour.", "default"),
    ],
)
def test_the_plate_matching_its_colour_is_its_own_plate(text, scene):
    program, start, end = planned(text, scene)
    for cube in start.cubes:
        assert end.location_of(cube) == plate_for(Color(cube.split("-")[0])), cube


# --- third batch, written before its rules: "X at the bottom / on top" after a move onto one
# --- plate orders that move (the bottom cubes go first, the top ones last) -------------------


def _colours_moved(text: str, scene: str) -> list[str]:
    _, result = plan(text, scene)
    assert not result.refused, result.plan.get("warning")
    return [m["cube"].split("-")[0] for m in result.validation["predicted_moves"]]


@pytest.mark.parametrize(
    ("text", "scene", "first"),
    [
        ("Put all the cubes in storage, the green ones at the bottom.", "default", "green"),
        ("Put all the cubes in storage with the green ones at the bottom.", "default", "green"),
        ("Move every cube to the storage area, greens at the bottom.", "default", "green"),
        ("Stack all the cubes on the storage area with the reds at the bottom.", "default", "red"),
    ],
)
def test_the_ones_at_the_bottom_go_first(text, scene, first):
    colours = _colours_moved(text, scene)
    n = colours.count(first)
    assert n >= 1 and colours[:n] == [first] * n, colours


@pytest.mark.parametrize(
    ("text", "scene", "last"),
    [
        # (", the blue ones on top" with a comma is read as one more item, "on top" of the
        # storage stack, and refused: not yet)
        ("Put all the cubes in storage with the blue ones on top.", "default", "blue"),
        ("Move every cube to the storage area with the reds on top.", "default", "red"),
    ],
)
def test_the_ones_on_top_go_last(text, scene, last):
    colours = _colours_moved(text, scene)
    n = colours.count(last)
    assert n >= 1 and colours[-n:] == [last] * n, colours


@pytest.mark.parametrize(
    "text",
    [
        # a zone has no bottom: its cubes stand side by side
        "Put all the cubes in the left zone, the green ones at the bottom.",
        # every cube on its own plate: no plate holds two colours
        "Sort the cubes, the green ones at the bottom.",
        # the move has no green cube
        "Put the red cubes in storage, the green ones at the bottom.",
    ],
)
def test_at_the_bottom_that_cannot_order_a_stack_is_refused(text):
    _, result = plan(text, "default")
    assert result.refused, result.program


# --- a wrong plan found on the way (main moved one red cube): "the red and blue cubes" is
# --- every red and every blue cube, not "the red (cube)" and "blue cubes" ---------------------


@pytest.mark.parametrize(
    ("text", "colours"),
    [
        ("Put the red and blue cubes on the storage area.", {"red", "blue"}),
        ("Move the red and green cubes to the storage area.", {"red", "green"}),
        ("Put the red, green and blue cubes on the storage area.", {"red", "green", "blue"}),
    ],
)
def test_a_colour_list_before_a_plural_noun_is_every_cube_of_those_colours(text, colours):
    program, start, end = planned(text, "default")
    for cube in start.cubes:
        if cube.split("-")[0] in colours:
            assert end.location_of(cube) == Plate.STORAGE, cube


# --- fourth batch, written before its rules: where cubes of a colour should end up ------------
# (one blue cube on the sparse scene; two of each colour on the default scene)

SPARSE_THREE = {"seed": 24, "cubes": {"bottom": ["red", "green"], "center": ["blue"]}}
ONE_OF_EACH = {"seed": 25, "cubes": {"green plane": ["red", "blue"], "center": ["green"]}}


@pytest.mark.parametrize(
    ("text", "scene", "colour", "plate"),
    [
        ("Make sure the red cube is on the blue plate.", SPARSE_THREE, "red", Plate.BLUE),
        ("The blue cube should be on the storage area.", SPARSE_THREE, "blue", Plate.STORAGE),
        ("I want the red cube to end up on the storage area.", ONE_OF_EACH, "red", Plate.STORAGE),
        ("In the end the green cube should be on the red plate.", ONE_OF_EACH, "green", Plate.RED),
    ],
)
def test_the_one_cube_of_a_colour_should_end_on_a_plate(text, scene, colour, plate):
    start = WorldState.from_scene(scene_from_dict(scene))
    result = RulesPlanner().plan(text, start.to_dict())
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok and verdict.predicted is not None
    cube = next(c for c in start.cubes if c.startswith(colour))
    assert verdict.predicted.location_of(cube) == plate
    assert result.program["steps"][0]["op"] == "goal"


def test_the_red_cubes_should_all_end_on_the_plate():
    program, start, end = planned("Make sure the red cubes are on the storage area.", "default")
    for cube in start.cubes:
        if cube.startswith("red"):
            assert end.location_of(cube) == Plate.STORAGE, cube
    assert program["steps"][0]["op"] == "goal"


def test_the_red_cube_of_two_is_not_guessed():
    # the default scene has two red cubes: "the red cube" singles out none
    _, result = plan("Make sure the red cube is on the blue plate.", "default")
    assert result.refused


# statements in a row describe one end state (written with the rule, after the fourth batch
# showed two such statements planned as stages)


def test_statements_in_a_row_are_one_goal_step():
    program, start, end = planned(
        "The storage area should be empty and the green cubes should be on the green plate.",
        "buried",
    )
    assert [s["op"] for s in program["steps"]] == ["goal"]
    assert end.stack(Plate.STORAGE) == []
    # every green cube there (the words allow other cubes on the green plate too)
    greens = [c for c in start.cubes if c.startswith("green")]
    assert all(end.location_of(c) == Plate.GREEN for c in greens), greens


def test_contradicting_statements_are_refused_not_staged():
    _, result = plan(
        "The green cubes should be on the storage area and the storage area should be empty.",
        "default",
    )
    assert result.refused, result.program


# "each plate should hold only cubes of its own colour" has two end states; the planner asks
# (written with the readings group)


@pytest.mark.parametrize(
    "text",
    [
        "I want each plate to hold only cubes of its own colour.",
        "Each plate should hold only cubes of its own colour.",
        "Make sure that every plate holds only cubes of its own colour.",
    ],
)
def test_each_plate_only_its_own_colour_is_asked_about(text):
    _, result = plan(text, "default")
    assert result.refused
    question = result.planning["question"]
    assert question["kind"] == "which_reading"
    kinds = [c["program"]["steps"][0]["conditions"][0]["kind"] for c in question["choices"]]
    assert kinds == ["only", "sorted"]


def test_each_plate_only_its_own_colour_after_a_sort_restates_it():
    program, _, _ = planned(
        "Sort the cubes so that every plate holds only cubes of its own colour.", "default"
    )
    assert program["steps"] == [{"op": "sort"}]


# --- fifth batch (branch reach2), written before its rules: "the end result should be (that)
# --- ...", "in the end, P should ..." ---------------------------------------------------------

END_RESULT = [
    ("The end result should be that the storage area is empty.", "buried", Plate.STORAGE),
    ("The final result should be: the red plane is empty.", "buried", Plate.RED),
    ("The end result is that nothing is left on the storage area.", "tall", Plate.STORAGE),
    ("The result should be: the green plate is empty.", "occupied", Plate.GREEN),
]


@pytest.mark.parametrize(("text", "scene", "place"), END_RESULT)
def test_the_end_result_should_be_an_empty_place(text, scene, place):
    program, start, end = planned(text, scene)
    assert [s["op"] for s in program["steps"]] == ["goal"]
    assert end.stack(place) == []
    unchanged_elsewhere(start, end, {place})


def test_the_end_result_should_be_every_cube_on_its_plate():
    program, start, end = planned(
        "The end result should be that every cube is on its matching plate.", "occupied"
    )
    assert program["steps"] == [
        {"op": "goal", "conditions": [{"kind": "sorted"}], "others": "keep"}
    ]
    for cube in start.cubes:
        assert end.location_of(cube) == plate_for(Color(cube.split("-")[0])), cube


def test_the_end_result_should_be_the_cubes_of_a_colour_on_a_plate():
    program, start, end = planned(
        "The end result should be that the red cubes are on the storage area.", "default"
    )
    assert program["steps"][0]["op"] == "goal"
    for cube in start.cubes:
        if cube.startswith("red"):
            assert end.location_of(cube) == Plate.STORAGE, cube


@pytest.mark.parametrize(
    ("text", "scene"),
    [
        ("In the end, the red plane should hold only red cubes.", "occupied"),
        ("At the end, the green plate should hold only green cubes.", "occupied"),
    ],
)
def test_in_the_end_a_plate_should_hold_only_its_colour(text, scene):
    program, start, end = planned(text, scene)
    assert program["steps"][0]["op"] == "goal"
    plate = Plate.RED if "red plane" in text else Plate.GREEN
    colour = "red" if plate == Plate.RED else "green"
    assert all(c.startswith(colour) for c in end.stack(plate)), end.stack(plate)


def test_in_the_end_nothing_left_in_a_zone():
    program, start, end = planned(
        "At the end, nothing should be left in the right zone.", "occupied"
    )
    assert end.stack(Zone.RIGHT) == []


@pytest.mark.parametrize(
    "text",
    [
        # no end state is said
        "The end result should be the storage area.",
        "The end result should be that the storage area is red.",
        # the result of what? a description of the scene, not a goal
        "The storage area is empty.",
    ],
)
def test_an_end_result_that_says_no_state_is_refused(text):
    _, result = plan(text, "buried")
    assert result.refused, result.program


# --- a goal next to a protective note (found on the way: an internal error on main) ---------


def test_a_goal_keeps_what_a_note_protects():
    program, start, end = planned(
        "The storage area should be empty. Do not touch the left zone.", "buried"
    )
    assert end.stack(Plate.STORAGE) == []
    assert end.stack(Zone.LEFT) == start.stack(Zone.LEFT)
    program, start, end = planned(
        "Leave the green cubes where they are; the red plane should be empty.", "buried"
    )
    assert end.stack(Plate.RED) == []
    for cube in start.cubes:
        if cube.startswith("green"):
            assert end.location_of(cube) == start.location_of(cube), cube


def test_a_goal_that_needs_a_protected_cube_is_refused():
    # the blue cube on top of the storage stack must move for the storage area to be empty
    _, result = plan(
        "Leave the blue cubes where they are; the storage area should be empty.", "buried"
    )
    assert result.refused, result.program
    assert "internal error" not in result.plan["warning"]
