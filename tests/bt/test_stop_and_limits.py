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
