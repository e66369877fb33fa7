"""A real model's answers: the recording of llama-cpp-python's server with
SmolLM2-135M-Instruct on the thesis's tasks (``tests/data/llm``, made by
``benchmarks/llm_server_benchmark.py --record``, docs/llm.md "A real local server")
replayed with no server, and the same tasks against a live server when
``LANGROBOT_TEST_LLM_URL`` names one."""

from __future__ import annotations

import os
import shutil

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

LIVE_URL = os.environ.get("LANGROBOT_TEST_LLM_URL")


def test_the_real_answers_replay_offline_to_the_same_outcomes(tmp_path):
    recorded = load_outcomes()
    settings = recorded["config"]
    cache = tmp_path / "cache"
    shutil.copytree(RECORDING, cache)
    before = sorted(p.name for p in cache.iterdir())
    config = LLMConfig(
        model=RECORDED_MODEL,
        seed=RECORDED_SEED,
        base_url="http://127.0.0.1:9/v1",  # nothing listens there
        retries=0,
        timeout_s=settings["timeout_s"],
        deadline_s=settings["deadline_s"],
        attempts=settings["attempts"],
        cache_dir=str(cache),
    )
    live = recorded["tasks"]
    assert live, "the recording holds no task"
    replayed = plan_tasks(config, thesis_tasks(r["task"] for r in live))
    for was, now in zip(live, replayed, strict=True):
        assert now["task"] == was["task"]
        if was["outcome"] == "unavailable":  # the live run's deadline or a lost connection
            assert now["outcome"] == "unavailable"
            continue
        assert now["outcome"] == was["outcome"], now["task"]
        assert now["answers"] == was["answers"], now["task"]  # the model's own text
        assert now["plan"] == was["plan"], now["task"]
        assert now["output"] == "json_object"  # json_schema was refused with HTTP 500
    assert sorted(p.name for p in cache.iterdir()) == before  # every answer came from it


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
