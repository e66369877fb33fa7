"""Stop within one step whatever the steps; plans longer than the limit are rejected."""

from __future__ import annotations

from langrobot.plans.validator import MAX_PLAN_STEPS
from langrobot.runtime import ExecutionHooks

SCAN = {"behaviour": "ScanSearchArea"}


def test_stop_during_many_zero_time_steps_halts_within_one_step(make_executor):
    ex = make_executor()
    # the arm is home after the first scan, so every later scan takes no simulated
    # time: a Sequence would run all of them within one tick
    plan = {"children": [SCAN] * 400}
    started: list[int] = []
    asked_at: list[int] = []

    def on_event(event):
        if event["type"] == "step_started":
            started.append(event["step"])

    def should_stop() -> bool:
        if len(started) >= 5 and not asked_at:
            asked_at.append(started[-1])
        return bool(asked_at)

    record = ex.execute(plan, hooks=ExecutionHooks(on_event=on_event, should_stop=should_stop))
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "stopped"
    # the step that was running when the stop was asked is the last one that started
    assert max(started) <= asked_at[0] + 1
    assert record["execution"]["failed_step"] == max(started) + 1
    assert "stopped before step" in record["message"]
    assert record["execution"]["bt_steps"] == max(started)


def test_a_plan_at_the_step_limit_is_valid_and_one_step_more_is_rejected(make_executor):
    from langrobot.plans.validator import validate_plan

    ex = make_executor()
    at_limit = validate_plan({"children": [SCAN] * MAX_PLAN_STEPS}, ex.memory.state)
    assert at_limit.ok
    record = ex.execute({"children": [SCAN] * 10_000})
    assert record["status"] == "rejected"
    assert f"at most {MAX_PLAN_STEPS} are allowed" in record["message"]
    assert "10,000 steps" in record["message"]
    assert record["moves"] == []


def test_only_hooks_with_on_tick_watch_the_ticks():
    """An execution without ``on_tick`` (a bench job run directly) gathers no per-tick
    snapshots; with it, every tick is reported (the tests above)."""
    assert not ExecutionHooks().watches_ticks
    assert not ExecutionHooks(on_event=lambda e: None).watches_ticks
    assert ExecutionHooks(on_tick=lambda t: None).watches_ticks


MOVE = {
    "children": [
        {"behaviour": "ScanSearchArea"},
        {"behaviour": "TargetedSearch", "target_color": "green"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
    ]
}


def _statuses(tick):
    return [n["status"] for n in tick["nodes"]]


def test_snapshots_only_when_wanted_and_never_stale(make_executor):
    """Hooks that want no snapshot get ``{"tick": n}`` only, except on the ticks that
    change a node's status and the last one: those carry what a full watch sees then."""
    full: list[dict] = []
    record = make_executor().execute(MOVE, hooks=ExecutionHooks(on_tick=full.append))
    assert record["status"] == "succeeded"
    assert all("blackboard" in t for t in full)

    light: list[dict] = []
    hooks = ExecutionHooks(on_tick=light.append, wants_snapshot=lambda: False)
    again = make_executor().execute(MOVE, hooks=hooks)
    assert again["execution"]["ticks"] == record["execution"]["ticks"] == len(light) == len(full)
    assert [t["tick"] for t in light] == [t["tick"] for t in full]
    sent = [t for t in light if "nodes" in t]
    assert 0 < len(sent) < len(light) // 2
    changed = [
        t["tick"] for i, t in enumerate(full) if i == 0 or _statuses(t) != _statuses(full[i - 1])
    ]
    assert [t["tick"] for t in sent] == changed
    assert light[-1]["tick"] == full[-1]["tick"] and "nodes" in light[-1]
    assert light[-1]["nodes"] == full[-1]["nodes"]
    assert light[-1]["blackboard"].keys() == full[-1]["blackboard"].keys()


def test_a_stop_after_ticks_without_snapshot_sends_the_last_one(make_executor):
    ticks: list[dict] = []

    def should_stop() -> bool:
        return len(ticks) >= 12  # inside the pick, several ticks after the last change

    hooks = ExecutionHooks(
        on_tick=ticks.append, should_stop=should_stop, wants_snapshot=lambda: False
    )
    record = make_executor().execute(MOVE, hooks=hooks)
    assert record["execution"]["failure_reason"] == "stopped"
    assert "nodes" not in ticks[-2]
    assert ticks[-1]["tick"] == ticks[-2]["tick"] == record["execution"]["ticks"]
    assert "blackboard" in ticks[-1]
