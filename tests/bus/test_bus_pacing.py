"""The cell's pace through Redis (``P pace``): an executor starts it, a dashboard changes
it, a paused run waits for the resume and still obeys a stop. The pacer's wall clock is
replaced (no real sleep): the test acts from inside its waits."""

from __future__ import annotations

import pytest
from bus_support import move_plan

from langrobot.bt import pacing
from langrobot.bus import client
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.planner_service import PlannerService
from langrobot.runtime import Pace


@pytest.fixture
def fake_wall(monkeypatch):
    state = {"now": 0.0, "sleeps": 0, "act": None}

    def sleep(seconds: float) -> None:
        state["now"] += seconds
        state["sleeps"] += 1
        if state["act"] is not None:
            state["act"]()

    monkeypatch.setattr(pacing, "wall_clock", lambda: state["now"])
    monkeypatch.setattr(pacing, "wall_sleep", sleep)
    return state


def _services(conn, make_planner, make_executor, pace=None):
    planner = PlannerService(conn, make_planner(), block_ms=0)
    executor = ExecutorService(
        conn, make_executor(), block_ms=0, json_channel=None, lock_wait_s=0, pace=pace
    )
    executor.start()
    return planner, executor


def test_an_executor_starts_the_cell_at_its_pace(conn, make_planner, make_executor):
    client.set_pace(conn, Pace(paused=True))  # left by an earlier session
    _, executor = _services(conn, make_planner, make_executor, pace=Pace(speed=2.0))
    assert client.pace(conn) == Pace(speed=2.0)
    executor.close()


def test_a_paused_run_waits_for_the_resume(conn, make_planner, make_executor, fake_wall):
    planner, executor = _services(conn, make_planner, make_executor)
    client.set_pace(conn, Pace(speed=1.0, paused=True))
    job = client.submit_plan(conn, move_plan(("green", "red")))
    planner.run_once()
    seen: dict = {}

    def resume_once_the_tree_is_seen() -> None:
        tree = client.tree(conn)
        if "tree" not in seen and tree and tree.get("id") == job:
            seen.update(tree=tree, current=client.current(conn), now=fake_wall["now"])
            client.set_pace(conn, Pace(speed=10.0))

    fake_wall["act"] = resume_once_the_tree_is_seen
    assert executor.run_once() == 1
    record = client.get_record(conn, job)
    assert record["status"] == "succeeded"
    assert seen["current"] == job
    assert seen["tree"]["tick"] == 1  # the tree stood at its first tick while paused
    assert "RUNNING" in [n["status"] for n in seen["tree"]["nodes"][1:]]
    assert fake_wall["now"] > seen["now"]  # and went on, paced, after the resume
    assert client.pace(conn) == Pace(speed=10.0)
    executor.close()


def test_stop_during_a_pause(conn, make_planner, make_executor, fake_wall):
    planner, executor = _services(conn, make_planner, make_executor)
    client.set_pace(conn, Pace(paused=True))
    job = client.submit_plan(conn, move_plan(("green", "red")))
    planner.run_once()

    def stop_later() -> None:
        if fake_wall["sleeps"] == 20:
            client.request_stop(conn, job)

    fake_wall["act"] = stop_later
    assert executor.run_once() == 1
    record = client.get_record(conn, job)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "stopped"
    assert record["execution"]["ticks"] == 1
    assert record["moves"] == []
    executor.close()
