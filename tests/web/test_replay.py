"""A replay rebuilt from a run record's events (no cell, no Redis), and the blackboard
panel's lines from a blackboard."""

from __future__ import annotations

from langrobot.web.board import board_summary, running_step
from langrobot.web.replay import replay_of, state_after

PLAN = {
    "children": [
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "any"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
    ]
}
SCENE = {
    "seed": 0,
    "cubes": {"center": ["red", "red", "green", "blue"], "right": ["green", "blue"]},
}


def _started(step: int, behaviour: str, t: float) -> dict:
    return {
        "type": "step_started",
        "step": step,
        "behaviour": behaviour,
        "params": {},
        "sim_time": t,
    }


def _ended(step: int, behaviour: str, t: float, status: str) -> dict:
    return {
        "type": "step_ended",
        "step": step,
        "behaviour": behaviour,
        "status": status,
        "sim_time": t,
    }


def test_a_stopped_run_replays_to_the_stop():
    record = {
        "status": "failed",
        "message": "stopped during step 2 PickUpCube",
        "scene": SCENE,
        "plan": PLAN,
        "execution": {"failure_reason": "stopped"},
        "events": [
            _started(1, "TargetedSearch", 10.0),
            {"type": "scan", "step": 1, "detected": 8},
            {"type": "tick", "n": 3},  # no frame of its own
            _ended(1, "TargetedSearch", 12.5, "success"),
            _started(2, "PickUpCube", 12.5),
            _ended(2, "PickUpCube", 13.0, "halted"),
            {"type": "halted", "reason": "stopped", "step": 2},
        ],
    }
    replay = replay_of(record)
    frames = replay["frames"]
    assert len(frames) == 1 + 6 + 1  # the start, one per shown event, the end
    assert [f["t"] for f in frames] == [0.0, 0.0, 0.0, 2.5, 2.5, 3.0, 3.0, 3.0]
    assert [n["status"] for n in frames[1]["nodes"]] == ["RUNNING", "RUNNING", "idle", "idle"]
    assert frames[3]["text"] == "step 1 TargetedSearch() succeeded in 2.5 s"
    assert frames[3]["board"]["detection"].startswith("green-")  # the search's cube
    assert [n["status"] for n in frames[-1]["nodes"]] == ["STOPPED", "SUCCESS", "STOPPED", "idle"]
    assert frames[-1]["text"] == "the run failed: stopped during step 2 PickUpCube"
    assert [f["picture"] for f in frames] == [0, 0, 0, 1, 1, None, None, None]
    assert replay["pictures"] is True


def test_a_rejected_run_has_only_its_start_and_end():
    replay = replay_of({"status": "rejected", "message": "refused: no", "plan": {"warning": "x"}})
    assert [f["text"] for f in replay["frames"]] == [
        "before the first tick",
        "the run rejected: refused: no",
    ]
    assert replay["pictures"] is False
    assert replay["frames"][-1]["nodes"] == [{"name": "plan", "status": "FAILURE"}]


def test_the_state_after_some_steps_follows_the_plan():
    record = {"scene": SCENE, "plan": PLAN}
    assert state_after(record, 2).held is not None
    after = state_after(record, 3)
    assert after.held is None
    assert after.final()["red plane"] == ["green"]
    assert state_after({"plan": PLAN}, 1) is None  # no start scene, no state


def test_the_blackboard_panel_lines():
    bb = {
        "picked_up": True,
        "pickup_history": [{"cube": "green-1", "color": "green", "from": "center"}],
        "current_color_pos": ["green", [0.41234, -0.1, 0.02]],
        "current_color_source": "surface",
        "stack_target_loc": "blue plane",
        "stack_target_color": "red",
    }
    tree = {
        "nodes": [
            {"name": "plan", "status": "RUNNING"},
            {"name": "3 PlaceCube(target_loc=red plane)", "status": "RUNNING"},
        ]
    }
    assert board_summary(bb, running_step(tree)) == {
        "held": "green-1 (green) from center",
        "target": "red plane",
        "detection": "green at (0.41, -0.10, 0.02) on the surface",
    }
    assert board_summary(bb)["target"] == "blue plane, next: red"
    assert board_summary({}) == {"held": None, "target": None, "detection": None}
