"""A planner's question over Redis: the job waits, any client answers, the first answer wins.

The services are the real ones (the rules planner, the MuJoCo executor), driven with
``run_once()``; the commands run as subprocesses (``submit`` also in a pty).
"""

from __future__ import annotations

import json
import subprocess
import threading

import pytest
from bus_support import langrobot

from langrobot.bus import client, questions
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.planner_service import PlannerService
from langrobot.cli.main import ExitCode
from record_schema import assert_valid_record

AMBIGUOUS = "pick up the green cube and place it on the red plane"
"""The README's example: the default scene has two green cubes (green-1 in the center
zone, green-2 in the right zone), so the planner asks which."""


@pytest.fixture
def services(make_planner, make_executor):
    def make(conn):
        planner = PlannerService(conn, make_planner(), block_ms=0)
        executor = ExecutorService(
            conn, make_executor(), block_ms=0, json_channel=None, lock_wait_s=0
        )
        return planner, executor

    return make


def _held(conn, planner) -> tuple[str, dict]:
    job = client.submit(conn, AMBIGUOUS, ask=True)
    assert planner.run_once() == 1
    pending = client.wait_outcome(conn, job, timeout=5)
    assert pending["status"] == "needs_answer"
    return job, pending


def test_question_holds_the_job_and_the_answer_runs_the_choice(conn, services):
    planner, executor = services(conn)
    job, pending = _held(conn, planner)
    labels = [c["label"] for c in pending["question"]["choices"]]
    assert labels == ["green-1, in the center zone", "green-2, in the right zone"]
    assert pending["plan"]["warning"].startswith("instruction unclear or invalid")
    assert conn.client.xlen(conn.keys.plans) == 0  # nothing reached the executor
    assert executor.run_once() == 0
    assert conn.client.hget(conn.keys.job(job), "status") == "needs_answer"

    given = questions.answer(conn, job, 2, client="test")
    assert given["answer"] == 2
    assert planner.run_once() == 1  # the answer is planned in queue order
    assert executor.run_once() == 1
    record = assert_valid_record(client.wait_record(conn, job, timeout=5))
    assert record["status"] == "succeeded"
    assert record["instruction"] == AMBIGUOUS
    assert [(mv["cube"], mv["to"]) for mv in record["moves"]] == [("green-2", "red plane")]
    asked = record["planning"]["asked"]
    assert asked["answer"] == 2
    assert asked["question"] == pending["question"]  # question and choices kept
    assert questions.held(conn, job)["question"] == pending["question"]
    executor.close()


def test_two_answers_the_first_wins(conn, make_conn, services):
    planner, executor = services(conn)
    job, _ = _held(conn, planner)
    other = make_conn("other-client")
    questions.answer(other, job, 1, client="dashboard")
    with pytest.raises(questions.AnswerRefused) as refused:
        questions.answer(conn, job, 2, client="cli")
    message = str(refused.value)
    assert "already answered by dashboard" in message
    assert "choice 1 (green-1, in the center zone)" in message
    assert planner.run_once() == 1 and executor.run_once() == 1
    record = client.wait_record(conn, job, timeout=5)
    assert [mv["cube"] for mv in record["moves"]] == ["green-1"]
    assert record["planning"]["asked"]["answer"] == 1
    assert conn.client.xlen(conn.keys.instructions) == 0  # one answer was queued, and handled
    executor.close()


def test_answers_racing_from_threads_exactly_one_wins(conn, make_conn, services):
    planner, executor = services(conn)
    job, _ = _held(conn, planner)
    conns = [make_conn(f"racer-{i}") for i in range(4)]
    start = threading.Barrier(len(conns))
    won: list[int] = []
    lost: list[str] = []

    def race(i: int) -> None:
        start.wait()
        try:
            questions.answer(conns[i], job, 1 + i % 2, client=f"racer-{i}")
            won.append(i)
        except questions.AnswerRefused as exc:
            lost.append(str(exc))

    threads = [threading.Thread(target=race, args=(i,)) for i in range(len(conns))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(won) == 1 and len(lost) == 3
    assert all("already answered" in m for m in lost)
    assert conn.client.xlen(conn.keys.instructions) == 1
    assert planner.run_once() == 1 and executor.run_once() == 1
    record = client.wait_record(conn, job, timeout=5)
    assert record["planning"]["asked"]["answer"] == 1 + won[0] % 2
    executor.close()


def test_a_bad_choice_number_lists_the_valid_ones_and_the_job_still_waits(conn, services):
    planner, executor = services(conn)
    job, _ = _held(conn, planner)
    with pytest.raises(questions.AnswerRefused) as refused:
        questions.answer(conn, job, 5)
    assert str(refused.value) == (
        f"job {job}: choice 5 is not one of the question's 2 choices (1-2): "
        "1. green-1, in the center zone; 2. green-2, in the right zone"
    )
    assert conn.client.hget(conn.keys.job(job), "status") == "needs_answer"
    assert questions.answered(conn, job) is None
    typed = "pick up the green cube from the right zone and place it on the red plane"
    questions.answer(conn, job, typed)
    assert planner.run_once() == 1 and executor.run_once() == 1
    record = client.wait_record(conn, job, timeout=5)
    assert [mv["cube"] for mv in record["moves"]] == ["green-2"]
    assert record["planning"]["asked"]["answer"] == 0  # typed, not a choice
    assert record["planning"]["asked"]["typed"] == typed
    executor.close()


def test_answering_a_job_that_asked_nothing_is_refused(conn, services):
    planner, executor = services(conn)
    job = client.submit(conn, "pick up one green cube and place it on the red plane", ask=True)
    with pytest.raises(questions.AnswerRefused, match="asked no question"):
        questions.answer(conn, job, 1)
    with pytest.raises(questions.AnswerRefused, match="there is no job 'nope'"):
        questions.answer(conn, "nope", 1)
    assert planner.run_once() == 1 and executor.run_once() == 1
    assert client.wait_record(conn, job, timeout=5)["status"] == "succeeded"
    executor.close()


def test_without_ask_the_question_ends_in_a_rejected_record(conn, services):
    planner, executor = services(conn)
    job = client.submit(conn, AMBIGUOUS)
    assert planner.run_once() == 1 and executor.run_once() == 1
    record = client.wait_outcome(conn, job, timeout=5)
    assert record["status"] == "rejected"
    assert len(record["planning"]["question"]["choices"]) == 2
    executor.close()


def _run(args, env, **kw):
    return subprocess.run(
        langrobot(*args), env=env, capture_output=True, text=True, timeout=120, **kw
    )


def test_submit_and_answer_commands_end_to_end(conn, procs, bus_env):
    procs.start(langrobot("executor"), bus_env)
    procs.start(langrobot("planner"), bus_env)
    asked = _run(["submit", AMBIGUOUS, "--timeout", "90"], bus_env, stdin=subprocess.DEVNULL)
    assert asked.returncode == ExitCode.NEEDS_ANSWER, asked.stderr
    assert asked.stdout.startswith("status: needs_answer: instruction unclear or invalid")
    assert "  2. green-2, in the right zone (say 'pick up the green cube from the right" in (
        asked.stdout
    )
    job = asked.stdout.strip().splitlines()[-1].split()[1].rstrip(";")
    assert f"langrobot answer {job} N" in asked.stdout

    bad = _run(["answer", job, "3"], bus_env)
    assert bad.returncode == ExitCode.USAGE
    assert "choice 3 is not one of the question's 2 choices (1-2): 1. green-1" in bad.stderr

    done = _run(["answer", job, "2", "--json", "--timeout", "90"], bus_env)
    assert done.returncode == ExitCode.OK, done.stderr
    record = assert_valid_record(json.loads(done.stdout))
    assert [(mv["cube"], mv["to"]) for mv in record["moves"]] == [("green-2", "red plane")]
    assert record["planning"]["asked"]["answer"] == 2

    again = _run(["answer", job, "1"], bus_env)
    assert again.returncode == ExitCode.USAGE
    assert "already answered by answer: choice 2 (green-2, in the right zone)" in again.stderr


def test_submit_on_a_terminal_asks_and_runs_the_choice(conn, procs, bus_env):
    pexpect = pytest.importorskip("pexpect")
    procs.start(langrobot("executor"), bus_env)
    procs.start(langrobot("planner"), bus_env)
    cmd = langrobot("submit", AMBIGUOUS, "--timeout", "90")
    child = pexpect.spawn(cmd[0], cmd[1:], env=bus_env, encoding="utf-8", timeout=120)
    try:
        child.expect("question: which cube does 'the green cube' mean")
        child.expect(r"answer 1-2 \(0 or Enter: none\): ")
        child.sendline("1")
        child.expect("status: succeeded")
        child.expect(pexpect.EOF)
    finally:
        child.close()
    assert child.exitstatus == ExitCode.OK, child.before
    (record,) = client.records(conn)
    assert [mv["cube"] for mv in record["moves"]] == ["green-1"]
    assert record["planning"]["asked"]["answer"] == 1
