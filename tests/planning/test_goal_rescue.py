"""A one-step sort or stack that the step-by-step compiler refuses is planned as its goal."""

from __future__ import annotations

from typing import Any

import pytest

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
