"""The rules planner refuses what it must: each refusal task gives a ``{"warning": ...}``
plan that names the reason and moves nothing (one test case per task)."""

from __future__ import annotations

import pytest

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner

SUITE = load_suite("refusals")


@pytest.mark.parametrize("task", SUITE.tasks, ids=SUITE.ids())
def test_refusal_task(task):
    result = RulesPlanner(task.scene).plan(task.text, None)
    assert set(result.plan) == {"warning"}, f"{task.id}: {task.text!r} was planned: {result.plan}"
    assert result.plan["warning"].startswith("instruction unclear or invalid: ")
    record = record_from_plan_result(result, task.scene, instruction=task.text)
    verdict = check(task.expect, record)
    assert verdict.ok, f"{task.id}: {task.text}\n" + "\n".join(verdict.failures)
