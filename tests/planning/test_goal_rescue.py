"""A one-step sort or stack that the step-by-step compiler refuses is planned as its goal."""

from __future__ import annotations

from typing import Any

import pytest
from planning_support import BURIED

from langrobot.planning.compiling.compiler import _compile_procedural, compile_program
from langrobot.planning.program import TaskProgram
from langrobot.planning.rules import RulesPlanner
from langrobot.plans.validator import validate_plan
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState

CASES: dict[str, tuple[dict[str, Any], dict[str, Any], dict[str, list[str]], int]] = {
    "stack on an occupied plate": (
        {"seed": 1, "cubes": {"center": ["red", "green", "blue"], "blue plane": ["blue", "red"]}},
        {"steps": [{"op": "stack", "at": "blue plane", "order": ["red", "green", "blue"]}]},
        {"blue plane": ["red", "green", "blue"]},
        5,
    ),
    "sort blue, one under a red cube": (
        {"seed": 1, "cubes": {"green plane": ["blue", "red"], "center": ["blue"]}},
        {"steps": [{"op": "sort", "cubes": {"colors": ["blue"]}}]},
        {"blue plane": ["blue", "blue"]},
        3,
    ),
    "stack from cubes lying on plates": (
        {"seed": 1, "cubes": {"red plane": ["blue"], "green plane": ["red", "green"]}},
        {"steps": [{"op": "stack", "at": "storage area", "order": ["red", "green", "blue"]}]},
        {"storage area": ["red", "green", "blue"]},
        4,
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_refused_step_is_planned_as_its_goal(name: str) -> None:
    scene, data, expected, moves = CASES[name]
    state = WorldState.from_scene(scene_from_dict(scene))
    program = TaskProgram.from_dict(data)
    assert not _compile_procedural(program, state).ok  # the old compiler refuses it
    result = compile_program(program, state)
    assert result.ok, result.reason
    assert len(result.transfers) == moves
    verdict = validate_plan(result.plan, state)
    assert verdict.ok and verdict.predicted is not None
    for loc, colours in expected.items():
        assert verdict.predicted.final()[loc] == colours


def test_the_rules_planner_gets_the_rescue_too() -> None:
    scene = CASES["stack on an occupied plate"][0]
    result = RulesPlanner().plan(
        "Build a stack on the blue plane: red at the bottom, then green, then blue", scene
    )
    assert "children" in result.plan, result.plan
    assert len(result.plan["children"]) == 1 + 3 * 5


def test_a_program_the_compiler_plans_is_left_as_it_was() -> None:
    state = WorldState.from_scene(DEFAULT_SCENE)
    program = TaskProgram.from_dict({"steps": [{"op": "sort"}]})
    assert compile_program(program, state).plan == _compile_procedural(program, state).plan


def test_an_unreachable_stack_keeps_the_compilers_reason() -> None:
    state = WorldState.from_scene(scene_from_dict({"seed": 1, "cubes": {"center": ["red"]}}))
    program = TaskProgram.from_dict(
        {"steps": [{"op": "stack", "at": "red plane", "order": ["green", "red"]}]}
    )
    old = _compile_procedural(program, state)
    new = compile_program(program, state)
    assert not new.ok and new.reason == old.reason


COMPOSITES: dict[str, tuple[dict[str, Any], str, dict[str, list[str]], int, int | None]] = {
    # name: scene, instruction, expected final, goal moves, procedural moves (None: refused)
    "keeping the order, where a green cube cannot be singled out": (
        {"seed": 1, "cubes": {"storage area": ["red", "green", "green"], "left": ["green"] * 2}},
        "Move the whole storage stack to the green plate, keeping its order.",
        {"green plane": ["red", "green", "green"], "storage area": []},
        5,
        None,
    ),
    "keeping the order of a stack that reads the same both ways": (
        {"seed": 1, "cubes": {"storage area": ["green", "red", "green"]}},
        "Move the whole storage stack to the green plate, keeping its order.",
        {"green plane": ["green", "red", "green"], "storage area": []},
        3,  # either green may be the bottom one: the cubes go straight across
        5,
    ),
    "reverse a stack whose ends have one colour": (
        {"seed": 1, "cubes": {"red plane": ["red", "green", "blue", "red"]}},
        "Reverse the order of the red plate's stack.",
        {"red plane": ["red", "blue", "green", "red"]},
        6,
        8,
    ),
}


@pytest.mark.parametrize("name", sorted(COMPOSITES))
def test_whole_stack_composites_are_planned_as_their_goal(name: str) -> None:
    scene, text, expected, moves, old_moves = COMPOSITES[name]
    parsed = RulesPlanner().plan(text, scene)
    assert parsed.program is not None, parsed.plan
    program = TaskProgram.from_dict(parsed.program)
    state = WorldState.from_scene(scene_from_dict(scene))
    old = _compile_procedural(program, state)
    if old_moves is None:
        assert not old.ok
    else:
        assert old.ok and len(old.transfers) == old_moves
    result = compile_program(program, state)
    assert result.ok, result.reason
    assert len(result.transfers) == moves
    verdict = validate_plan(result.plan, state)
    assert verdict.ok and verdict.predicted is not None
    for loc, colours in expected.items():
        assert verdict.predicted.final()[loc] == colours
    assert "children" in parsed.plan and len(parsed.plan["children"]) == 1 + 3 * moves


@pytest.mark.parametrize(
    "program",
    [
        {  # a refused sort with a stated order: "the green plate's blue cube first"
            "steps": [{"op": "sort", "cubes": {"colors": ["blue"]}}],
            "constraints": [
                {
                    "kind": "starts_with",
                    "moves": [{"colors": ["blue"], "from": ["green plane"]}],
                }
            ],
        },
        {  # a refused sort with "one colour after the other" (an order constraint)
            "steps": [{"op": "sort", "cubes": {"colors": ["blue"]}}],
            "constraints": [
                {"kind": "order", "groups": [{"from": ["green plane"]}, {"from": ["center"]}]}
            ],
        },
    ],
)
def test_a_stated_order_is_never_dropped_by_planning_the_goal(program: dict[str, Any]) -> None:
    """The solver cannot keep ordering constraints yet: it refuses rather than drop them."""
    scene = CASES["sort blue, one under a red cube"][0]
    state = WorldState.from_scene(scene_from_dict(scene))
    parsed = TaskProgram.from_dict(program)
    old = _compile_procedural(parsed, state)
    assert not old.ok
    bare = TaskProgram.from_dict({"steps": program["steps"]})
    assert compile_program(bare, state).ok  # without the order the goal would be planned
    new = compile_program(parsed, state)
    assert not new.ok and new.reason == old.reason


def _ordered_sort(colors: list[str], plates: list[str]) -> TaskProgram:
    return TaskProgram.from_dict(
        {
            "steps": [{"op": "sort", "cubes": {"colors": colors}}],
            "constraints": [{"kind": "order", "groups": [{"to": [p]} for p in plates]}],
        }
    )


ORDER_SCENE = {"seed": 1, "cubes": {"green plane": ["blue", "red"], "center": ["green"]}}
ORDER_SCENE["cubes"]["right"] = ["blue"]


@pytest.mark.parametrize(
    ("plates", "moves", "note"),
    [
        (
            ["green plane", "blue plane"],
            5,
            "the order costs 1 move(s) over the optimum (5 against 4)",
        ),
        (["blue plane", "green plane"], 4, "the order costs no move over the optimum"),
    ],
)
def test_a_refused_sort_with_a_plate_order_is_planned_keeping_the_order(
    plates: list[str], moves: int, note: str
) -> None:
    state = WorldState.from_scene(scene_from_dict(ORDER_SCENE))
    program = _ordered_sort(["blue", "green"], plates)
    assert not _compile_procedural(program, state).ok
    result = compile_program(program, state)
    assert result.ok, result.reason
    assert len(result.transfers) == moves
    assert note in result.notes
    # every transfer onto the first plate comes before any onto the second
    dests = [t.destination.value for t in result.transfers if t.destination.value in plates]
    assert dests == sorted(dests, key=plates.index)
    # nothing is parked on a sorted plate: the red cube waits in a zone
    final = validate_plan(result.plan, state).predicted.final()
    assert final["blue plane"] == ["blue", "blue"] and final["green plane"] == ["green"]


def test_the_rescue_note_reaches_the_planning_record() -> None:
    scene = CASES["stack on an occupied plate"][0]
    result = RulesPlanner().plan(
        "Build a stack on the blue plane: red at the bottom, then green, then blue", scene
    )
    notes = result.planning["notes"]
    assert notes and notes[0].startswith("planned as a goal; the step-by-step compiler said:")


def test_the_cli_prints_the_plans_notes() -> None:
    from langrobot.cli.common import format_record

    record = {
        "status": "succeeded",
        "planning": {"notes": ["the order costs 1 move(s) over the optimum (5 against 4)"]},
    }
    assert "note: the order costs 1 move(s) over the optimum (5 against 4)" in (
        format_record(record)
    )


def test_a_program_that_only_looks_like_a_composite_is_not_one() -> None:
    from langrobot.planning.compiling.stated_goals import composite_goal

    state = WorldState.from_scene(
        scene_from_dict({"seed": 1, "cubes": {"storage area": ["green", "red", "blue"]}})
    )
    unstack = {"op": "unstack", "from": ["storage area"], "count": 2, "bind": "c1"}
    back = {"op": "return", "ref": "c1", "to": "green plane", "order": "reverse"}
    for middle in ({"op": "sort"}, {"op": "move", "to": "green plane"}):
        program = TaskProgram.from_dict({"steps": [unstack, middle, back]})
        assert composite_goal(program, state) is None
    moved = TaskProgram.from_dict(
        {"steps": [unstack, {"op": "unstack", "from": ["storage area"], "to": "green plane"}, back]}
    )
    (goal,) = composite_goal(moved, state) or []
    assert goal.describe().startswith("green plane holds exactly green, red, blue")


# "put each cube on its matching plate" is a move of every cube to its own plate: the same
# end state as a sort. Where the step-by-step compiler refuses it (a cube under a cube of
# another colour), the goal solver plans it (branch reach2, written before the rule).


@pytest.mark.parametrize(
    ("text", "colours"),
    [
        ("Put each cube on its matching plate.", {"red", "green", "blue"}),
        ("Put every cube on the plate of its colour.", {"red", "green", "blue"}),
        ("Move the red cubes to their matching plates.", {"red"}),
        ("Move the blue and green cubes to their own plates.", {"blue", "green"}),
    ],
)
def test_a_move_to_matching_plates_is_planned_as_its_goal(text, colours):
    start = WorldState.from_scene(scene_from_dict(BURIED))
    result = RulesPlanner().plan(text, start.to_dict())
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok and verdict.predicted is not None
    for cube in start.cubes:
        colour = cube.split("-")[0]
        if colour in colours:
            assert verdict.predicted.location_of(cube).value == f"{colour} plane", cube


def test_a_counted_move_to_matching_is_not_a_goal():
    # "one red cube": which one is the step's choice, no end state of every red cube
    start = WorldState.from_scene(scene_from_dict(BURIED))
    result = RulesPlanner().plan("Move one red cube to its matching plate.", start.to_dict())
    if not result.refused:
        moved = result.validation["predicted_moves"]
        assert len(moved) == 1, moved
