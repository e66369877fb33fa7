"""Goal steps in the task-program language: JSON and schema, compiled through the goal solver
into plans the validator checks, and (one) run on the simulated cell."""

from __future__ import annotations

from typing import Any

import jsonschema
import pytest

from langrobot.planning.compiling.compiler import compile_json
from langrobot.planning.compiling.goal_compile import goal_met
from langrobot.planning.program import GoalStep, TaskProgram, describe_step, program_schema
from langrobot.plans.validator import validate_plan
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

SCENE = {"seed": 3, "cubes": {"center": ["red", "green", "blue"], "blue plane": ["blue", "red"]}}


def state_of(scene: dict[str, Any]) -> WorldState:
    return WorldState.from_scene(scene_from_dict(scene))


def goal_step(*conditions: dict[str, Any], **extra: Any) -> dict[str, Any]:
    return {"op": "goal", "conditions": list(conditions), **extra}


PROGRAMS: dict[str, tuple[dict[str, Any], dict[str, Any], dict[str, list[str]], int]] = {
    # name: (scene, program, expected final (locations named), moves)
    "stack on an occupied plate": (
        SCENE,
        {
            "steps": [
                goal_step({"kind": "stack", "at": "blue plane", "cubes": ["red", "green", "blue"]})
            ]
        },
        {"blue plane": ["red", "green", "blue"]},
        5,
    ),
    "sort, a blue cube under a red one": (
        {"seed": 1, "cubes": {"green plane": ["blue", "red"], "center": ["blue"]}},
        {"steps": [goal_step({"kind": "sorted", "colors": ["blue"]})]},
        {"blue plane": ["blue", "blue"], "green plane": []},
        3,
    ),
    "move the whole stack keeping its order (either green)": (
        {"seed": 2, "cubes": {"storage area": ["green", "red", "green"], "center": ["blue"]}},
        {
            "steps": [
                goal_step(
                    {"kind": "stack", "at": "green plane", "cubes": ["green", "red", "green"]}
                )
            ]
        },
        {"green plane": ["green", "red", "green"], "storage area": []},
        3,
    ),
    "only red cubes on the red plane": (
        {"seed": 4, "cubes": {"red plane": ["red", "green", "red"], "center": ["blue"]}},
        {"steps": [goal_step({"kind": "only", "at": "red plane", "colors": ["red"]})]},
        {"red plane": ["red"]},
        2,
    ),
    "clear the red plane, then put all red cubes on it": (
        {"seed": 5, "cubes": {"red plane": ["red", "green"], "center": ["red", "blue"]}},
        {
            "steps": [
                goal_step({"kind": "contents", "at": "red plane", "cubes": []}),
                goal_step({"kind": "contents", "at": "red plane", "cubes": ["red", "red"]}),
            ]
        },
        {"red plane": ["red", "red"]},
        4,  # the clause order is kept: clear first (2), then both reds (2)
    ),
    "swap two stacks": (
        {"seed": 6, "cubes": {"red plane": ["green", "blue"], "storage area": ["blue", "red"]}},
        {
            "steps": [
                goal_step(
                    {"kind": "stack", "at": "red plane", "cubes": ["blue", "red"]},
                    {"kind": "stack", "at": "storage area", "cubes": ["green", "blue"]},
                )
            ]
        },
        {"red plane": ["blue", "red"], "storage area": ["green", "blue"]},
        7,
    ),
}


@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_goal_programs_compile_validate_and_meet_the_goal(name: str) -> None:
    scene, program, expected, moves = PROGRAMS[name]
    state = state_of(scene)
    jsonschema.validate(program, program_schema())
    result = compile_json(program, state)
    assert result.ok, result.reason
    assert len(result.transfers) == moves
    verdict = validate_plan(result.plan, state)
    assert verdict.ok and verdict.predicted is not None
    final = verdict.predicted.final()
    for loc, colours in expected.items():
        assert final[loc] == colours, (loc, final)
    parsed = TaskProgram.from_dict(program)
    last = parsed.steps[-1]
    assert isinstance(last, GoalStep)
    assert goal_met(last.goal, state, verdict.predicted) is None


def test_a_goal_step_round_trips_and_says_what_it_leaves_alone() -> None:
    program = {"steps": [goal_step({"kind": "sorted", "mismatched": True}, others="free", id="g")]}
    parsed = TaskProgram.from_dict(program)
    assert TaskProgram.from_dict(parsed.to_dict()) == parsed
    assert "a plate of another colour" in describe_step(parsed.steps[0])
    kept = TaskProgram.from_dict({"steps": [goal_step({"kind": "sorted"})]})
    assert "nothing else is moved" in describe_step(kept.steps[0])


@pytest.mark.parametrize(
    ("program", "words"),
    [
        (
            {
                "steps": [goal_step({"kind": "sorted"}), {"op": "sort"}],
                "constraints": [
                    {"kind": "order", "groups": [{"colors": ["red"]}, {"colors": ["blue"]}]}
                ],
            },
            "cannot be combined",
        ),
        (
            {
                "steps": [
                    {"op": "move", "cubes": {"colors": ["green"]}, "to": "left", "bind": "g"},
                    goal_step({"kind": "sorted", "colors": ["red"]}),
                    {"op": "return", "ref": "g", "to": "green plane"},
                ]
            },
            "across a goal step",
        ),
        (
            {"steps": [goal_step({"kind": "stack", "at": "red plane", "cubes": ["red"] * 7})]},
            "at most 6",
        ),
        ({"steps": [goal_step({"kind": "pyramid"})]}, "unknown 'pyramid'"),
        ({"steps": [goal_step()]}, "non-empty list"),
    ],
)
def test_bad_goal_programs_are_refused_with_a_reason(program: dict[str, Any], words: str) -> None:
    result = compile_json(program, state_of(SCENE))
    assert not result.ok
    assert words in (result.reason or "")
    assert "warning" in result.plan


def test_a_goal_plan_runs_on_the_cell_as_predicted(make_executor) -> None:
    scene = {"seed": 3, "cubes": {"center": ["red", "green"], "blue plane": ["blue", "red"]}}
    state = state_of(scene)
    program = {
        "steps": [goal_step({"kind": "stack", "at": "blue plane", "cubes": ["red", "green"]})]
    }
    result = compile_json(program, state)
    assert result.ok, result.reason
    record = make_executor(scene_from_dict(scene)).execute(result.plan)
    assert record["status"] == "succeeded", record["message"]
    assert record["final"]["blue plane"] == ["red", "green"]
    assert record["final"] == result.predicted.final()


def test_goal_steps_and_procedural_steps_are_planned_part_by_part() -> None:
    # a sort, then a goal planned from the sorted scene, then a move from the goal's end
    program = {
        "steps": [
            {"op": "sort"},
            goal_step({"kind": "contents", "at": "blue plane", "cubes": []}),
            {"op": "move", "cubes": {"colors": ["red"], "from": ["red plane"]}, "to": "center"},
        ]
    }
    state = state_of(SCENE)
    result = compile_json(program, state)
    assert result.ok, result.reason
    verdict = validate_plan(result.plan, state)
    assert verdict.ok and verdict.predicted is not None
    final = verdict.predicted.final()
    assert final["blue plane"] == [] and final["red plane"] == ["red"]
    assert final["green plane"] == ["green"]
    steps = [t.step for t in result.transfers]
    assert steps == sorted(steps) and steps[-1] == "3"  # the parts in the program's order
