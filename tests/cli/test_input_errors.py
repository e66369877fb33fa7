"""Bad input on the command line: a clear error and the documented exit code, never a
traceback (issue 9 items 7 and 8). The commands run as real processes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from langrobot.bus.connection import BusConfig, Connection
from langrobot.bus.executor_service import ExecutorService
from langrobot.cli.common import ExitCode
from langrobot.pipeline import default_executor

SRC = Path(__file__).resolve().parents[2] / "src"
GOOD = "Pick up green cube and place it on red plane"


@pytest.fixture
def env(tmp_path) -> dict[str, str]:
    """The environment of the commands: a private embedded Redis in a temp dir."""
    e = dict(os.environ)
    e.pop("LANGROBOT_REDIS_URL", None)
    e["LANGROBOT_REDIS_DIR"] = str(tmp_path / "redis")
    e["PYTHONPATH"] = os.pathsep.join(p for p in (str(SRC), e.get("PYTHONPATH", "")) if p)
    e.setdefault("MUJOCO_GL", "egl")
    return e


def langrobot(env, *args: str | bytes) -> subprocess.CompletedProcess:
    cmd: list[str | bytes] = [sys.executable, "-m", "langrobot.cli.main", *args]
    done = subprocess.run(cmd, env=env, capture_output=True, timeout=300)
    done.stdout_text = done.stdout.decode("utf-8", "replace")  # type: ignore[attr-defined]
    done.stderr_text = done.stderr.decode("utf-8", "replace")  # type: ignore[attr-defined]
    assert "Traceback" not in done.stderr_text, done.stderr_text
    return done


def no_server_left(env) -> bool:
    from langrobot.bus.connection import EmbeddedServer

    return not EmbeddedServer(env["LANGROBOT_REDIS_DIR"]).is_running()


def test_execute_a_deeply_nested_plan_file(env, tmp_path):
    plan = tmp_path / "deep.json"
    plan.write_text("[" * 100_000 + "]" * 100_000)
    done = langrobot(env, "execute", str(plan))
    assert done.returncode == ExitCode.USAGE
    assert "nests 100,000 levels deep; at most 32 levels are allowed" in done.stderr_text


def test_execute_a_plan_file_that_is_not_utf8(env, tmp_path):
    plan = tmp_path / "latin1.json"
    plan.write_bytes(b'{"children": [{"behaviour": "Scan\xe9"}]}')
    done = langrobot(env, "execute", str(plan))
    assert done.returncode == ExitCode.USAGE
    assert "not valid UTF-8 (byte 0xe9 at offset 33)" in done.stderr_text


def test_run_with_a_scene_file_that_is_not_utf8(env, tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_bytes(b"cubes:\n  center: [red, gr\xfcn]\n")
    done = langrobot(env, "run", "--scene", str(scene), GOOD)
    assert done.returncode == ExitCode.USAGE
    assert "is not valid UTF-8 (byte 0xfc" in done.stderr_text
    assert no_server_left(env)


@pytest.mark.parametrize("command", ["run", "submit", "plan"])
def test_an_instruction_that_is_not_utf8(env, command):
    done = langrobot(env, command, b"pick up the gr\xfcn cube")
    assert done.returncode == ExitCode.USAGE
    assert "the instruction is not valid UTF-8" in done.stderr_text
    assert no_server_left(env)


@pytest.mark.parametrize("command", ["run", "submit"])
def test_a_14_kb_instruction_is_refused_first(env, command):
    text = "Pick up the green cube and place it on the red plane. " * 260
    assert len(text.encode()) > 14_000
    done = langrobot(env, command, "-v", text)
    assert done.returncode == ExitCode.USAGE
    assert "the instruction has 14,040 characters; at most 2,000 are allowed" in done.stderr_text
    assert "RecursionError" not in done.stderr_text
    assert no_server_left(env)  # refused before Redis was started


def test_one_seed_rule_for_the_command_line_and_scene_files(env, tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text("seed: -5\ncubes:\n  center: [red]\n")
    from_file = langrobot(env, "scene", "--scene", str(scene))
    from_option = langrobot(env, "scene", "--seed", "-1")
    assert from_file.returncode == from_option.returncode == ExitCode.USAGE
    assert "a seed must be a non-negative integer, got -5" in from_file.stderr_text
    assert "a seed must be a non-negative integer, got -1" in from_option.stderr_text
    assert langrobot(env, "scene", "--seed", "7").returncode == ExitCode.OK


def test_a_second_run_on_a_busy_cell_has_its_own_exit_code(env):
    """Another executor (here: one in this process) owns the cell of the prefix."""
    conn = Connection(BusConfig(redis_dir=env["LANGROBOT_REDIS_DIR"]), role="test").open()
    executor = default_executor(None, viewer=False)
    owner = ExecutorService(conn, executor, json_channel=None, lock_wait_s=0)
    owner.start()
    try:
        done = langrobot(env, "run", GOOD)
        assert done.returncode == ExitCode.BUSY == 6
        assert "another executor" in done.stderr_text and "owns the cell" in done.stderr_text
        assert "could not be reached" not in done.stderr_text
    finally:
        owner.close()
        executor.cell.close()
        conn.close()
    assert no_server_left(env)


def test_unreachable_redis_messages_name_the_right_server(env, tmp_path):
    done = langrobot(env, "submit", "--redis-url", "redis://127.0.0.1:1/0", GOOD)
    assert done.returncode == ExitCode.UNAVAILABLE
    assert "cannot reach Redis at redis://127.0.0.1:1/0" in done.stderr_text
    assert "unset --redis-url" in done.stderr_text
    embedded = Connection(BusConfig(redis_dir=str(tmp_path / "r")))
    message = str(embedded._unreachable(ConnectionError("refused")))
    embedded.client.close()
    assert message.startswith("cannot reach the embedded Redis at unix://")
    assert "Redis at embedded" not in message and "--redis-url" not in message


# --- hostile input (issue 19 D1, D2, D7 small ones) ---------------------------------------

SURROGATE_PLAN = '{"children": [{"behaviour": "Scan\\ud800SearchArea"}]}'
"""Valid ASCII JSON whose string escapes half a character (a lone surrogate)."""


def bounded(limit_bytes: int = 1 << 31):
    """preexec_fn: a command that read /dev/zero whole would die of MemoryError here
    (with a traceback) long before the machine ran short."""
    import resource

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))

    return limit


def bounded_langrobot(env, *args: str, stdin=None) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "langrobot.cli.main", *args]
    done = subprocess.run(
        cmd, env=env, capture_output=True, timeout=300, stdin=stdin, preexec_fn=bounded()
    )
    done.stderr_text = done.stderr.decode("utf-8", "replace")  # type: ignore[attr-defined]
    assert "Traceback" not in done.stderr_text, done.stderr_text[-2000:]
    return done


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["plan", "--scene", "/dev/zero", "sort"], "scene file '/dev/zero' is larger than 1,048,"),
        (["execute", "/dev/zero"], "the plan file '/dev/zero' is larger than 1,048,576 bytes"),
        (["submit", "--plan", "/dev/zero"], "the plan file /dev/zero is larger than 1,048,576"),
        (["bench", "--suite", "/dev/zero", "--out", "OUT"], "suite '/dev/zero' is larger than"),
    ],
)
def test_endless_files_are_refused_after_the_limit(env, tmp_path, args, words):
    args = [str(tmp_path / "out") if a == "OUT" else a for a in args]
    done = bounded_langrobot(env, *args)
    assert done.returncode == ExitCode.USAGE, done.stderr_text[-2000:]
    assert words in done.stderr_text
    assert "at most" in done.stderr_text
    assert not (tmp_path / "out").exists()
    assert no_server_left(env)


def test_endless_standard_input_is_refused_after_the_limit(env):
    with open("/dev/zero", "rb") as zero:
        done = bounded_langrobot(env, "submit", "--plan", "-", stdin=zero)
    assert done.returncode == ExitCode.USAGE
    assert "the plan on standard input is larger than 1,048,576 bytes" in done.stderr_text
    assert no_server_left(env)


@pytest.mark.parametrize(
    "text",
    [
        SURROGATE_PLAN,
        '{"warning": "unclear \\udfff"}',
        '{"children": [{"behaviour": "ScanSearchArea", "col\\ud800ors": ["red"]}]}',
    ],
)
def test_execute_a_plan_with_a_lone_surrogate_escape(env, tmp_path, text):
    plan = tmp_path / "half.json"
    plan.write_text(text)
    done = langrobot(env, "execute", str(plan))
    assert done.returncode == ExitCode.USAGE, done.stderr_text
    assert "lone surrogate escape" in done.stderr_text


def test_submit_a_plan_with_a_lone_surrogate_escape(env, tmp_path):
    """Queued like any plan, refused by the executor with the reason: a rejected record."""
    import threading

    from langrobot.bus.planner_service import PlannerService
    from langrobot.pipeline import default_planner

    plan = tmp_path / "half.json"
    plan.write_text(SURROGATE_PLAN)
    conn = Connection(BusConfig(redis_dir=env["LANGROBOT_REDIS_DIR"]), role="test").open()
    executor = default_executor(None, viewer=False)
    services = [
        PlannerService(conn, default_planner(None), block_ms=50),
        ExecutorService(conn, executor, json_channel=None, lock_wait_s=0, block_ms=50),
    ]
    stop = threading.Event()
    threads = [threading.Thread(target=s.serve, args=(stop,), daemon=True) for s in services]
    for t in threads:
        t.start()
    try:
        done = langrobot(env, "submit", "--plan", str(plan), "--timeout", "120")
    finally:
        stop.set()
        for t in threads:
            t.join(30)
        executor.cell.close()
        conn.close()
    assert done.returncode == ExitCode.REJECTED, done.stderr_text
    assert "lone surrogate escape" in done.stdout_text
    assert "nothing moved" in done.stdout_text


def test_a_run_after_a_noisy_run_on_one_data_folder_plans_normally(env):
    """Issue 19 A: T05 with 10 mm of noise on seed 2 knocks a cube loose. Before, the
    history kept a move to 'loose' and every later run on the data folder was refused.
    Now each run is a cell of its own, with a history of its own."""
    import json

    t05 = (
        "Build two mixed stacks: first stack on red plane with red then green then blue; "
        "second stack on blue plane with red then green then blue."
    )
    noisy = langrobot(env, "run", "--json", "--noise-mm", "10", "--seed", "2", t05)
    first = json.loads(noisy.stdout_text)
    assert noisy.returncode == ExitCode.OK, first["message"]
    assert any(m["to"] == "loose" for m in first["moves"])
    after = langrobot(env, "run", "--json", "Put it back.")
    second = json.loads(after.stdout_text)
    # a fresh cell: nothing to put back (not "the move history is invalid")
    assert after.returncode == ExitCode.REJECTED
    assert "history is invalid" not in second["message"] and "history" in second["message"]
    sort = langrobot(env, "run", "--json", GOOD)
    assert sort.returncode == ExitCode.OK, sort.stderr_text
    sessions = {
        first["cell_session"],
        second["cell_session"],
        json.loads(sort.stdout_text)["cell_session"],
    }
    assert len(sessions) == 3 and None not in sessions
