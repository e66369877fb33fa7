"""Workers on one Redis: they split a suite, each job runs once, a killed worker's job
is claimed and run by another. Real worker processes, real MuJoCo, real Redis."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest
import yaml

from langrobot.bus.messages import loads
from langrobot.eval.bench.coordinator import BenchOptions, run_bench
from langrobot.eval.bench.queue import BenchKeys

MOVES = [
    ("green", "red"),
    ("blue", "green"),
    ("red", "blue"),
    ("green", "blue"),
    ("blue", "red"),
    ("red", "green"),
]


def _suite_file(tmp_path, tasks) -> str:
    path = tmp_path / "suite.yaml"
    path.write_text(yaml.safe_dump(tasks))
    return str(path)


def _one_move_tasks() -> list[dict]:
    return [
        {
            "id": f"m{i}",
            "text": f"Pick up {c} cube and place it on {p} plane",
            "expect": {"final": {f"{p} plane": [c]}, "moves": 1},
        }
        for i, (c, p) in enumerate(MOVES, start=1)
    ]


def _until(what: str, cond, timeout: float = 90.0) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def _heartbeat(conn, name: str) -> dict | None:
    return loads(conn.client.get(BenchKeys(conn.prefix).worker(name)))


def _results_per_key(conn, run: str) -> dict[str, int]:
    counts: dict[str, int] = {}
    for _id, fields in conn.client.xrange(BenchKeys(conn.prefix).results(run)):
        counts[fields["key"]] = counts.get(fields["key"], 0) + 1
    return counts


def test_two_workers_split_a_suite(conn, start_worker, tmp_path):
    for name in ("wa", "wb"):
        start_worker(name)
    _until("both workers", lambda: _heartbeat(conn, "wa") and _heartbeat(conn, "wb"))
    options = BenchOptions(
        suite=_suite_file(tmp_path, _one_move_tasks()), out=tmp_path / "out", workers=0,
        progress=False,
    )  # fmt: skip
    outcome = run_bench(conn, options, idle_timeout_s=120)
    rows = outcome.summary["runs"]
    assert sorted(r["key"] for r in rows) == [f"m{i}" for i in range(1, 7)]
    assert {r["worker"] for r in rows} == {"wa", "wb"}  # both took a share
    assert all(r["outcome"] == "correct" for r in rows), rows
    # no job ran twice, none was lost: one stored result per key, the stream emptied
    assert _results_per_key(conn, outcome.summary["run"]) == {f"m{i}": 1 for i in range(1, 7)}
    assert conn.client.xlen(BenchKeys(conn.prefix).jobs) == 0
    for i in range(1, 7):
        assert (tmp_path / "out" / f"m{i}.json").exists()


@pytest.mark.parametrize("bus_config", ["embedded"], indirect=True)  # one server kind is enough
def test_killed_worker_loses_nothing(conn, start_worker, tmp_path):
    tasks = [
        {
            "id": "sort",
            "text": "Sort all cubes by color",
            "expect": {
                "final": {
                    "red plane": ["red", "red"],
                    "green plane": ["green", "green"],
                    "blue plane": ["blue", "blue"],
                },
                "moves": 6,
            },
        },
        _one_move_tasks()[0],
    ]
    options = BenchOptions(
        suite=_suite_file(tmp_path, tasks), out=tmp_path / "out", workers=0, progress=False
    )
    first = start_worker("wa")
    _until("worker wa", lambda: _heartbeat(conn, "wa"))
    done: list = []
    bench = threading.Thread(
        target=lambda: done.append(run_bench(conn, options, idle_timeout_s=180)), daemon=True
    )
    bench.start()
    _until("wa running the sort", lambda: (_heartbeat(conn, "wa") or {}).get("job") == "sort")
    os.kill(first.pid, signal.SIGKILL)  # mid-task: no record, the job stays pending at wa
    first.wait()
    second = start_worker("wb")
    bench.join(timeout=300)
    assert done, "the bench did not finish"
    rows = {r["key"]: r for r in done[0].summary["runs"]}
    assert set(rows) == {"sort", "m1"}
    assert rows["sort"]["worker"] == "wb"
    assert rows["sort"]["outcome"] == "correct" and rows["sort"]["moves"] == 6
    assert _results_per_key(conn, done[0].summary["run"]) == {"sort": 1, "m1": 1}
    second.terminate()
    output, _ = second.communicate(timeout=30)
    assert "claimed" in output and "from dead worker wa" in output


def test_a_job_that_kills_every_worker_is_recorded_not_run_again(conn, runner):
    from langrobot.eval.bench.jobs import PlannerKind, make_jobs
    from langrobot.eval.bench.queue import GROUP, BenchWorker, read_results, submit_run
    from langrobot.eval.suite import suite_from_data

    suite = suite_from_data([_one_move_tasks()[0]], "poison")
    jobs = make_jobs(suite, "poison-run", seeds=None, noise_levels=[0.0], planner=PlannerKind.RULES)
    submit_run(conn, "poison-run", jobs, {})
    k = BenchKeys(conn.prefix)
    # three workers took it in turn and died (no heartbeat key is left for any of them)
    ((_, [(entry_id, _fields)]),) = conn.client.xreadgroup(GROUP, "ghost-1", {k.jobs: ">"}, count=1)
    for ghost in ("ghost-2", "ghost-3"):  # idle: as if the last one died a minute ago
        conn.client.xclaim(k.jobs, GROUP, ghost, 0, [entry_id], idle=60_000)
    worker = BenchWorker(conn, runner, name="survivor")
    runs_before = runner.runs
    try:
        assert worker.run_once(block_ms=0) == 1
    finally:
        worker.close()
    assert runner.runs == runs_before  # not run a fourth time
    _, (result,) = read_results(conn, "poison-run", block_ms=0)
    assert result.worker == "survivor"
    assert result.record["status"] == "failed"
    assert result.record["execution"]["failure_reason"] == "error"
    assert "given to 3 workers that all died" in result.record["message"]
    assert conn.client.xlen(k.jobs) == 0


def test_jobs_of_an_abandoned_bench_are_dropped(conn, runner):
    from langrobot.eval.bench.jobs import PlannerKind, make_jobs
    from langrobot.eval.bench.queue import BenchWorker, submit_run
    from langrobot.eval.suite import suite_from_data

    suite = suite_from_data(_one_move_tasks()[:2], "abandoned")
    jobs = make_jobs(suite, "gone-run", seeds=None, noise_levels=[0.0], planner=PlannerKind.RULES)
    submit_run(conn, "gone-run", jobs, {})
    k = BenchKeys(conn.prefix)
    conn.client.delete(k.coordinator("gone-run"))  # the bench was killed: no heartbeat
    worker = BenchWorker(conn, runner, name="w")
    runs_before = runner.runs
    try:
        assert worker.run_once(block_ms=0) == 1
        assert worker.run_once(block_ms=0) == 1
    finally:
        worker.close()
    assert runner.runs == runs_before
    assert conn.client.xlen(k.jobs) == 0
    assert conn.client.xlen(k.results("gone-run")) == 0
