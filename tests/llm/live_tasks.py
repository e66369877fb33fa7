"""The LLM planner on the thesis's tasks against one server: the live run, its recording
and its replay.

:func:`plan_tasks` plans each task with :class:`LLMPlanner` and reduces each result to
an :func:`outcome`. Run against a real server with a response cache
(``benchmarks/llm_server_benchmark.py --record``), it keeps the server's real answers
in :data:`RECORDING`, and the outcomes in :data:`OUTCOMES`; the replay test plans the
same tasks from that cache with no server at all.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from langrobot.eval.suite import SuiteTask, load_suite
from langrobot.planning.llm import LLMConfig, LLMPlanner
from langrobot.runtime import JSON, PlanResult

DATA = Path(__file__).resolve().parents[1] / "data" / "llm"
RECORDING = DATA / "smollm2-135m"
"""The response cache of the real run: llama-cpp-python 0.3.38 serving SmolLM2-135M-Instruct."""
OUTCOMES = DATA / "smollm2-135m-outcomes.json"
"""What the real run gave per task (``{"config": ..., "tasks": [outcome, ...]}``)."""
RECORDED_MODEL = "smollm2"
"""The model name the recording was made with (part of every request, so of the cache key)."""
RECORDED_SEED = 0
"""The seed it was made with (``LANGROBOT_LLM_SEED=0``; part of every request too)."""


def thesis_tasks(ids: Iterable[str] | None = None) -> list[SuiteTask]:
    tasks = list(load_suite("thesis").tasks)
    if ids is None:
        return tasks
    wanted = list(ids)
    by_id = {t.id: t for t in tasks}
    return [by_id[i] for i in wanted]


def outcome(task: SuiteTask, result: PlanResult) -> JSON:
    """What one planning gave, in a form that is the same whether live or replayed."""
    planning = result.planning or {}
    if not result.refused:
        verdict = "plan"
    elif result.refusal_kind is not None and result.refusal_kind.value == "unavailable":
        verdict = "unavailable"
    elif "gave no valid plan" in result.plan.get("warning", ""):
        verdict = "no valid plan"
    else:
        verdict = "refused"
    return {
        "task": task.id,
        "outcome": verdict,
        "plan": result.plan,
        "answers": [a["answer"] for a in planning.get("log", [])],
        "output": planning.get("output"),
        "completion_tokens": planning.get("completion_tokens"),
        "seconds": planning.get("seconds"),
    }


def plan_tasks(
    config: LLMConfig,
    tasks: Iterable[SuiteTask],
    *,
    budget_s: float | None = None,
    on_outcome: Callable[[JSON], None] | None = None,
) -> list[JSON]:
    """Plan each task with one planner (one session: what the server supports is
    learnt once); stop starting tasks after ``budget_s`` seconds."""
    planner = LLMPlanner(config)
    started = time.monotonic()
    out: list[JSON] = []
    for task in tasks:
        if budget_s is not None and time.monotonic() - started > budget_s:
            break
        state = task.initial_state()
        result = planner.plan(task.text, state.to_dict(), list(task.history))
        row = outcome(task, result)
        out.append(row)
        if on_outcome is not None:
            on_outcome(row)
    return out


def load_outcomes() -> JSON:
    return json.loads(OUTCOMES.read_text())
