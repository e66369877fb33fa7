"""Poison messages: no payload crashes or stalls a service (issue 9 item 1).

Every bad message is acknowledged and answered with a ``rejected`` record that says
why; one whose handling crashed a consumer too often goes to the dead-letter stream.
The services here are the real ones (rules planner, MuJoCo executor), driven with
``run_once()``, and as processes (``langrobot executor`` / ``planner``).
"""

from __future__ import annotations

import json
import subprocess

import pytest
from bus_support import GOOD, langrobot, move_plan, wait_until

from langrobot.bus import client
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.keys import EXECUTOR_GROUP, PLANNER_GROUP
from langrobot.bus.planner_service import PlannerService
from langrobot.bus.service import MAX_DELIVERIES
from record_schema import assert_valid_record

DEEP = "[" * 100_000 + "]" * 100_000
"""A plan nesting 100,000 levels deep (RecursionError for a plain json.loads)."""
BIG_NUMBER = '{"children": [{"behaviour": "ScanSearchArea", "n": ' + "7" * 5000 + "}]}"
"""A 5,000-digit number (ValueError for a plain int())."""
NOT_UTF8 = b'{"children": [{"behaviour": "Scan\xff\xfeSearchArea"}]}'

POISON = [
    (DEEP, "nests 100,000 levels deep; at most 32"),
    (BIG_NUMBER, "number of 5,000 characters; at most 32"),
    (NOT_UTF8, "not valid UTF-8"),
]


@pytest.fixture
def services(make_planner, make_executor):
    def make(conn, **kw):
        planner = PlannerService(conn, make_planner(), block_ms=0)
        executor = ExecutorService(
            conn, make_executor(), block_ms=0, json_channel=None, lock_wait_s=0, **kw
        )
        return planner, executor

    return make


def _queued_clean(conn) -> None:
    k = conn.keys
    assert conn.client.xpending(k.plans, EXECUTOR_GROUP)["pending"] == 0
    assert conn.client.xpending(k.instructions, PLANNER_GROUP)["pending"] == 0
    assert conn.client.xlen(k.plans) == 0 and conn.client.xlen(k.instructions) == 0


def test_poison_plans_queued_with_submit_are_rejected_and_the_queue_moves_on(conn, services):
    planner, executor = services(conn)
    jobs = [client.submit_plan(conn, text) for text, _ in POISON[:2]]
    # bytes that are not UTF-8, written into the queue by another tool
    bad = "by-hand-bytes"
    conn.binary_client.xadd(
        conn.keys.instructions,
        {"id": bad, "kind": "plan", "data": b'{"raw": "' + NOT_UTF8.replace(b'"', b'\\"') + b'"}'},
    )
    good = client.submit(conn, GOOD.format("green", "red"))
    for _ in range(4):
        assert planner.run_once() == 1
        assert executor.run_once() == 1
    for job, (_, words) in zip([*jobs, bad], POISON, strict=True):
        record = client.get_record(conn, job)
        assert record["status"] == "rejected", record["message"]
        assert words in record["message"]
        assert "plan queued with submit --plan refused" in record["message"]
        assert record["moves"] == []
    assert client.get_record(conn, good)["status"] == "succeeded"
    _queued_clean(conn)
    executor.close()


def test_poison_instructions_are_refused_with_the_limit_named(conn, services):
    planner, executor = services(conn)
    long = client.submit(conn, "Pick up the green cube and place it on the red plane. " * 260)
    conn.binary_client.xadd(
        conn.keys.instructions, {"id": "not-utf8", "instruction": b"pick up \xff the cube"}
    )
    for _ in range(2):
        assert planner.run_once() == 1
        assert executor.run_once() == 1
    record = client.get_record(conn, long)
    assert record["status"] == "rejected"
    assert "at most 2,000 are allowed" in record["message"]
    assert len(record["instruction"]) < 5000  # not copied in full into every record
    assert "not valid UTF-8" in client.get_record(conn, "not-utf8")["message"]
    _queued_clean(conn)
    executor.close()


def test_a_message_that_crashed_the_executor_repeatedly_is_dead_lettered(conn, services):
    planner, executor = services(conn)
    executor.start()
    job = client.submit_plan(conn, move_plan(("green", "red")))
    nxt = client.submit_plan(conn, move_plan(("blue", "green")))
    assert planner.run_once() == 1 and planner.run_once() == 1
    # the state MAX_DELIVERIES crashed deliveries leave: delivered to this consumer,
    # never acknowledged, its handling started each time
    entry = conn.client.xreadgroup(EXECUTOR_GROUP, "executor", {conn.keys.plans: ">"}, count=1)
    entry_id = entry[0][1][0][0]
    for _ in range(MAX_DELIVERIES):
        executor._attempt(conn.keys.plans, entry_id)
    executor.close()
    _, restarted = services(conn)
    assert restarted.run_once() == 1
    record = client.get_record(conn, job)
    assert record["status"] == "rejected"
    assert record["execution"]["failure_reason"] == "dead_letter"
    assert "dead-letter stream" in record["message"]
    dead = conn.client.xrange(conn.keys.dead)
    assert len(dead) == 1 and dead[0][1]["id"] == job and dead[0][1]["entry"] == entry_id
    assert not any(e["type"] == "plan_started" for e in client.events(conn, job))  # not run
    assert restarted.run_once() == 1
    assert client.get_record(conn, nxt)["status"] == "succeeded"
    _queued_clean(conn)
    restarted.close()


def test_an_instruction_that_crashed_the_planner_repeatedly_is_dead_lettered(conn, services):
    planner, executor = services(conn)
    job = client.submit(conn, GOOD.format("green", "red"))
    entry = conn.client.xreadgroup(PLANNER_GROUP, "planner", {conn.keys.instructions: ">"})
    entry_id = entry[0][1][0][0]
    for _ in range(MAX_DELIVERIES):
        planner._attempt(conn.keys.instructions, entry_id)
    assert planner.run_once() == 1
    assert executor.run_once() == 1
    record = client.get_record(conn, job)
    assert record["status"] == "rejected" and "dead-letter stream" in record["message"]
    assert record["moves"] == []  # a refusal: nothing moved
    assert conn.client.xrange(conn.keys.dead)[0][1]["stream"] == conn.keys.instructions
    _queued_clean(conn)
    executor.close()


def test_executor_process_survives_poison_on_json_commands_and_submit(
    conn, procs, bus_env, tmp_path
):
    """The real services as processes on a real redis-server: every poison message
    gets its rejected record, and the executor and its listener keep serving."""
    channel = conn.keys.json_channel
    executor = procs.start(langrobot("executor"), bus_env)
    planner = procs.start(langrobot("planner"), bus_env)
    wait_until(
        lambda: dict(conn.client.pubsub_numsub(channel)).get(channel, 0) > 0,
        timeout=60,
        what="the executor to subscribe",
    )
    for text, _ in POISON:
        conn.binary_client.publish(channel, text if isinstance(text, bytes) else text.encode())
    conn.binary_client.publish(channel, b"\xc3\x28 invalid UTF-8 start")
    deep_file = tmp_path / "deep.json"
    deep_file.write_text(DEEP)
    submitted = subprocess.run(
        langrobot("submit", "--json", "--plan", str(deep_file), "--timeout", "60"),
        env=bus_env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert submitted.returncode == 3, submitted.stderr  # rejected
    record = assert_valid_record(json.loads(submitted.stdout))  # submit --json
    assert "nests 100,000 levels deep" in record["message"]
    assert "Traceback" not in submitted.stderr
    wait_until(lambda: len(client.records(conn)) >= 5, timeout=60, what="five records")
    records = client.records(conn)
    published = [r for r in records if r["bus"]["source"] == "json_commands"]
    assert len(published) == 4 and all(r["status"] == "rejected" for r in published)
    for (_, words), record in zip(POISON, published, strict=False):
        assert words in record["message"]
        assert "plan from json_commands refused" in record["message"]
    # still listening and executing
    conn.client.publish(channel, json.dumps(move_plan(("green", "red"))))
    wait_until(lambda: len(client.records(conn)) == 6, timeout=60, what="the good plan's record")
    assert client.records(conn)[-1]["status"] == "succeeded"
    assert executor.poll() is None and planner.poll() is None
    assert "Traceback" not in _stderr_so_far(executor)


def _stderr_so_far(proc) -> str:
    proc.terminate()
    _, err = proc.communicate(timeout=30)
    return err
