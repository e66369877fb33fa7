"""``langrobot shell`` driven through a pseudo-terminal (pexpect): one cell across instructions,
readline editing and history, Ctrl-C stopping a run, its own embedded Redis."""

from __future__ import annotations

import os
import re
import sys
import uuid

import pexpect
import pytest

from langrobot.bus.connection import EmbeddedServer

PROMPT = "langrobot> "
FIRST = "Pick up green cube and place it on red plane"
SECOND = "put it back"
"""Refers to FIRST: the planner gets the cell's move history."""
ELSEWHERE = "move the green cube from the red plane to the storage area"
"""Possible only while FIRST's cube is on the red plane."""


@pytest.fixture
def shell(tmp_path):
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.update(
        LANGROBOT_REDIS_DIR=str(tmp_path / "redis"),
        LANGROBOT_REDIS_PREFIX=f"lrshell:{uuid.uuid4().hex[:8]}:",
        HOME=str(tmp_path),
        TERM="xterm",
        MUJOCO_GL=env.get("MUJOCO_GL", "egl"),
    )
    env.pop("XDG_DATA_HOME", None)
    child = pexpect.spawn(
        sys.executable,
        ["-m", "langrobot", "shell", "--history-file", str(tmp_path / "history")],
        env=env,
        encoding="utf-8",
        timeout=120,
        dimensions=(50, 200),
    )
    child.expect_exact(PROMPT)
    yield child, tmp_path
    if child.isalive():
        child.sendline("/quit")
        child.expect(pexpect.EOF, timeout=30)
    child.close()
    server = EmbeddedServer(str(tmp_path / "redis"))
    if server.is_running():
        server.shutdown()


def test_two_instructions_on_one_cell_with_line_editing_and_history(shell):
    child, tmp = shell
    child.sendline(FIRST)
    child.expect_exact("succeeded: placed 1 cube")
    child.expect_exact("moved green-1 (green): center -> red plane")
    child.expect_exact(PROMPT)

    child.sendline(SECOND)  # "it" is the cube the first instruction moved
    child.expect_exact("moved green-1 (green): red plane -> center")
    child.expect_exact(PROMPT)

    child.sendline("/history")  # what the planner saw and will see
    child.expect_exact("1. green-1 (green) center -> red plane")
    child.expect_exact("2. green-1 (green) red plane -> center")
    child.expect_exact(PROMPT)

    child.send("/scenX\x7fe\r")  # readline editing: backspace over a typo
    child.expect(r"red plane\s+-")
    child.expect_exact(PROMPT)
    child.send("\x1b[A\x1b[A\r")  # up, up: the history's /history line again
    child.expect_exact("2. green-1 (green) red plane -> center")
    child.expect_exact(PROMPT)

    child.sendline(ELSEWHERE)  # planned on the scene as it is now: nothing green on the red plane
    child.expect_exact("refused:")
    child.expect_exact("nothing moved")
    child.expect_exact(PROMPT)

    child.sendline("/quit")
    child.expect(pexpect.EOF)
    saved = (tmp / "history").read_text()
    assert FIRST in saved and "/scene" in saved


def test_plan_execute_reset_and_ctrl_c_stops_a_run(shell):
    child, _ = shell
    child.sendline("/plan sort all cubes by color")
    child.expect_exact("validation: ok")
    child.expect_exact("/execute runs this plan")
    child.expect_exact(PROMPT)
    child.sendline("/execute")
    child.expect(r"\[4\] PlaceCube")  # the first cube is on its way
    child.sendintr()
    child.expect_exact("stopping ...")
    child.expect_exact("failed: stopped during step")
    child.expect_exact(PROMPT)

    child.sendline("/reset seed abc")
    child.expect_exact(
        "cannot reset: a seed must be a non-negative integer, got 'abc' (e.g. /reset seed 3)"
    )
    child.expect_exact(PROMPT)
    child.sendline("/reset seed 3")
    child.expect_exact("reset to seed 3")
    child.expect(r"center\s+red-1\s+at x")
    child.expect_exact(PROMPT)
    child.send("/hist\t\r")  # Tab completes the command
    child.expect_exact("no moves yet")
    child.expect_exact(PROMPT)
    child.sendline("/frobnicate")
    child.expect_exact("unknown command /frobnicate")
    child.expect_exact(PROMPT)


def test_against_a_separate_executor_service(tmp_path):
    """With a `langrobot executor` serving the prefix, the shell queues for it and follows."""
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.update(
        LANGROBOT_REDIS_DIR=str(tmp_path / "redis"),
        LANGROBOT_REDIS_PREFIX=f"lrshell:{uuid.uuid4().hex[:8]}:",
        HOME=str(tmp_path),
        TERM="xterm",
    )
    executor = pexpect.spawn(
        sys.executable,
        ["-m", "langrobot", "executor", "--no-json-commands"],
        env=env,
        encoding="utf-8",
        timeout=60,
    )
    try:
        executor.expect_exact("serving")
        child = pexpect.spawn(
            sys.executable,
            ["-m", "langrobot", "shell", "--history-file", str(tmp_path / "history")],
            env=env,
            encoding="utf-8",
            timeout=120,
        )
        child.expect_exact("the cell of executor executor")
        child.expect_exact(PROMPT)
        child.sendline(FIRST)
        child.expect(r"\[4/4\] PlaceCube")  # the service's events, followed through Redis
        child.expect_exact("succeeded: placed 1 cube")
        child.expect_exact(PROMPT)
        child.sendline("/reset")
        child.expect_exact("belongs to a `langrobot executor` service")
        child.expect_exact(PROMPT)
        child.sendline("/quit")
        child.expect(pexpect.EOF)
        child.close()
    finally:
        executor.sendintr()
        executor.expect(pexpect.EOF, timeout=30)
        executor.close()
        server = EmbeddedServer(str(tmp_path / "redis"))
        if server.is_running():
            server.shutdown()


def _scene_block(child) -> str:
    """What /scene printed, up to the next prompt."""
    child.sendline("/scene")
    child.expect_exact("seed ")
    child.expect_exact(PROMPT)
    return child.before


def test_help_execute_again_and_scene_of_two_seeds(shell):
    child, _ = shell
    child.sendline("/help")
    for usage, text in (
        ("/run INSTRUCTION", "plan, check and execute"),
        ("/plan INSTRUCTION", "plan and check without moving anything"),
        ("/execute", "run the last plan again"),
        ("/scene", "every location and the cubes on it"),
        ("/reset [seed N | FILE]", "start the cell over"),
        ("/speed [X]", "how fast the cell's runs go"),
        ("/quit", "leave the shell"),
    ):
        child.expect(re.escape(usage) + r" +" + re.escape(text))
    child.expect_exact(PROMPT)
    assert "help <topic>" not in child.before  # not Python cmd's default

    child.sendline("/speed 10")  # the cell's pace (docs/execution.md "Pacing")
    child.expect_exact("speed: x10")
    child.sendline("/speed soon")
    child.expect_exact("cannot set the speed: a speed is a factor of real time")
    child.sendline("/speed max")
    child.expect_exact("speed: as fast as possible")
    child.expect_exact(PROMPT)

    child.sendline("help plan")  # as the help suggests, without the slash: never planned
    child.expect_exact("/plan INSTRUCTION: plan and check without moving anything")
    child.expect_exact(PROMPT)
    assert "plan:" not in child.before and "refused" not in child.before

    child.sendline(FIRST)
    child.expect_exact("moved green-1 (green): center -> red plane")
    child.expect_exact(PROMPT)
    child.sendline("/reset")
    child.expect_exact("reset to seed 0")
    child.expect_exact(PROMPT)
    child.sendline("/execute")  # the last plan again, on the fresh cell
    child.expect_exact("succeeded: placed 1 cube")
    child.expect_exact("moved green-1 (green): center -> red plane")
    child.expect_exact(PROMPT)

    child.sendline("/reset seed 0")
    child.expect_exact(PROMPT)
    seed0 = _scene_block(child)
    child.sendline("/reset seed 7")
    child.expect_exact(PROMPT)
    seed7 = _scene_block(child)
    for block in (seed0, seed7):
        assert re.search(r"center\s+red-1\s+at x \d\.\d{3}, y [+-]\d\.\d{3}", block), block
        assert re.search(r"right\s+green-2\s+at x", block), block
    assert seed0 != seed7  # the same cubes per location, in other places

    child.send("abc")  # a half-typed line, echoed once the prompt reads the terminal
    child.expect_exact("abc")
    child.sendintr()  # Ctrl-C at the prompt clears the line; the shell stays
    child.expect_exact("^C")
    child.expect_exact(PROMPT)
    child.sendline("/history")
    child.expect_exact("no moves yet")
    child.expect_exact(PROMPT)


def test_a_question_is_answered_by_its_number_and_the_choice_runs(shell):
    child, _ = shell
    child.sendline("pick up the green cube and place it on the red plane")
    child.expect_exact("nothing moved")
    child.expect_exact(
        "  2. green-2, in the right zone (say 'pick up the green cube from the right zone "
        "and place it on the red plane')"  # the shell takes a number, not --choose
    )
    child.expect_exact("(type a number to choose)")
    child.expect_exact(PROMPT)
    child.sendline("2")
    child.expect_exact("answer: 2. green-2, in the right zone")
    child.expect_exact("succeeded: placed 1 cube")
    child.expect_exact("moved green-2 (green): right -> red plane")
    child.expect_exact(PROMPT)


def test_did_you_mean_is_answered_with_none_or_a_number(shell):
    child, _ = shell
    said = "yeet the blue cube from the right zone over onto the blue plate"
    child.sendline(said)
    child.expect_exact("question: the instruction was not understood; did you mean one of these?")
    child.expect_exact("  0. none of these (the refusal stands)")
    child.expect_exact("(type a number to choose)")
    child.expect_exact(PROMPT)
    child.sendline("0")
    child.expect_exact("none of these: the refusal stands; nothing moved")
    child.expect_exact(PROMPT)
    child.sendline(said)
    child.expect_exact("(type a number to choose)")
    child.expect_exact(PROMPT)
    child.sendline("1")
    child.expect_exact("answer: 1. ")
    child.expect_exact("moved blue-2 (blue): right -> blue plane")
    child.expect_exact(PROMPT)
