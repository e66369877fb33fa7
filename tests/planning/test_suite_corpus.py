"""The rules planner on the corpus (issue 11): every task's predicted record meets its
expectation. Tasks listed in corpus_not_yet.yaml do not pass yet; they run as strict
xfails with the listed reason, so that main stays green while the grammar grows and a
task that starts to pass must be taken off the list."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE

SUITE = load_suite("corpus")
NOT_YET: dict[str, str] = yaml.safe_load(
    (Path(__file__).with_name("corpus_not_yet.yaml")).read_text()
)


def _cases():
    for task in SUITE.tasks:
        reason = NOT_YET.get(task.id)
        marks = [pytest.mark.xfail(reason=reason, strict=True)] if reason else []
        yield pytest.param(task, id=task.id, marks=marks)


def test_the_not_yet_list_names_corpus_tasks():
    assert set(NOT_YET) <= set(SUITE.ids())


def test_the_corpus_has_the_size_and_spread_issue_11_asks_for():
    refusals = [t for t in SUITE.tasks if t.expect.refused]
    plans = [t for t in SUITE.tasks if not t.expect.refused]
    assert len(plans) >= 250 and len(refusals) >= 80
    default = [t for t in SUITE.tasks if t.scene == DEFAULT_SCENE]
    assert len(SUITE) - len(default) >= len(SUITE) / 3


@pytest.mark.parametrize("task", _cases())
def test_corpus_task(task):
    result = RulesPlanner(task.scene).plan(task.text, task.scene_map(), list(task.history))
    record = record_from_plan_result(result, task.scene, instruction=task.text)
    verdict = check(task.expect, record)
    assert verdict.ok, f"{task.id}: {task.text}\n" + "\n".join(verdict.failures)
