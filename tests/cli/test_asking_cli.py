"""``langrobot plan`` / ``run`` with a question: non-interactive by default (exit 3 with
the numbered choices), ``--choose N`` re-plans the choice, ``--ask`` asks on a terminal.
Each runs the real command in a subprocess."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import uuid

import pexpect
import pytest

from langrobot.bus.connection import EmbeddedServer
from record_schema import assert_valid_record

README = "pick up the green cube and place it on the red plane"


@pytest.fixture
def env(tmp_path):
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.update(
        LANGROBOT_REDIS_DIR=str(tmp_path / "redis"),
        LANGROBOT_REDIS_PREFIX=f"lrask:{uuid.uuid4().hex[:8]}:",
        MUJOCO_GL=env.get("MUJOCO_GL", "egl"),
    )
    yield env
    server = EmbeddedServer(str(tmp_path / "redis"))
    if server.is_running():
        server.shutdown()


def _langrobot(env, *args):
    return subprocess.run(
        [sys.executable, "-m", "langrobot", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )


def test_plan_refuses_with_the_numbered_choices(env):
    got = _langrobot(env, "plan", README)
    assert got.returncode == 3, got.stderr
    out = got.stdout
    assert "refused: instruction unclear or invalid: 'the green cube' is ambiguous" in out
    assert "question: which cube does 'the green cube' mean?" in out
    assert (
        "  1. green-1, in the center zone (say 'pick up the green cube from the center zone "
        "and place it on the red plane'; --choose 1)"
    ) in out
    assert "move green-2 from the right zone to the red plane" in out
    assert "Traceback" not in got.stderr


def test_plan_json_keeps_the_refusal_and_adds_the_question(env):
    got = _langrobot(env, "plan", "--json", "stack all the blocks")
    assert got.returncode == 3
    out = json.loads(got.stdout)
    assert set(out["plan"]) == {"warning"}
    q = out["planning"]["question"]
    assert q["kind"] == "missing" and q["choices"][0]["label"] == "to the red plane"


def test_plan_choose_replans_the_choice(env):
    got = _langrobot(env, "plan", "--choose", "2", README)
    assert got.returncode == 0, got.stdout
    assert "answer: 2. green-2, in the right zone" in got.stdout
    assert "TargetedSearch(target_color='green', zone='right')" in got.stdout
    assert "validation: ok" in got.stdout


def test_plan_choose_out_of_range_is_refused_clearly(env):
    got = _langrobot(env, "plan", "--choose", "5", README)
    assert got.returncode == 3
    assert "choice 5 is not one of the question's 2 choices (1-2)" in got.stdout
    assert "Traceback" not in got.stderr


def test_run_without_a_choice_moves_nothing_and_records_the_question(env):
    got = _langrobot(env, "run", "--json", README)
    assert got.returncode == 3
    record = assert_valid_record(json.loads(got.stdout))
    assert record["status"] == "rejected" and record["moves"] == []
    assert len(record["planning"]["question"]["choices"]) == 2


def test_run_choose_executes_the_chosen_reading(env):
    got = _langrobot(env, "run", "--json", "--choose", "2", README)
    assert got.returncode == 0, got.stderr
    record = assert_valid_record(json.loads(got.stdout))
    assert record["status"] == "succeeded"
    assert [(m["cube"], m["from"], m["to"]) for m in record["moves"]] == [
        ("green-2", "right", "red plane")
    ]
    asked = record["planning"]["asked"]
    assert asked["answer"] == 2 and asked["question"]["kind"] == "which_reading"


def test_plan_ask_on_a_terminal(env):
    child = pexpect.spawn(
        sys.executable,
        ["-m", "langrobot", "plan", "--ask", README],
        env=env,
        encoding="utf-8",
        timeout=120,
        dimensions=(50, 200),
    )
    child.expect_exact("2. green-2, in the right zone")
    child.expect_exact("answer 1-2 (0 or Enter: none): ")
    child.sendline("7")
    child.expect_exact("not a choice: '7'")
    child.sendline("1")
    child.expect_exact("answer: 1. green-1, in the center zone")
    child.expect_exact("validation: ok")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0


NOT_UNDERSTOOD = "yeet the blue cube from the right zone over onto the blue plate"


def test_plan_did_you_mean_lists_understood_instructions_and_none_of_these(env):
    got = _langrobot(env, "plan", NOT_UNDERSTOOD)
    assert got.returncode == 3, got.stderr
    out = got.stdout
    assert "refused: instruction unclear or invalid: the word 'yeet'" in out
    assert "question: the instruction was not understood; did you mean one of these?" in out
    assert "  1. " in out and "(--choose 1)" in out
    assert "move blue-2 from the right zone to the blue plane" in out
    assert "  0. none of these (the refusal stands)" in out


def test_plan_choose_takes_a_suggestion_and_zero_takes_none(env):
    got = _langrobot(env, "plan", "--choose", "1", NOT_UNDERSTOOD)
    assert got.returncode == 0, got.stdout
    assert "answer: 1. " in got.stdout and "validation: ok" in got.stdout
    none = _langrobot(env, "plan", "--choose", "0", NOT_UNDERSTOOD)
    assert none.returncode == 3
    assert "refused: instruction unclear or invalid: the word 'yeet'" in none.stdout
    assert "answer:" not in none.stdout
