"""The services driven step by step with run_once() (no threads, no sleeps)."""

from __future__ import annotations

import json
import threading

import pytest
from bus_support import GOOD, LONG_PLAN, move_plan, wait_until

from langrobot.bus import client
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.inprocess import InProcessBus, run_instruction
from langrobot.bus.keys import EXECUTOR_GROUP, PLANNER_GROUP
from langrobot.bus.planner_service import PlannerService
from langrobot.bus.service import executor_idle


@pytest.fixture
def services(make_planner, make_executor):
    """``services(conn)`` -> a planner and an executor service, driven
    by the test with ``run_once()``."""

    def make(conn):
        planner = PlannerService(conn, make_planner(), block_ms=0)
        executor = ExecutorService(
            conn, make_executor(), block_ms=0, json_channel=None, lock_wait_s=0
        )
        return planner, executor

    return make


def test_instruction_is_planned_executed_and_recorded(conn, services):
    planner, executor = services(conn)
    job = client.submit(conn, GOOD.format("green", "red"))
    assert planner.run_once() == 1
    assert planner.run_once() == 0  # waits for the executor (plan-ahead off)
    assert executor.run_once() == 1
    record = client.wait_record(conn, job, timeout=5)
    assert record["status"] == "succeeded"
    assert record["instruction"] == GOOD.format("green", "red")
    assert record["bus"]["id"] == job
    assert record["moves"][0]["to"] == "red plane"
    # readable by any process: scene map, moves, records, blackboard, tree, events
    assert client.scene_map(conn) is not None
    assert [mv["cube"] for mv in client.moves(conn)] == [record["moves"][0]["cube"]]
    assert client.records(conn)[0]["bus"]["id"] == job
    assert client.tree(conn)["id"] == job
    assert client.blackboard(conn)  # mirrored after the last tick
    types = [e["type"] for e in client.events(conn, job)]
    assert types[0] == "plan_started" and types[-1] == "plan_ended"
    assert "step_started" in types and "step_ended" in types
    assert conn.client.hget(conn.keys.job(job), "status") == "succeeded"
    assert executor_idle(conn)
    executor.close()


def test_refusal_produces_rejected_record_and_moves_nothing(conn, services):
    planner, executor = services(conn)
    job = client.submit(conn, "make me a sandwich")
    planner.run_once()
    executor.run_once()
    record = client.get_record(conn, job)
    assert record["status"] == "rejected"
    assert "instruction unclear or invalid" in record["message"]
    assert record["moves"] == []
    assert client.moves(conn) == []
    executor.close()


def test_bad_behaviour_is_rejected(conn, services):
    planner, executor = services(conn)
    job = client.submit_plan(conn, {"children": [{"behaviour": "FlyAway"}]})
    assert planner.run_once() == 1  # forwarded in submission order, unplanned
    executor.run_once()
    record = client.get_record(conn, job)
    assert record["status"] == "rejected"
    assert "FlyAway" in record["message"]
    executor.close()


def plan_starts(conn, job):
    return sum(1 for e in client.events(conn, job) if e["type"] == "plan_started")


def test_a_plan_is_never_executed_twice(conn, services):
    planner, executor = services(conn)
    job = client.submit_plan(conn, move_plan(("green", "red")))
    planner.run_once()
    executor.run_once()
    moves = client.moves(conn)
    assert len(moves) == 1
    # the same plan delivered again (e.g. re-queued by hand or a duplicate)
    conn.client.xadd(
        conn.keys.plans, {"id": job, "source": "plan", "data": json.dumps({"raw": "{}"})}
    )
    executor.run_once()
    assert plan_starts(conn, job) == 1
    assert client.moves(conn) == moves
    assert len(client.records(conn)) == 1
    assert conn.client.xpending(conn.keys.plans, EXECUTOR_GROUP)["pending"] == 0
    executor.close()


def test_pending_plan_with_running_marker_is_reported_interrupted(conn, services):
    """What a restarted executor finds after being killed mid-plan (see also the
    SIGKILL test in test_bus_processes.py)."""
    planner, first = services(conn)
    first.start()
    job = client.submit_plan(conn, move_plan(("green", "red")))
    nxt = client.submit_plan(conn, move_plan(("blue", "green")))
    assert planner.run_once() == 1 and planner.run_once() == 1  # plans are not held back
    # deliver the plan to the first executor and mark it running, then "die"
    conn.client.xreadgroup(EXECUTOR_GROUP, "executor", {conn.keys.plans: ">"}, count=1)
    conn.client.set(conn.keys.running(job), json.dumps({"executor": "executor", "pid": 1}))
    first.close()
    _, second = services(conn)
    assert second.run_once() == 1
    record = client.get_record(conn, job)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "interrupted"
    assert record["final"] is None and record["moves"] is None
    assert plan_starts(conn, job) == 0  # not executed again
    assert second.run_once() == 1
    assert client.get_record(conn, nxt)["status"] == "succeeded"
    second.close()


def test_stop_halts_the_running_plan_at_the_next_step(conn, services):
    planner, executor = services(conn)
    job = client.submit_plan(conn, LONG_PLAN)
    planner.run_once()
    done = threading.Event()
    t = threading.Thread(target=lambda: (executor.run_once(), done.set()))
    t.start()
    wait_until(lambda: client.current(conn) == job, what="the plan to start")
    assert client.request_stop(conn) == job
    record = client.wait_record(conn, job, timeout=10)
    t.join(10)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "stopped"
    assert client.current(conn) is None
    assert client.request_stop(conn) is None  # nothing running now
    executor.close()


def test_the_event_given_to_stop_when_halts_a_plan_driven_by_run_once(conn, services):
    planner, executor = services(conn)
    stop = threading.Event()
    executor.stop_when(stop)
    assert not executor.stopping
    job = client.submit_plan(conn, LONG_PLAN)
    planner.run_once()
    t = threading.Thread(target=executor.run_once)
    t.start()
    wait_until(lambda: client.current(conn) == job, what="the plan to start")
    stop.set()
    assert executor.stopping
    record = client.wait_record(conn, job, timeout=10)
    t.join(10)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "stopped"
    executor.close()


def test_json_commands_message_is_validated_and_executed(conn, services):
    _, executor = services(conn)
    bridge_exec = ExecutorService(conn, executor.executor, json_channel="json_commands")
    good = bridge_exec.bridge.handle(json.dumps(move_plan(("green", "red"))))
    fenced = bridge_exec.bridge.handle(f"```json\n{json.dumps(move_plan(('blue', 'green')))}\n```")
    bad_json = bridge_exec.bridge.handle("{not json")
    bad_skill = bridge_exec.bridge.handle(json.dumps({"children": [{"behaviour": "Teleport"}]}))
    for _ in range(4):
        executor.run_once()
    assert client.get_record(conn, good)["status"] == "succeeded"
    assert client.get_record(conn, fenced)["status"] == "succeeded"  # an LLM's code fence
    for job, word in ((bad_json, "not valid JSON"), (bad_skill, "Teleport")):
        record = client.get_record(conn, job)
        assert record["status"] == "rejected"
        assert word in record["message"]
        assert record["moves"] == []
    executor.close()


def test_planner_waits_for_executor_unless_plan_ahead(conn, services, make_planner):
    planner, executor = services(conn)
    ahead = PlannerService(conn, make_planner(), name="ahead", block_ms=0, plan_ahead=True)
    a = client.submit(conn, GOOD.format("red", "blue"))
    b = client.submit(conn, GOOD.format("green", "blue"))
    assert planner.run_once() == 1
    assert planner.run_once() == 0  # b waits until a has run: it is planned on a's result
    assert executor.run_once() == 1
    assert planner.run_once() == 1 and executor.run_once() == 1
    assert client.get_record(conn, a)["status"] == "succeeded"
    assert client.get_record(conn, b)["status"] == "succeeded"
    c = client.submit(conn, GOOD.format("red", "green"))
    d = client.submit(conn, GOOD.format("blue", "red"))
    assert ahead.run_once() == 1 and ahead.run_once() == 1  # both before either runs
    assert executor.run_once() == 1 and executor.run_once() == 1
    assert [r["bus"]["id"] for r in client.records(conn)] == [a, b, c, d]
    executor.close()


def test_second_executor_on_the_same_cell_is_refused(conn, services):
    from langrobot.errors import BusError

    _, first = services(conn)
    first.start()
    _, second = services(conn)
    second.lock_wait_s = 0
    with pytest.raises(BusError, match="owns the cell"):
        second.start()
    first.close()
    second.start()
    second.close()


def test_instruction_of_a_crashed_planner_is_planned_again(conn, services):
    planner, executor = services(conn)
    job = client.submit(conn, GOOD.format("green", "blue"))
    # a planner read it and died before publishing
    conn.client.xreadgroup(PLANNER_GROUP, "planner", {conn.keys.instructions: ">"}, count=1)
    assert client.get_record(conn, job) is None
    assert planner.run_once() == 1  # a new planner with the same name re-reads its pending entry
    assert executor.run_once() == 1
    rec = client.get_record(conn, job)
    assert rec["status"] == "succeeded", (rec["message"], rec["execution"])
    assert conn.client.xpending(conn.keys.instructions, PLANNER_GROUP)["pending"] == 0
    executor.close()


def test_in_process_runner_goes_through_the_streams(conn, make_planner, make_executor):
    record = run_instruction(
        conn, make_planner(), make_executor(), GOOD.format("red", "green"), timeout=30
    )
    assert record["status"] == "succeeded", record["message"]
    job = record["bus"]["id"]
    assert conn.client.hget(conn.keys.job(job), "status") == "succeeded"
    assert [r["bus"]["id"] for r in client.records(conn)] == [job]
    # it went through the stream (handled entries are deleted from it)
    assert conn.client.xinfo_stream(conn.keys.instructions)["last-generated-id"] != "0-0"
    assert conn.client.xlen(conn.keys.instructions) == 0
    assert conn.client.get(conn.keys.executor_lock) is None  # released at the end
    with InProcessBus(conn, make_planner(), make_executor()) as bus:
        a, b = bus.submit(GOOD.format("red", "blue")), bus.submit("nonsense")
        assert bus.wait(a, 30)["status"] == "succeeded"
        assert bus.wait(b, 30)["status"] == "rejected"


def test_embedded_server_going_away_is_restarted_and_nothing_is_lost(
    own_embedded_dir, make_planner, make_executor
):
    from langrobot.bus.connection import BusConfig, Connection

    conn = Connection(BusConfig(redis_dir=str(own_embedded_dir), prefix="gone:")).open()
    with InProcessBus(conn, make_planner(), make_executor(), executor_thread=True) as bus:
        first = bus.run(GOOD.format("green", "red"), timeout=30)
        assert first["status"] == "succeeded"
        queued = client.submit(conn, GOOD.format("blue", "green"))
        conn.embedded.shutdown()  # e.g. someone stopped it; its data is on disk
        later = client.submit(conn, GOOD.format("red", "blue"))  # restarts it
        assert bus.wait(queued, 30)["status"] == "succeeded"
        assert bus.wait(later, 30)["status"] == "succeeded"
        assert client.get_record(conn, first["bus"]["id"])["status"] == "succeeded"
    conn.close()


def test_garbage_written_to_the_plans_stream_is_rejected_not_fatal(conn, services):
    _, executor = services(conn)
    executor.start()
    conn.client.xadd(conn.keys.plans, {"id": "by-hand", "data": "{oops"})
    assert executor.run_once() == 1
    record = client.get_record(conn, "by-hand")
    assert record["status"] == "rejected" and "not valid JSON" in record["message"]
    executor.close()


def test_jobs_run_in_submission_order_whatever_their_kind(conn, services):
    planner, executor = services(conn)
    first = client.submit(conn, GOOD.format("green", "red"))
    second = client.submit(conn, GOOD.format("blue", "green"))
    plan = client.submit_plan(conn, move_plan(("red", "blue")))
    last = client.submit(conn, GOOD.format("green", "blue"))
    scenes_planned_on = []
    while len(client.records(conn)) < 4:
        if planner.run_once():
            scenes_planned_on.append(len(client.records(conn)))
        executor.run_once()
    assert [r["bus"]["id"] for r in client.records(conn)] == [first, second, plan, last]
    # each job was planned (or forwarded) only once every job before it had its record
    assert scenes_planned_on == [0, 1, 2, 3]
    assert all(r["status"] == "succeeded" for r in client.records(conn))
    executor.close()


def test_a_json_commands_plan_waits_behind_instructions_queued_before_it(conn, services):
    planner, executor = services(conn)
    bridge = ExecutorService(conn, executor.executor, json_channel="json_commands").bridge
    assert planner.run_once() == 0  # a planner serves the prefix (its heartbeat)
    first = client.submit(conn, GOOD.format("green", "red"))
    second = client.submit(conn, GOOD.format("blue", "green"))
    published = bridge.handle(json.dumps(move_plan(("red", "blue"))))
    scenes_planned_on = []
    while len(client.records(conn)) < 3:
        if planner.run_once():
            scenes_planned_on.append(len(client.records(conn)))
        executor.run_once()
    records = client.records(conn)
    assert [r["bus"]["id"] for r in records] == [first, second, published]
    assert scenes_planned_on == [0, 1, 2]
    assert records[2]["bus"]["source"] == "json_commands"
    assert all(r["status"] == "succeeded" for r in records)
    executor.close()


def test_closing_the_in_process_bus_does_not_wait_for_a_blocked_read(
    conn, make_planner, make_executor
):
    bus = InProcessBus(conn, make_planner(), make_executor(), block_ms=60_000)
    wait_until(
        lambda: any(
            "b" in (c.get("flags") or "") and c.get("name") == conn.client_name
            for c in conn.client.client_list()
        ),
        what="the planner loop to block in its read",
    )
    bus.close(timeout=10)  # without waking it, the loop would sleep on for a minute
    assert not any(t.is_alive() for t in bus._threads)
