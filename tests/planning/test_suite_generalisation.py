"""The rules planner on the generalisation sets A, B and C: every task's predicted record
meets its expectation. The tasks a set's ``<suite>_not_yet.yaml`` lists do not pass yet;
they run as strict xfails with the listed reason, so that a task that starts to pass
must leave the list (``python scripts/corpus_not_yet.py --suite <suite>`` rewrites it)
and a task that stops passing fails the test."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE

SETS = ("generalisation_a", "generalisation_b", "generalisation_c")


def _not_yet(name: str) -> dict[str, str]:
    return yaml.safe_load(Path(__file__).with_name(f"{name}_not_yet.yaml").read_text()) or {}


def _cases():
    for name in SETS:
        not_yet = _not_yet(name)
        for task in load_suite(name).tasks:
            reason = not_yet.get(task.id)
            marks = [pytest.mark.xfail(reason=reason, strict=True)] if reason else []
            yield pytest.param(task, id=task.id, marks=marks)


@pytest.mark.parametrize("name", SETS)
def test_the_not_yet_list_names_tasks_of_its_set(name):
    assert set(_not_yet(name)) <= set(load_suite(name).ids())


def test_set_c_has_the_size_and_spread_issue_21_asks_for():
    suite = load_suite("generalisation_c")
    assert len(suite) == 60
    assert sum(bool(t.expect.refused) for t in suite.tasks) == 10
    assert sum(t.scene != DEFAULT_SCENE for t in suite.tasks) >= 20
    assert sum(bool(t.history) for t in suite.tasks) >= 3


@pytest.mark.parametrize("task", _cases())
def test_generalisation_task(task):
    result = RulesPlanner(task.scene).plan(task.text, task.scene_map(), list(task.history))
    record = record_from_plan_result(result, task.scene, instruction=task.text)
    verdict = check(task.expect, record)
    assert verdict.ok, f"{task.id}: {task.text}\n" + "\n".join(verdict.failures)
