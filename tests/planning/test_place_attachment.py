"""A place phrase that could belong to two cube phrases: "sort the cubes except the green
cube in the right zone" says where the cubes to sort are (the right zone's, less green) or
where the excepted cube is (every cube but the green one of the right zone). The planner
does not guess: both readings are built, and where they lead to different moves it asks
which is meant; where they lead to the same moves it plans; where the task program cannot
say one of them, the question offers the other alone and names the one it cannot plan."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import QuestionKind
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, scene_from_dict

# the default scene: red-1, red-2, green-1, blue-1 in the center; blue-2, green-2 right
ONE_GREEN_RIGHT = scene_from_dict(
    # one green cube, in the right zone: "the green cube in the right zone" is every green
    {"seed": 1, "cubes": {"center": ["red", "blue"], "right": ["green", "blue"], "left": ["red"]}}
)
ALL_RIGHT = scene_from_dict(
    # every cube in the right zone: both readings sort the same cubes
    {"seed": 1, "cubes": {"right": ["red", "green", "blue"]}}
)

SORT_EXCEPT = "Sort the cubes except the green cube in the right zone"


def _moves(result) -> list[tuple[str, str, str]]:
    assert not result.refused, result.plan["warning"]
    return sorted((m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"])


def _cubes_moved(result) -> list[str]:
    return [cube for cube, _, _ in _moves(result)]


def _choices_moves(scene: SceneSpec, result) -> list[list[str]]:
    """Every choice's program planned again: it compiles and validates; the cubes moved."""
    question = result.question
    assert question is not None and question.kind == QuestionKind.WHICH_READING
    moved = []
    for choice in question.choices:
        assert choice.program is not None
        planned = RulesPlanner(scene).plan_program(choice.program)
        assert planned.validation is not None and planned.validation["ok"]
        moved.append(_cubes_moved(planned))
    return moved


# --- both readings can be planned, with different moves: a question with both ------------


@pytest.mark.parametrize(
    "text",
    [
        SORT_EXCEPT,
        "Sort the cubes except the green one in the right zone",
        "Sort all cubes except green in the right zone",
    ],
)
def test_place_after_an_exception_is_asked_about(text):
    result = RulesPlanner(ONE_GREEN_RIGHT).plan(text)
    assert result.refused
    assert "more than one way" in result.plan["warning"]
    moved = _choices_moves(ONE_GREEN_RIGHT, result)
    # the right zone's cubes less green; every cube less the (one) green
    assert sorted(moved) == [["blue-1", "blue-2", "red-1", "red-2"], ["blue-2"]]


def test_a_move_with_a_place_after_its_exception_is_asked_about():
    result = RulesPlanner(ONE_GREEN_RIGHT).plan(
        "Move the cubes except the green cube in the right zone to the storage area"
    )
    assert result.refused
    moved = _choices_moves(ONE_GREEN_RIGHT, result)
    assert sorted(moved) == [["blue-1", "blue-2", "red-1", "red-2"], ["blue-2"]]


# --- the same moves either way: planned silently ---------------------------------------------


def test_readings_with_the_same_moves_are_planned():
    result = RulesPlanner(ALL_RIGHT).plan(SORT_EXCEPT)
    assert _cubes_moved(result) == ["blue-1", "red-1"]
    assert result.question is None


# --- the excepted cubes are not one set of colours and places: said in two steps ---------


def test_an_exception_of_one_cube_of_a_colour_is_sorted_in_two_steps():
    # the default scene: green-1 in the center, green-2 in the right zone; "every cube but
    # green-2" is the non-green cubes, then the green cubes outside the right zone
    result = RulesPlanner(DEFAULT_SCENE).plan(SORT_EXCEPT)
    assert result.refused
    assert "'except the green cube in the right zone'" in result.plan["warning"]
    moved = _choices_moves(DEFAULT_SCENE, result)
    assert sorted(moved) == [["blue-1", "blue-2", "green-1", "red-1", "red-2"], ["blue-2"]]


def test_an_exception_of_one_cube_of_a_colour_is_moved_in_two_items():
    result = RulesPlanner(DEFAULT_SCENE).plan(
        "Move all the cubes except the blue one in the center to the storage area"
    )
    assert result.refused
    moved = _choices_moves(DEFAULT_SCENE, result)
    assert sorted(moved) == [
        ["blue-2", "green-1", "green-2", "red-1", "red-2"],
        ["green-1", "red-1", "red-2"],
    ]


# --- one reading the task program cannot say: a one-choice question naming it ----------------


def test_a_reading_the_program_cannot_say_is_named_and_the_other_offered():
    # "the blue ones first" orders the one sort: made two, it has no one sort to order, and
    # the exception of green-2 alone is no one set of colours and places
    result = RulesPlanner(DEFAULT_SCENE).plan(SORT_EXCEPT + ", the blue ones first")
    assert result.refused
    warning = result.plan["warning"]
    assert "more than one way" in warning
    assert "'except the green cube in the right zone'" in warning
    assert "cannot be said in a task program" in warning
    assert "cannot say (see the refusal) is not offered" in result.question.text
    assert _choices_moves(DEFAULT_SCENE, result) == [["blue-2"]]


# --- an exception after its clause or before it: the place is its own -----------------------


@pytest.mark.parametrize(
    "text",
    [
        "Move every cube to the storage area except the green cube in the right zone.",
        "Except for the green cube in the right zone, move every cube to the storage area.",
    ],
)
def test_a_place_after_a_trailing_or_fronted_exception_is_the_exceptions(text):
    result = RulesPlanner(DEFAULT_SCENE).plan(text)
    assert _cubes_moved(result) == ["blue-1", "blue-2", "green-1", "red-1", "red-2"]
    assert {to for _, _, to in _moves(result)} == {"storage area"}


def test_a_trailing_exception_the_scene_does_not_have_is_refused():
    result = RulesPlanner(ALL_RIGHT).plan(
        "Move every cube to the storage area except the green cube in the center."
    )
    assert result.refused
    assert "there is no green cube in the center zone" in result.plan["warning"]


def test_a_relative_exception_with_a_place_after_it_is_asked_about():
    result = RulesPlanner(ONE_GREEN_RIGHT).plan(
        "Sort every cube that is not green in the right zone"
    )
    assert result.refused
    moved = _choices_moves(ONE_GREEN_RIGHT, result)
    assert sorted(moved) == [["blue-1", "blue-2", "red-1", "red-2"], ["blue-2"]]


def test_a_reading_the_scene_rules_out_leaves_the_other():
    # the right zone holds a blue and a green cube: "the cubes in the right zone less the
    # green and blue ones" are none, so only the exception of the right zone's cubes is meant
    result = RulesPlanner(DEFAULT_SCENE).plan(
        "Sort the cubes except the green and blue cubes in the right zone"
    )
    assert _cubes_moved(result) == ["blue-1", "green-1", "red-1", "red-2"]


def test_the_reading_left_is_said_in_two_steps():
    # the right zone's red and green cubes less green: none; so the red and green cubes
    # less green-2: the red ones, then green-1
    result = RulesPlanner(DEFAULT_SCENE).plan(
        "Sort the red and green cubes except the green one in the right zone"
    )
    assert _cubes_moved(result) == ["green-1", "red-1", "red-2"]


def test_no_reading_that_can_be_planned_is_refused_naming_the_one_not_said():
    # "two cubes" of the right zone less green: one is there; two cubes but green-2: a
    # count cannot be made two steps
    result = RulesPlanner(DEFAULT_SCENE).plan(
        "Move two cubes except the green one in the right zone to the storage area"
    )
    assert result.refused
    warning = result.plan["warning"]
    assert "more than one way, and none can be planned" in warning
    assert "cannot be said in a task program" in warning


def test_a_place_the_put_takes_as_its_destination_is_not_asked_about():
    # "in the right zone" is where the cubes go; read as the exception's place, the put
    # would say nowhere for them, which is no reading
    result = RulesPlanner(DEFAULT_SCENE).plan(
        "Put the cubes except the green one in the right zone"
    )
    assert _cubes_moved(result) == ["blue-1", "red-1", "red-2"]


# --- one reading only: planned as before -----------------------------------------------------


@pytest.mark.parametrize("scene", [DEFAULT_SCENE, ONE_GREEN_RIGHT, ALL_RIGHT])
@pytest.mark.parametrize(
    "text",
    [
        # the place is the exception's own, no other phrase to take it
        "Sort the cubes except the ones in the right zone",
        # no place after the exception
        "Sort the cubes except the green cube",
        "Sort all the cubes except the blue ones",
        # the place before the exception: only the cubes' own
        "Sort the cubes in the right zone",
        "Move all the cubes except the blue ones to the storage area",
    ],
)
def test_unambiguous_wordings_still_plan(scene, text):
    result = RulesPlanner(scene).plan(text)
    assert result.question is None or result.question.kind != QuestionKind.WHICH_READING
    if result.refused:
        assert "more than one way" not in result.plan["warning"]


def test_unambiguous_wordings_plan_what_they_did():
    assert _cubes_moved(
        RulesPlanner(DEFAULT_SCENE).plan("Sort the cubes except the ones in the right zone")
    ) == ["blue-1", "green-1", "red-1", "red-2"]
    assert _cubes_moved(
        RulesPlanner(ONE_GREEN_RIGHT).plan("Sort the cubes except the green cube")
    ) == ["blue-1", "blue-2", "red-1", "red-2"]


# --- a place after the last cube phrase of a list ----------------------------------------


def test_a_place_after_the_last_item_of_a_list_is_asked_about():
    result = RulesPlanner(ONE_GREEN_RIGHT).plan(
        "Move the red cubes and the blue cube in the center to the storage area"
    )
    assert result.refused and "more than one way" in result.plan["warning"]
    moved = _choices_moves(ONE_GREEN_RIGHT, result)
    # red-2 is in the left zone: only the center's red cube, or both red cubes
    assert sorted(moved) == [["blue-1", "red-1"], ["blue-1", "red-1", "red-2"]]


def test_a_list_whose_earlier_item_has_its_own_place_is_not_asked_about():
    result = RulesPlanner(ONE_GREEN_RIGHT).plan(
        "Move the red cube in the left zone and the blue cube in the center to the storage area"
    )
    assert _cubes_moved(result) == ["blue-1", "red-2"]


def test_a_place_after_the_last_item_of_a_list_with_the_same_moves_plans():
    # every red cube is in the center: both readings move the same cubes
    result = RulesPlanner(DEFAULT_SCENE).plan(
        "Move the red cubes and the blue cube in the center to the storage area"
    )
    assert _cubes_moved(result) == ["blue-1", "red-1", "red-2"]
