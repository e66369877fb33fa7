"""A real model's answers: the recording of llama-cpp-python's server with
SmolLM2-135M-Instruct on the thesis's tasks (``tests/data/llm``, made by
``benchmarks/llm_server_benchmark.py --record``, docs/llm.md "A real local server")
replayed through a loopback server, and the same tasks against a live server when
``LANGROBOT_TEST_LLM_URL`` names one."""

from __future__ import annotations

import json
import os
from collections.abc import Callable

import pytest
from live_tasks import (
    RECORDED_MODEL,
    RECORDED_SEED,
    RECORDING,
    load_outcomes,
    plan_tasks,
    thesis_tasks,
)

from langrobot.planning.llm import LLMConfig
from langrobot.runtime import JSON
from llm_server import Reply, answer, error

LIVE_URL = os.environ.get("LANGROBOT_TEST_LLM_URL")


def recorded_replies() -> dict[tuple[str, int], JSON]:
    """The recording's responses by (instruction, attempt), read from its cache files: the
    instruction is the request's user message, the attempt its count of repair turns."""
    replies: dict[tuple[str, int], JSON] = {}
    for path in sorted(RECORDING.glob("*.json")):
        entry = json.loads(path.read_text())
        messages = entry["request"]["messages"]
        fmt = (entry["request"].get("response_format") or {}).get("type", "text")
        attempt = (len(messages) - 2) // 2 + 1
        replies[(messages[1]["content"], attempt, fmt)] = entry["response"]
    return replies


def replay(replies: dict) -> Callable:
    """A loopback server's reply: the real server's response to the same instruction,
    attempt and output mode (the prompt itself may have changed since the recording)."""

    def reply(req):
        fmt = (req.response_format or {}).get("type", "text")
        attempt = (len(req.messages) - 2) // 2 + 1
        got = replies.get((req.messages[1]["content"], attempt, fmt))
        if got is None:
            return error(500, f"nothing recorded for attempt {attempt} in {fmt}")
        if got["status"] != 200:
            return Reply(got["status"], {"error": {"message": got["error"], "code": None}})
        usage = got.get("usage") or {}
        return answer(
            got["content"],
            finish_reason=got["finish_reason"] or "stop",
            prompt_tokens=usage.get("prompt_tokens", 0),
            completion_tokens=usage.get("completion_tokens", 0),
            usage=bool(usage),
        )

    return reply


def test_the_real_answers_replay_to_the_same_outcomes(server):
    """The real model's answers (its JSON quirks, its cut-off answers) through today's
    client and checks, served by a loopback server in the order they came."""
    recorded = load_outcomes()
    settings = recorded["config"]
    server.then = replay(recorded_replies())
    config = LLMConfig(
        model=RECORDED_MODEL,
        seed=RECORDED_SEED,
        base_url=server.base_url,
        retries=0,
        timeout_s=settings["timeout_s"],
        deadline_s=settings["deadline_s"],
        attempts=settings["attempts"],
    )
    live = recorded["tasks"]
    assert live, "the recording holds no task"
    replayed = plan_tasks(config, thesis_tasks(r["task"] for r in live))
    for was, now in zip(live, replayed, strict=True):
        assert now["task"] == was["task"]
        assert now["outcome"] == was["outcome"], now["task"]
        assert now["answers"] == was["answers"], now["task"]  # the model's own text
        assert now["plan"] == was["plan"], now["task"]
        assert now["output"] == "json_object"  # json_schema was refused with HTTP 500
    formats = [(r.response_format or {}).get("type") for r in server.chat_requests]
    assert formats[0] == "json_schema" and set(formats[1:]) == {"json_object"}


@pytest.mark.skipif(not LIVE_URL, reason="set LANGROBOT_TEST_LLM_URL to a live server's /v1 URL")
def test_the_thesis_tasks_against_a_live_server():
    recorded = load_outcomes()
    config = LLMConfig(
        model=os.environ.get("LANGROBOT_TEST_LLM_MODEL", RECORDED_MODEL),
        base_url=LIVE_URL,
        seed=RECORDED_SEED,
        timeout_s=float(os.environ.get("LANGROBOT_LLM_TIMEOUT", "300")),
        deadline_s=float(os.environ.get("LANGROBOT_LLM_DEADLINE", "600")),
    )
    rows = plan_tasks(config, thesis_tasks(r["task"] for r in recorded["tasks"][:3]))
    for row in rows:
        # the plumbing: the server answered, and the answer was checked (a toy model's
        # plan may well be refused; an unusable server may not happen)
        assert row["outcome"] in ("plan", "refused", "no valid plan"), row
        assert any(a.strip() for a in row["answers"]), row
