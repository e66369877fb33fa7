""" "succeeded" is a promise: runs on the real cell whose cubes are disturbed by physics."""

from __future__ import annotations

from langrobot.runtime import ExecutionHooks
from langrobot.world.scene import scene_from_dict
from plan_snippets import SCAN, move, plan

SCENE = scene_from_dict({"seed": 3, "cubes": {"center": ["red", "green", "blue"]}})
STACK_PLAN = plan(SCAN, move("red", "center", "red plane"), move("green", "center", "red plane"))


def shove(cell, cube: str, force=(0.0, 2.0, 0.0)) -> None:
    """Push a cube sideways with the cell's physics (an external bump) and let it settle."""
    body = cell._cube_body[cube]
    cell.data.xfrc_applied[body, :3] = force
    cell.idle(0.2)
    cell.data.xfrc_applied[body, :3] = 0.0
    cell.idle(1.5)


def test_a_stack_knocked_over_after_the_last_step_is_failed_not_succeeded(make_executor):
    ex = make_executor(SCENE)
    knocked = []

    def on_tick(tick) -> None:
        if tick["nodes"][0]["status"] == "SUCCESS" and not knocked:
            shove(ex.cell, "green-1")
            knocked.append(tick["tick"])

    record = ex.execute(STACK_PLAN, hooks=ExecutionHooks(on_tick=on_tick))
    assert knocked
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "result_mismatch"
    assert "red plane has [red], predicted [red, green]" in record["message"]
    assert [c["cube"] for c in record["loose_cubes"]] == ["green-1"]
    assert record["loose_cubes"][0]["reason"] in record["message"]
    assert record["final"]["red plane"] == ["red"]
    assert any(e["type"] == "result_mismatch" for e in record["events"])


def test_an_undisturbed_run_succeeds_with_no_loose_cubes(make_executor):
    ex = make_executor(SCENE)
    record = ex.execute(STACK_PLAN)
    assert record["status"] == "succeeded", record["message"]
    assert record["loose_cubes"] == []
    assert record["final"]["red plane"] == ["red", "green"]
