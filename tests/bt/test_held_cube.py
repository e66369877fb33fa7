"""A cube left on the suction cup by a stop: seen by planners, reported, put down first."""

from __future__ import annotations

import pytest

from langrobot.bt.executor import SimExecutor
from langrobot.bt.record import finals_agree
from langrobot.planning.compiling.compiler import compile_program
from langrobot.planning.program import ProgramError, TaskProgram
from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import ExecutionHooks
from langrobot.world import effects
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState
from plan_snippets import SCAN, move, plan


def stop_after_the_pick() -> ExecutionHooks:
    """Hooks that stop the run as soon as a PickUpCube has succeeded (the cube stays held)."""
    picked: list[bool] = []

    def on_event(event) -> None:
        if event["type"] == "step_ended" and event["behaviour"] == "PickUpCube":
            picked.append(event["status"] == "success")

    return ExecutionHooks(on_event=on_event, should_stop=lambda: any(picked))


def leave_green_held(make_executor) -> SimExecutor:
    ex = make_executor()
    record = ex.execute(
        plan(SCAN, move("green", "right", "red plane")), hooks=stop_after_the_pick()
    )
    assert record["execution"]["failure_reason"] == "stopped"
    assert record["execution"]["holding"] == "green-2" and ex.cell.holding()
    return ex


def test_after_a_stop_the_scene_map_shows_the_held_cube_and_a_sort_puts_it_down_first(
    make_executor,
):
    ex = leave_green_held(make_executor)
    scene_map = ex.scene_map()
    assert scene_map["held_cube"] == {"id": "green-2", "color": "green", "picked_from": "right"}
    result = RulesPlanner(DEFAULT_SCENE).plan("Sort all cubes by color", scene_map)
    steps = result.plan["children"]
    assert steps[:2] == [
        {"behaviour": "ScanSearchArea"},
        {"behaviour": "PlaceCube", "target_loc": "green plane"},
    ]
    assert sum(s["behaviour"] == "PickUpCube" for s in steps) == 5  # the other five cubes
    record = ex.execute(result.plan, instruction="Sort all cubes by color", planning=result)
    assert record["status"] == "succeeded", record["message"]
    assert finals_agree(record["final"], record["validation"]["predicted_final"])
    assert record["final"]["green plane"] == ["green", "green"]
    assert record["execution"]["holding"] is None and not ex.cell.holding()
    assert ex.scene_map()["held_cube"] is None


def test_an_executor_that_starts_with_a_cube_on_the_cup_reports_it(make_executor, cell, caplog):
    leave_green_held(make_executor)  # on the module's cell, which still holds the cube
    with caplog.at_level("WARNING", logger="langrobot.bt.executor"):
        ex = SimExecutor(DEFAULT_SCENE, cell=cell)
    assert "starts with a cube on the suction cup: green-2 (green)" in caplog.text
    assert ex.held_at_start["cube"] == "green-2"
    assert ex.scene_map()["held_cube"]["id"] == "green-2"
    program = TaskProgram.from_dict({"steps": [{"op": "place_held", "to": "storage area"}]})
    compiled = compile_program(program, ex.memory.state)
    assert compiled.ok and compiled.plan["children"] == [
        {"behaviour": "ScanSearchArea"},
        {"behaviour": "PlaceCube", "target_loc": "storage area"},
    ]
    record = ex.execute(compiled.plan)
    assert record["status"] == "succeeded", record["message"]
    assert record["execution"]["held_at_start"] == "green-2"
    assert any(e["type"] == "held_at_start" for e in record["events"])
    assert record["final"]["storage area"] == ["green"]
    assert record["moves"] == [
        {"cube": "green-2", "color": "green", "from": "right", "to": "storage area"}
    ]
    again = ex.execute(plan(SCAN))
    assert again["execution"]["held_at_start"] is None


def held_state(color: str = "green", zone: str = "right") -> WorldState:
    state = WorldState.from_scene(DEFAULT_SCENE)
    effects.targeted_search(state, color, zone)
    effects.pick(state)
    return state


def test_a_program_that_does_not_name_the_held_cube_puts_it_back_where_it_came_from():
    program = TaskProgram.from_dict(
        {"steps": [{"op": "move", "count": 1, "cubes": {"colors": ["red"]}, "to": "blue plane"}]}
    )
    compiled = compile_program(program, held_state())
    assert compiled.ok, compiled.reason
    assert compiled.plan["children"][1] == {"behaviour": "PlaceCube", "target_loc": "right"}
    # putting it back is not a move: the only move is the one asked for
    assert [
        (m.color.value, m.source.value, m.destination.value) for m in compiled.predicted.moves
    ] == [("red", "center", "blue plane")]
    assert compiled.transfers[0].cube == "green-2" and compiled.transfers[0].zone is None


def test_place_held_needs_a_held_cube_and_comes_first():
    program = TaskProgram.from_dict({"steps": [{"op": "place_held", "to": "matching"}]})
    refused = compile_program(program, WorldState.from_scene(DEFAULT_SCENE))
    assert not refused.ok and "the tool holds no cube" in refused.reason
    compiled = compile_program(program, held_state("blue", "center"))
    assert compiled.plan["children"][1] == {"behaviour": "PlaceCube", "target_loc": "blue plane"}
    with pytest.raises(ProgramError, match="place_held can only be the first step"):
        TaskProgram.from_dict({"steps": [{"op": "sort"}, {"op": "place_held", "to": "left"}]})
    with pytest.raises(ProgramError, match="place_held needs 'to'"):
        TaskProgram.from_dict({"steps": [{"op": "place_held"}]})
