""" "succeeded" is a promise: runs on the real cell whose cubes are disturbed by physics."""

from __future__ import annotations

from langrobot.runtime import ExecutionHooks
from langrobot.world.locations import Plate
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


def knock_after_place(ex, cube: str, where) -> ExecutionHooks:
    """Hooks that move ``cube`` (by the cell's physics) right after the PlaceCube that put it down."""
    done: list[str] = []

    def on_event(event) -> None:
        if event["type"] == "move" and event["cube"] == cube and not done:
            teleport(ex.cell, cube, where(ex.cell))
            done.append(cube)

    return ExecutionHooks(on_event=on_event)


def teleport(cell, cube: str, xyz) -> None:
    adr = cell._cube_qadr[cube]
    cell.data.qpos[adr : adr + 7] = (*xyz, 1.0, 0.0, 0.0, 0.0)
    dof = cell.model.jnt_dofadr[cell.model.joint(f"cube:{cube}").id]
    cell.data.qvel[dof : dof + 6] = 0.0
    cell.idle(1.0)


def beside_red_stack(cell):
    x, y = cell.layout.center_of(Plate.RED)
    return (x - 0.09, y + 0.06, 0.41 + 0.027)


def test_the_check_after_a_place_rebuilds_a_stack_whose_top_fell(make_executor):
    ex = make_executor(SCENE)
    record = ex.execute(STACK_PLAN, hooks=knock_after_place(ex, "green-1", beside_red_stack))
    assert record["status"] == "succeeded", record["message"]
    (rebuild,) = [r for r in record["execution"]["recoveries"] if r["kind"] == "rebuild_stack"]
    assert rebuild["seen"] == ["red"] and rebuild["expected"] == ["red", "green"]
    assert rebuild["color"] == "green" and rebuild["found_at"] == "red plane"
    assert record["final"]["red plane"] == ["red", "green"] and record["loose_cubes"] == []
    checks = [e for e in record["events"] if e["type"] == "place_check"]
    assert [c["ok"] for c in checks] == [True, False, True]
    assert checks[1]["beside"] == [["green"]]


def test_without_recovery_a_failed_check_fails_the_run_and_says_what_it_saw(make_executor):
    ex = make_executor(SCENE, recovery=False)
    record = ex.execute(STACK_PLAN, hooks=knock_after_place(ex, "green-1", beside_red_stack))
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "place_unconfirmed"
    assert record["execution"]["failed_step"] == 7
    assert (
        "the camera sees [red] at red plane where the world model has [red, green]"
        in (record["message"])
    )
    assert "[green] beside it" in record["message"]
    assert "proximity sensor read" in record["message"]


def test_a_placed_cube_lost_from_view_fails_with_the_reason(make_executor):
    ex = make_executor(SCENE)
    record = ex.execute(
        STACK_PLAN, hooks=knock_after_place(ex, "green-1", lambda cell: (0.3, 1.5, 0.2))
    )
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "place_unconfirmed"
    assert "no green cube that fell is in view" in record["message"]
    assert record["loose_cubes"][0]["cube"] == "green-1"
