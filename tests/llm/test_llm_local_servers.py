"""What real local servers (llama.cpp, Ollama, LM Studio on a laptop) need, against a
loopback server that behaves like them: output modes stepped down on a 500, an answer
budget sized to the answer, streaming with progress, a silence time-out that is not
retried, one planning deadline, and a program too large to compile refused before it is."""

from __future__ import annotations

import json
import re

import pytest
from llm_helpers import config_for

from langrobot.cli.main import ExitCode, main
from langrobot.planning.llm import LLMConfig, LLMMode, LLMPlanner
from langrobot.planning.llm.answer import (
    CHARS_PER_TOKEN,
    MAX_PROGRAM_STEPS,
    answer_token_budget,
    longest_step_chars,
)
from langrobot.plans.registry import load_registry
from langrobot.runtime import RefusalKind
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState
from llm_server import Reply, answer, answer_json, error

GREEN_TO_RED = {
    "steps": [{"op": "move", "cubes": {"colors": ["green"], "from": ["right"]}, "to": "red plane"}]
}

LLAMA_CPP_500 = (
    "1 validation error:\n  {'type': 'literal_error', 'loc': ('body', 'response_format', "
    "'type'), 'msg': \"Input should be 'text' or 'json_object'\", 'input': 'json_schema', "
    "'ctx': {'expected': \"'text' or 'json_object'\"}}"
)
"""llama-cpp-python 0.3.38's answer to ``response_format`` ``json_schema`` (HTTP 500)."""


def llama_cpp(req):
    """Like llama-cpp-python's server: json_schema is a 500, json_object and text work."""
    if (req.response_format or {}).get("type") == "json_schema":
        return Reply(
            500,
            {"error": {"message": LLAMA_CPP_500, "type": "internal_server_error", "code": None}},
        )
    return answer_json(GREEN_TO_RED)


# --- output modes --------------------------------------------------------------------


def test_a_server_like_llama_cpp_plans_in_at_most_three_requests(server):
    server.then = llama_cpp
    planner = LLMPlanner(config_for(server, retries=3))
    result = planner.plan("green from the right onto the red plane")
    assert not result.refused, result.plan
    formats = [r.response_format["type"] for r in server.chat_requests]
    assert formats == ["json_schema", "json_object"]
    assert result.planning["output"] == "json_object"
    again = planner.plan("green from the right onto the red plane")
    assert not again.refused
    assert len(server.chat_requests) == 3  # the session remembers: json_object at once


def test_a_500_on_the_first_request_in_a_mode_steps_down_once_then_is_an_outage(server):
    server.script = [error(500, "internal error"), answer_json(GREEN_TO_RED)]
    server.then = error(503, "overloaded")
    planner = LLMPlanner(config_for(server, retries=1))
    assert not planner.plan("green from the right onto the red plane").refused
    result = planner.plan("green from the right onto the red plane")
    formats = [(r.response_format or {}).get("type") for r in server.chat_requests]
    # json_object answered once: a later 5xx in it is an outage, retried, not a step down
    assert formats == ["json_schema", "json_object", "json_object", "json_object"]
    assert result.refusal_kind is RefusalKind.UNAVAILABLE
    assert (
        "HTTP 503" in result.plan["warning"] and "gave up after 2 tries" in result.plan["warning"]
    )


# --- max_tokens ------------------------------------------------------------------------


def test_max_tokens_is_sized_to_the_largest_answer_on_the_scene(server):
    server.then = answer_json(GREEN_TO_RED)
    registry = load_registry()
    small = WorldState.from_scene(DEFAULT_SCENE)
    big = WorldState.from_scene(
        scene_from_dict({"cubes": {"center": ["red"] * 6, "storage area": ["blue"] * 6}})
    )
    planner = LLMPlanner(config_for(server, attempts=1))
    planner.plan("sort the cubes", small.to_dict())
    planner.plan("sort the cubes", big.to_dict())
    sent = [r.body["max_tokens"] for r in server.chat_requests]
    assert sent == [
        answer_token_budget(LLMMode.PROGRAM, small, registry),
        answer_token_budget(LLMMode.PROGRAM, big, registry),
    ]
    assert sent[0] < sent[1] < 4096
    # room for a program that moves every cube once in the longest one-cube step
    longest = longest_step_chars(LLMMode.PROGRAM, registry)
    assert sent[1] * CHARS_PER_TOKEN > (len(big.cubes) + 1) * longest
    capped = LLMPlanner(config_for(server, attempts=1, max_tokens=300))
    capped.plan("sort the cubes", big.to_dict())
    assert server.chat_requests[-1].body["max_tokens"] == 300


def test_skill_mode_budget_covers_a_plan_moving_every_cube():
    registry = load_registry()
    state = WorldState.from_scene(DEFAULT_SCENE)
    budget = answer_token_budget(LLMMode.SKILLS, state, registry)
    skills = 1 + 3 * len(state.cubes)
    assert budget * CHARS_PER_TOKEN > skills * longest_step_chars(LLMMode.SKILLS, registry)
    assert budget > answer_token_budget(LLMMode.PROGRAM, state, registry)


# --- streaming, silence, deadline ------------------------------------------------------


def test_a_streamed_answer_is_planned_and_progress_is_reported(server):
    server.then = Reply(**{**answer_json(GREEN_TO_RED).__dict__, "chars_per_token": 3})
    seen: list[tuple[int, float]] = []
    planner = LLMPlanner(config_for(server), progress=lambda n, s: seen.append((n, s)))
    result = planner.plan("green from the right onto the red plane")
    assert not result.refused
    assert server.chat_requests[0].body["stream"] is True
    tokens = [n for n, _ in seen]
    assert tokens == sorted(tokens) and tokens[-1] == len(json.dumps(GREEN_TO_RED)) // 3 + 1
    assert result.planning["completion_tokens"] == 20  # the usage of the last event


def test_a_server_that_would_take_300_s_ends_at_the_deadline_with_one_message(server):
    # 6,000 tokens at 0.05 s each: five minutes of writing
    server.then = Reply(
        **{**answer(" " * 6000 + "{}").__dict__, "token_delay_s": 0.05, "chars_per_token": 1}
    )
    seen: list[int] = []
    cfg = config_for(server, timeout_s=1.0, deadline_s=1.5)
    result = LLMPlanner(cfg, progress=lambda n, s: seen.append(n)).plan("sort the cubes")
    assert result.planning["seconds"] < cfg.deadline_s + 2.0  # not the 300 s of the answer
    assert len(server.chat_requests) == 1
    assert seen and max(seen) > 5  # progress while it wrote
    assert result.refusal_kind is RefusalKind.UNAVAILABLE
    warning = result.plan["warning"]
    assert "did not finish within its deadline of 1.5 s" in warning
    assert "LANGROBOT_LLM_DEADLINE" in warning and "tokens into an answer" in warning


def test_a_server_that_stops_writing_times_out_on_silence_once(server):
    server.then = Reply(**{**answer_json(GREEN_TO_RED).__dict__, "stall_after": 4})
    cfg = config_for(server, timeout_s=0.4, deadline_s=30, retries=3)
    result = LLMPlanner(cfg).plan("sort the cubes")
    assert len(server.chat_requests) == 1  # not retried against a local server
    warning = result.plan["warning"]
    assert result.refusal_kind is RefusalKind.UNAVAILABLE
    assert "stopped writing for 0.4 s after 3 tokens" in warning
    assert "not retried" in warning and "faster model" in warning


def test_a_stream_that_ends_early_is_retried_not_taken_as_the_answer(server):
    """Seen from llama-cpp-python: a 200 stream that ends with no finish reason."""
    server.script = [Reply(**{**answer_json(GREEN_TO_RED).__dict__, "end_after": 3})]
    server.then = answer_json(GREEN_TO_RED)
    cfg = config_for(server, cache_dir=None)
    result = LLMPlanner(cfg).plan("green from the right onto the red plane")
    assert not result.refused
    assert len(server.chat_requests) == 2 and result.planning["attempts"] == 1


def test_keep_alive_comments_do_not_hide_a_silent_model(server):
    """sse-starlette (under llama-cpp-python's server) sends ': ping' comments every 15 s:
    a stream of only those is silence."""
    server.then = Reply(
        **{**answer_json(GREEN_TO_RED).__dict__, "stall_after": 1, "keepalive_s": 0.05}
    )
    cfg = config_for(server, timeout_s=0.5, deadline_s=60)
    result = LLMPlanner(cfg).plan("sort the cubes")
    assert "did not answer within 0.5 s (no token yet" in result.plan["warning"]
    assert result.planning["seconds"] < 30  # the silence ended it, not the deadline
    assert len(server.chat_requests) == 1


def test_the_cli_shows_progress_and_ends_at_its_deadline(server, monkeypatch, tmp_path, capsys):
    monkeypatch.setenv("LANGROBOT_LLM_BASE_URL", server.base_url)
    monkeypatch.setenv("LANGROBOT_LLM_MODEL", "test-model")
    monkeypatch.setenv("LANGROBOT_LLM_CONFIG", str(tmp_path / "none.toml"))
    monkeypatch.setenv("LANGROBOT_LLM_TIMEOUT", "1")
    monkeypatch.delenv("LANGROBOT_PLANNER", raising=False)
    server.then = Reply(
        **{**answer(" " * 6000 + "{}").__dict__, "token_delay_s": 0.05, "chars_per_token": 1}
    )
    code = main(["plan", "--planner", "llm", "--llm-deadline", "1.5", "sort the cubes"])
    captured = capsys.readouterr()
    assert code == ExitCode.UNAVAILABLE
    assert re.search(r"^model writing: 1 token, \d+ s$", captured.err, re.MULTILINE)
    assert "Traceback" not in captured.err + captured.out
    refusals = [line for line in captured.out.splitlines() if line.startswith("refused:")]
    assert len(refusals) == 1 and "deadline of 1.5 s" in refusals[0]
    assert len(server.chat_requests) == 1


# --- D4: a program too large to compile ------------------------------------------------

HUGE = {"version": 1, "steps": [{"op": "sort"}] * 10_000}


def huge_answer() -> Reply:
    return Reply(**{**answer_json(HUGE).__dict__, "chars_per_token": 4096})


def test_a_10000_step_program_is_refused_before_compiling(server):
    server.then = huge_answer()
    result = LLMPlanner(config_for(server, attempts=2)).plan("sort the cubes")
    assert result.refused and result.refusal_kind is None
    errors = result.planning["log"][0]["errors"]
    assert errors == [errors[0]] and "has 10,000 steps" in errors[0]
    assert f"at most {MAX_PROGRAM_STEPS} are allowed" in errors[0]


def test_a_program_at_the_limit_still_compiles(server):
    server.then = answer_json({"version": 1, "steps": [{"op": "sort"}] * MAX_PROGRAM_STEPS})
    assert not LLMPlanner(config_for(server)).plan("sort the cubes").refused


@pytest.mark.parametrize("command", ["plan", "run"])
def test_plan_and_run_refuse_a_huge_program_with_exit_3(
    command, server, monkeypatch, tmp_path, capsys
):
    monkeypatch.setenv("LANGROBOT_LLM_BASE_URL", server.base_url)
    monkeypatch.setenv("LANGROBOT_LLM_MODEL", "test-model")
    monkeypatch.setenv("LANGROBOT_LLM_CONFIG", str(tmp_path / "none.toml"))
    monkeypatch.setenv("LANGROBOT_LLM_ATTEMPTS", "1")
    monkeypatch.delenv("LANGROBOT_PLANNER", raising=False)
    monkeypatch.delenv("LANGROBOT_REDIS_URL", raising=False)
    monkeypatch.setenv("LANGROBOT_REDIS_DIR", str(tmp_path / "redis"))
    server.then = huge_answer()
    code = main([command, "--planner", "llm", "sort the cubes"])
    captured = capsys.readouterr()
    assert code == ExitCode.REJECTED
    assert "Traceback" not in captured.err + captured.out
    assert "has 10,000 steps" in captured.out + captured.err


def test_local_servers_are_told_apart_from_remote_ones():
    local = ["http://127.0.0.1:8080/v1", "http://localhost:11434/v1", "http://192.168.1.5/v1"]
    remote = ["https://api.openai.com/v1", "http://8.8.8.8/v1"]
    assert all(LLMConfig(model="m", base_url=u).local for u in local)
    assert not any(LLMConfig(model="m", base_url=u).local for u in remote)


def test_deadline_stream_and_budget_come_from_the_environment(tmp_path):
    from langrobot.errors import LLMError
    from langrobot.planning.llm import load_config

    env = {
        "LANGROBOT_LLM_CONFIG": str(tmp_path / "none.toml"),
        "LANGROBOT_LLM_DEADLINE": "42",
        "LANGROBOT_LLM_STREAM": "false",
        "LANGROBOT_LLM_MAX_TOKENS": "900",
    }
    config = load_config(env=env)
    assert (config.deadline_s, config.stream, config.max_tokens) == (42.0, False, 900)
    assert load_config(env=env, deadline_s=7).deadline_s == 7.0  # --llm-deadline wins
    assert load_config(env={"LANGROBOT_LLM_CONFIG": env["LANGROBOT_LLM_CONFIG"]}).deadline_s == 300
    with pytest.raises(LLMError, match="stream = 'maybe' is not allowed; allowed: true or false"):
        load_config(env={**env, "LANGROBOT_LLM_STREAM": "maybe"})


def test_without_streaming_the_answer_is_read_whole(server):
    server.then = answer_json(GREEN_TO_RED)
    result = LLMPlanner(config_for(server, stream=False)).plan("green from right onto red")
    assert not result.refused and "stream" not in server.chat_requests[0].body
