"""Protective notes and prohibitions in every position: each is honoured or refused, never dropped.

A protective note ("leave the blue cubes where they are", "do not touch the storage stack")
limits the clause it is written with, whether it comes before that clause, after it, or as a
sentence of its own. A prohibition of every move ("do not move any cube") next to a clause
that moves cubes is a contradiction. For every combination below the planner either refuses
or returns a plan whose predicted moves leave the protected cubes and places alone.
"""

from __future__ import annotations

import itertools

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import PlanResult
from langrobot.world.scene import scene_from_dict

# a scene where every protection has something to protect
SCENE = {
    "center": ["red", "green"],
    "right": ["blue", "green"],
    "left": ["blue"],
    "storage area": ["red"],
}

CLAUSES = [
    "sort all cubes by colour",
    "sort the cubes",
    "put every cube on the plate of its colour",
    "move all cubes to their matching planes",
]

# (note, what it protects): colour names or a place name
NOTES = [
    ("leave the blue cubes where they are", {"colors": {"blue"}}),
    ("do not move the blue cubes", {"colors": {"blue"}}),
    ("do not touch the green cubes", {"colors": {"green"}}),
    ("keep the blue cubes where they are", {"colors": {"blue"}}),
    ("the blue ones stay put", {"colors": {"blue"}}),
    ("leave the red cubes alone", {"colors": {"red"}}),
    ("do not touch the storage stack", {"place": "storage area"}),
    ("leave the storage area untouched", {"place": "storage area"}),
    ("leave the right zone alone", {"place": "right"}),
    ("do not touch the left zone", {"place": "left"}),
]

PROHIBITIONS = [
    "do not move any cube",
    "do not move any cubes",
    "do not move anything",
    "don't touch any cube",
    "never move any cube",
]


def positions(clause: str, note: str) -> list[str]:
    """The note before the clause, after it, and as a sentence of its own (both orders)."""
    cap = clause[0].upper() + clause[1:]
    note_cap = note[0].upper() + note[1:]
    return [
        f"{note_cap} and {clause}.",
        f"{note_cap}, then {clause}.",
        f"{cap} and {note}.",
        f"{cap}, but {note}.",
        f"{note_cap}. {cap}.",
        f"{cap}. {note_cap}.",
    ]


def plan(text: str) -> PlanResult:
    return RulesPlanner(scene_from_dict({"cubes": SCENE})).plan(text, None)


def _touches(move: dict[str, str], protected: dict) -> bool:
    if "colors" in protected:
        return move["color"] in protected["colors"]
    return protected["place"] in (move["from"], move["to"])


NOTE_CASES = [
    (text, protected)
    for clause, (note, protected) in itertools.product(CLAUSES, NOTES)
    for text in positions(clause, note)
]


@pytest.mark.parametrize(("text", "protected"), NOTE_CASES, ids=[t for t, _ in NOTE_CASES])
def test_a_protective_note_is_honoured_or_refused(text: str, protected: dict):
    result = plan(text)
    if result.refused:
        return
    assert result.validation is not None and result.validation["ok"]
    moved = result.validation["predicted_moves"]
    assert moved, f"{text!r} planned no move at all"
    broken = [m for m in moved if _touches(m, protected)]
    assert not broken, f"{text!r} moves what it protects: {broken}"


def test_notes_in_every_position_are_mostly_honoured_not_just_refused():
    """The family is not passed by refusing everything: the common wordings plan."""
    honoured = [text for text, _ in NOTE_CASES if not plan(text).refused]
    assert len(honoured) >= len(NOTE_CASES) // 2, f"only {len(honoured)} of {len(NOTE_CASES)}"
    for must in (
        "Leave the blue cubes where they are. Sort all cubes by colour.",
        "Leave the blue cubes where they are and sort all cubes by colour.",
        "Sort all cubes by colour. Leave the blue cubes where they are.",
        "Do not touch the storage stack. Sort the cubes.",
        "Leave the right zone alone and sort all cubes by colour.",
    ):
        assert must in honoured, must


PROHIBITION_CASES = [
    text
    for clause, note in itertools.product(CLAUSES, PROHIBITIONS)
    for text in positions(clause, note)
]


@pytest.mark.parametrize("text", PROHIBITION_CASES)
def test_a_prohibition_of_every_move_is_refused(text: str):
    result = plan(text)
    assert result.refused, f"{text!r} was planned: {result.program}"


def test_the_contradiction_is_named():
    for text in (
        "Sort all cubes by colour. Do not move any cube.",
        "Do not move anything and sort the cubes.",
    ):
        warning = plan(text).plan["warning"]
        assert "contradiction" in warning and "do not move" in warning, warning


def test_a_note_that_keeps_every_cube_is_a_contradiction():
    warning = plan("Leave the blue cubes where they are and sort the blue cubes.").plan["warning"]
    assert "contradiction" in warning


def test_stop_and_other_cubes_still_limit_only_later_moves():
    """ "leave all other cubes untouched" and "do not move cubes afterwards" are not prohibitions
    of every move: they forbid what comes after."""
    ok = plan("Move one red cube to the red plane. Leave all other cubes untouched.")
    assert not ok.refused, ok.plan
    ok = plan("Put one green cube on the green plane and do not move any other cubes.")
    assert not ok.refused, ok.plan
    late = plan(
        "Move one red cube to the red plane. Leave all other cubes untouched. Sort all cubes."
    )
    assert late.refused


def test_keeping_some_of_a_colour_is_refused_not_widened_or_dropped():
    """ "keep one green cube where it is" must not become "keep every green cube" (nor be ignored)."""
    result = plan("Sort all cubes by colour, but keep one green cube where it is.")
    assert result.refused and "one green cube" in result.plan["warning"], result.plan
