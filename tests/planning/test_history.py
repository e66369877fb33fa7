"""References to the cell's move history: reading it, the program's history labels, the
compiler's origins, and the offline planner's "put it back" / "undo that"."""

from __future__ import annotations

import pytest

from langrobot.planning.compiling.compiler import compile_json
from langrobot.planning.program import ProgramError, TaskProgram
from langrobot.planning.program.history import read_history
from langrobot.planning.rules import RulesPlanner
from langrobot.world.locations import Plate, Zone
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

# after "move one red and one blue cube from the center to storage" (job a), then
# "move the green cube from the right zone to the red plane" (job b)
HISTORY = [
    {"cube": "red-1", "color": "red", "from": "center", "to": "storage area", "job": "a"},
    {"cube": "blue-1", "color": "blue", "from": "center", "to": "storage area", "job": "a"},
    {"cube": "green-2", "color": "green", "from": "right", "to": "red plane", "job": "b"},
]
# the scene after both: ids red-1 and blue-1 in storage, red-2 and green-1 in the center,
# green-2 on the red plane, blue-2 on the right
SCENE = {
    "cubes": {
        "storage area": ["red", "blue"],
        "center": ["red", "green"],
        "red plane": ["green"],
        "right": ["blue"],
    }
}


def state() -> WorldState:
    s = WorldState.from_scene(scene_from_dict(SCENE))
    assert s.location_of("green-2") is Plate.RED and s.location_of("blue-1") is Plate.STORAGE
    return s


def moves_of(result) -> list[tuple[str, str, str]]:
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def test_read_history_binds_the_last_move_and_the_last_instruction():
    past = read_history(HISTORY)
    assert past.labels == {
        "last_move": ("green-2",),
        "last_instruction": ("green-2",),
        "first_move": ("green-2",),
    }
    past = read_history(HISTORY[:2])
    assert past.labels == {
        "last_move": ("blue-1",),
        "last_instruction": ("red-1", "blue-1"),
        "first_move": ("red-1",),
    }
    assert past.origins == {"red-1": Zone.CENTER, "blue-1": Zone.CENTER}
    assert read_history(None).empty and read_history([]).empty


def test_the_origin_is_where_the_cube_was_before_its_latest_instruction():
    past = read_history(
        [
            {"cube": "red-1", "color": "red", "from": "center", "to": "storage area", "job": "a"},
            {
                "cube": "red-1",
                "color": "red",
                "from": "storage area",
                "to": "red plane",
                "job": "a",
            },
            {"cube": "red-1", "color": "red", "from": "red plane", "to": "left", "job": "b"},
            {"cube": "red-1", "color": "red", "from": "left", "to": "blue plane", "job": "b"},
        ]
    )
    assert past.origins["red-1"] is Plate.RED  # job b took it from the red plane


@pytest.mark.parametrize(
    "entry", [{"cube": "red-1"}, "red-1", {"cube": "r", "color": "pink", "from": "x", "to": "y"}]
)
def test_a_broken_entry_is_skipped_with_a_warning_that_names_it(entry, caplog):
    with caplog.at_level("WARNING", logger="langrobot.planning.history"):
        past = read_history([entry, *HISTORY])
    assert "move history entry 1 is not a" in caplog.text
    assert past.moves == read_history(HISTORY).moves


def test_history_labels_cannot_be_bound_by_a_step():
    with pytest.raises(ProgramError, match="names the move history"):
        TaskProgram.from_dict(
            {
                "steps": [
                    {
                        "op": "move",
                        "cubes": {"colors": ["red"]},
                        "to": "random",
                        "bind": "last_move",
                    }
                ]
            }
        )
    # referring to them needs no binding step
    TaskProgram.from_dict({"steps": [{"op": "return", "ref": "last_instruction", "to": "origin"}]})


def test_the_compiler_returns_history_cubes_to_their_origin_in_reverse_order():
    program = {
        "steps": [{"op": "return", "ref": "last_instruction", "to": "origin", "order": "reverse"}]
    }
    result = compile_json(program, state(), history=HISTORY[:2])
    assert result.ok, result.reason
    assert [(t.cube, t.source.value, t.destination.value) for t in result.transfers] == [
        ("blue-1", "storage area", "center"),
        ("red-1", "storage area", "center"),
    ]


def test_a_history_reference_without_history_is_refused():
    program = {"steps": [{"op": "return", "ref": "last_move", "to": "origin"}]}
    result = compile_json(program, state())
    assert not result.ok and "no earlier instruction" in result.reason


def test_a_history_that_no_longer_describes_the_scene_is_refused():
    stale = [{"cube": "red-2", "color": "red", "from": "left", "to": "blue plane", "job": "x"}]
    program = {"steps": [{"op": "return", "ref": "last_move", "to": "origin"}]}
    result = compile_json(program, state(), history=stale)
    assert not result.ok
    assert "red-2 was last moved to the blue plane, but it is at the center now" in result.reason


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Put it back.", [("green-2", "red plane", "right")]),
        ("Return it to where it came from.", [("green-2", "red plane", "right")]),
        ("Undo that.", [("green-2", "red plane", "right")]),
        ("Undo the last move.", [("green-2", "red plane", "right")]),
        (
            "Put the cube you moved last time on the blue plane.",
            [("green-2", "red plane", "blue plane")],
        ),
    ],
)
def test_the_planner_reads_it_and_that_from_the_history(text, expected):
    result = RulesPlanner().plan(text, SCENE_MAP, HISTORY)
    assert "children" in result.plan, result.plan
    assert moves_of(result) == expected


@pytest.mark.parametrize(
    "text",
    [
        "Undo that.",
        "Return them to where they came from.",
        "Move the cubes you moved last time back to where they came from.",
        "Undo what you did.",
    ],
)
def test_the_planner_undoes_the_last_instruction(text):
    result = RulesPlanner().plan(text, SCENE_MAP, HISTORY[:2])
    assert "children" in result.plan, result.plan
    assert sorted(moves_of(result)) == [
        ("blue-1", "storage area", "center"),
        ("red-1", "storage area", "center"),
    ]


def test_undo_takes_the_last_moved_cube_off_first():
    result = RulesPlanner().plan("Undo that.", SCENE_MAP, HISTORY[:2])
    assert [m[0] for m in moves_of(result)] == ["blue-1", "red-1"]


def test_an_earlier_clause_wins_over_the_history():
    result = RulesPlanner().plan(
        "Move the red cube from the center to the blue plane, then put it back.",
        SCENE_MAP,
        HISTORY,
    )
    assert moves_of(result) == [
        ("red-2", "center", "blue plane"),
        ("red-2", "blue plane", "center"),
    ]


@pytest.mark.parametrize("history", [None, []])
def test_without_history_the_references_are_refused(history):
    for text in ("Put it back.", "Undo that.", "Move the cubes you moved last time to storage."):
        result = RulesPlanner().plan(text, SCENE_MAP, history)
        assert "warning" in result.plan, text
        assert "history" in result.plan["warning"] or "no earlier clause" in result.plan["warning"]


def test_a_malformed_history_is_a_refusal_not_a_crash():
    result = RulesPlanner().plan("Put it back.", SCENE_MAP, {"cube": 3})
    assert "the move history is invalid" in result.plan["warning"]


def test_an_unreadable_entry_is_skipped_with_a_warning_naming_it(caplog):
    """Issue 19 A: one entry that cannot be read (here a move to 'loose', as older
    versions wrote for a cube knocked loose) never makes later instructions fail."""
    bad = {"cube": "blue-1", "color": "blue", "from": "left", "to": "loose", "job": "j0"}
    with caplog.at_level("WARNING", logger="langrobot.planning.history"):
        result = RulesPlanner().plan("Put it back.", SCENE_MAP, [bad, *HISTORY])
    assert moves_of(result) == [("green-2", "red plane", "right")]
    assert "move history entry 1 is not a move" in caplog.text
    assert "unknown location 'loose'" in caplog.text and "job j0" in caplog.text
    sort = RulesPlanner().plan("Sort all cubes by color.", SCENE_MAP, [bad])
    assert "warning" not in sort.plan


def test_a_cube_that_came_to_rest_nowhere_cannot_be_referred_to():
    loose = {
        "event": "left_locations",
        "cube": "red-2",
        "color": "red",
        "from": "center",
        "to": "unknown",
        "job": "j9",
    }
    result = RulesPlanner().plan("Put it back.", SCENE_MAP, [*HISTORY, loose])
    assert "came to rest in no location" in result.plan["warning"]
    assert "warning" not in RulesPlanner().plan("Sort all cubes.", SCENE_MAP, [loose]).plan


SCENE_MAP = state().to_dict()


@pytest.mark.parametrize(
    "text",
    [
        "Return them to the plate they came from.",
        "Put them back on the zone they were taken from.",
        "Return them to the spot they were on.",
    ],
)
def test_the_place_they_came_from_is_where_they_came_from(text):
    # issue 21: "the plate they came from" is the origin, as "where they came from"
    planner = RulesPlanner(scene_from_dict(SCENE))
    want = planner.plan("Return them to where they came from.", None, HISTORY)
    got = planner.plan(text, None, HISTORY)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: refused at "plate they came from"
    assert got.plan == want.plan


def test_the_one_you_moved_before_is_the_cube_of_the_latest_move():
    planner = RulesPlanner(scene_from_dict(SCENE))
    want = planner.plan("Move the cube you moved before to the blue plate.", None, HISTORY)
    got = planner.plan("Move the one you moved before to the blue plate.", None, HISTORY)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: "the one" had no antecedent
    assert got.plan == want.plan
    assert moves_of(got) == [("green-2", "red plane", "blue plane")]


# after "build a stack of red and green on the blue plate" (job a)
BUILT = [
    {"cube": "red-1", "color": "red", "from": "center", "to": "blue plane", "job": "a"},
    {"cube": "green-1", "color": "green", "from": "center", "to": "blue plane", "job": "a"},
]
BUILT_SCENE = {
    "cubes": {"blue plane": ["red", "green"], "center": ["red", "blue"], "right": ["green", "blue"]}
}


@pytest.mark.parametrize(
    ("text", "known"),
    [
        (
            "Now move that stack to the red plate.",
            "Move the whole stack from the blue plate to the red plate.",
        ),
        (
            "Move the stack you built to the storage area upside down.",
            "Move the whole stack from the blue plate to the storage area upside down.",
        ),
    ],
)
def test_that_stack_is_the_stack_the_last_instruction_built(text, known):
    # issue 21: "that stack" with no stack built before it in the instruction
    planner = RulesPlanner(scene_from_dict(BUILT_SCENE))
    want = planner.plan(known, None, BUILT)
    got = planner.plan(text, None, BUILT)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: refused at "that stack"
    assert got.plan == want.plan


def test_that_stack_needs_a_history_that_built_one_whole_stack():
    planner = RulesPlanner(scene_from_dict(BUILT_SCENE))
    assert "history is empty" in planner.plan("Move that stack to the red plate.").plan["warning"]
    # the latest instruction moved one cube only: the blue plate's stack is more than that
    one = planner.plan("Move that stack to the red plate.", None, BUILT[1:]).plan["warning"]
    assert "not one whole stack" in one
