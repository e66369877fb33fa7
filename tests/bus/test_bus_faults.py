"""Fault injection: the executor process is killed (SIGKILL) at random moments while
a queue of jobs runs, and restarted each time (issue 9).

Every job must end exactly once with a record: ``succeeded``, or ``failed`` with
the reason ``interrupted`` for the one that was running when the process died.
None is lost, none runs twice. The moments are random (seeded, so a failure can be
replayed with ``LANGROBOT_FAULT_SEED``) and chosen by the events of the running
job (after its k-th step started), not by sleeping.
"""

from __future__ import annotations

import os
import random
import signal
from collections import Counter

import pytest
from bus_support import langrobot, wait_until

from langrobot.bus import client

ROUND_TRIP = "Pick up green cube and place it on red plane, then move it to a random spot"
"""An instruction that can be planned in every state the queue leaves (a green cube is
always on the surface), so that each job can succeed."""
ROUND_TRIP_PLAN = {
    "children": [
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "any"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "stack"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "random"},
    ]
}
"""The same as a hand-written plan (a restarted executor starts from the scene file, so
every job must be possible from there and from what the jobs before it left)."""
JOBS = 10
KILLS = 4


def _started_steps(conn, job: str) -> int:
    return sum(1 for e in client.events(conn, job) if e["type"] == "step_started")


def test_sigkill_at_random_moments_loses_nothing_and_runs_nothing_twice(
    conn, procs, bus_env, bus_config
):
    if bus_config.url is not None:
        pytest.skip("one Redis is enough for this test: it is about the executor process")
    rng = random.Random(int(os.environ.get("LANGROBOT_FAULT_SEED", "9")))
    executor = procs.start(langrobot("executor", "--no-json-commands"), bus_env)
    procs.start(langrobot("planner"), bus_env)
    jobs = [
        client.submit(conn, ROUND_TRIP) if i % 2 else client.submit_plan(conn, ROUND_TRIP_PLAN)
        for i in range(JOBS)
    ]
    killed_during: list[str] = []
    for _ in range(KILLS):
        # a job that is running now, after a random number of its steps have started
        target = wait_until(
            lambda: (job := client.current(conn)) and job not in killed_during and job,
            timeout=120,
            what="a job to run",
        )
        steps = rng.randint(1, 6)
        wait_until(
            lambda t=target, n=steps: _started_steps(conn, t) >= n or client.current(conn) != t,
            timeout=120,
            what=f"step {steps} of {target}",
        )
        executor.send_signal(signal.SIGKILL)
        executor.wait(30)
        killed_during.append(target)
        executor = procs.start(langrobot("executor", "--no-json-commands"), bus_env)

    records = {job: client.wait_record(conn, job, timeout=180) for job in jobs}
    statuses = Counter(
        (r["status"], (r.get("execution") or {}).get("failure_reason")) for r in records.values()
    )
    assert set(statuses) <= {("succeeded", None), ("failed", "interrupted")}, statuses
    interrupted = [j for j, r in records.items() if r["status"] == "failed"]
    assert 1 <= len(interrupted) <= KILLS
    assert set(interrupted) <= set(killed_during)  # only a job running at a kill
    for job in interrupted:
        assert records[job]["final"] is None and records[job]["moves"] is None
    # exactly once: one record each, one start each, in submission order
    stored = [r["bus"]["id"] for r in client.records(conn)]
    assert stored == jobs
    assert Counter(e["id"] for e in client.events(conn) if e["type"] == "plan_started") == {
        job: 1 for job in jobs
    }
    k = conn.keys
    assert conn.client.xlen(k.plans) == 0 and conn.client.xlen(k.instructions) == 0
    assert not conn.client.exists(k.current) and conn.client.xlen(k.dead) == 0
