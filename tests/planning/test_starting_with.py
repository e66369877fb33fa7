""" ", starting with X" orders the items of the clause before it and never adds a move of
its own (issue 21: "Move the blue cubes to the storage area, starting with the one in the
center" moved a green cube to the green plate as a second step). A part that names no cube
of that clause is refused, never read as another move."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE

# default scene: center [red-1, red-2, green-1, blue-1], right [green-2, blue-2]


def _plan(text: str):
    return RulesPlanner(DEFAULT_SCENE).plan(text)


def _moves(text: str) -> list[tuple[str, str, str]]:
    result = _plan(text)
    assert not result.refused, result.plan["warning"]
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


@pytest.mark.parametrize(
    ("text", "first", "moved"),
    [
        (
            "Move the blue cubes to the storage area, starting with the one in the center.",
            ("blue-1", "center", "storage area"),
            {"blue-1", "blue-2"},
        ),
        (
            "Take the two blue cubes to storage, beginning with the one on the right.",
            ("blue-2", "right", "storage area"),
            {"blue-1", "blue-2"},
        ),
        (
            "Put the green cubes on the red plate, starting with the one on the right.",
            ("green-2", "right", "red plane"),
            {"green-1", "green-2"},
        ),
        (
            "Sort the green cubes, starting with the one on the right.",
            ("green-2", "right", "green plane"),
            {"green-1", "green-2"},
        ),
        (
            "Sort the red cubes, starting with the one in the center.",
            None,
            {"red-1", "red-2"},
        ),
    ],
)
def test_starting_with_orders_the_clause_and_adds_no_move(text, first, moved):
    moves = _moves(text)
    assert {m[0] for m in moves} == moved  # before: a third cube moved "to matching"
    assert len(moves) == len(moved)
    if first is not None:
        assert moves[0] == first


def test_a_plural_part_comes_first_as_a_whole():
    moves = _moves("Move all cubes to the left zone, starting with the ones on the right.")
    assert [m[1] for m in moves[:2]] == ["right", "right"]
    assert len(moves) == 6


def test_a_part_naming_other_cubes_is_refused():
    result = _plan("Put the green cubes on the green plate, starting with the blue one.")
    assert result.refused  # before: the blue cube was moved to the blue plate
    assert "starting with the blue one" in result.plan["warning"]


def test_as_the_first_clause_it_still_sorts_those_cubes_first():
    moves = _moves("Start with the blue cubes, then sort the rest.")
    assert [m[0] for m in moves[:2]] == ["blue-1", "blue-2"]
    assert len(moves) == 6


def test_x_first_naming_cubes_the_clause_does_not_move_is_refused():
    result = _plan("Put the red cubes on the red plate, the blue ones first.")
    assert result.refused  # before: the blue cubes were sorted, after the red ones
    assert "the blue ones" in result.plan["warning"]


def test_x_last_naming_cubes_the_clause_does_not_move_is_refused():
    result = _plan("Put the red cubes on the red plate, the blue ones last.")
    assert result.refused  # before: the blue cubes were sorted as a step of their own
