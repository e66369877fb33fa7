"""The rules planner on the thesis's 88 tasks: each plan's predicted record meets the
task's expectation (one test case per task)."""

from __future__ import annotations

import pytest

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner

SUITE = load_suite("thesis")


@pytest.mark.parametrize("task", SUITE.tasks, ids=SUITE.ids())
def test_thesis_task(task):
    result = RulesPlanner(task.scene).plan(task.text, None)
    record = record_from_plan_result(result, task.scene, instruction=task.text)
    if not task.expect.refused:
        assert "warning" not in result.plan, result.plan
        assert result.validation is None or result.validation["ok"], result.validation
    verdict = check(task.expect, record)
    assert verdict.ok, f"{task.id}: {task.text}\n" + "\n".join(verdict.failures)
