"""The bench's fifth outcome, ``asked``, and a suite task's ``answers``: real runs on MuJoCo.

A question whose choices include what the task asks is ``asked``; one whose choices do
not is ``refused``; a task that answers the question runs the chosen plan and is judged
on its ground truth.
"""

from __future__ import annotations

import pytest

from langrobot.eval.bench.asking import choice_records
from langrobot.eval.bench.jobs import BenchJob, PlannerKind, make_jobs
from langrobot.eval.bench.judge import JUDGED, Outcome, Phase, judge
from langrobot.eval.bench.report import render_report
from langrobot.eval.bench.summary import RunResult, build_summary
from langrobot.eval.suite import Suite, suite_from_data

AMBIGUOUS = "pick up the green cube and place it on the red plane"  # two green cubes
FROM_RIGHT = {"final": {"red plane": ["green"], "right": ["blue"]}, "moves": 1}

SUITE = suite_from_data(
    [
        {"id": "unanswered", "text": AMBIGUOUS, "expect": FROM_RIGHT},
        {"id": "by-number", "text": AMBIGUOUS, "answers": [2], "expect": FROM_RIGHT},
        {
            "id": "by-text",
            "text": AMBIGUOUS,
            "answers": ["Green-2, in the right zone"],
            "expect": FROM_RIGHT,
        },
        {"id": "no-such-choice", "text": AMBIGUOUS, "answers": [7], "expect": FROM_RIGHT},
        {
            "id": "missed",
            "text": AMBIGUOUS,
            "expect": {"final": {"blue plane": ["green"]}, "moves": 1},
        },
    ],
    "asked",
)


def _job(suite: Suite, task_id: str) -> BenchJob:
    jobs = make_jobs(suite, "test", seeds=None, noise_levels=[0.0], planner=PlannerKind.RULES)
    return next(j for j in jobs if j.task_id == task_id)


@pytest.fixture(scope="module")
def results(runner) -> dict[str, RunResult]:
    out = {}
    for task in SUITE.tasks:
        job = _job(SUITE, task.id)
        record = runner.run(job)
        verdict = judge(task.expect, record, choice_records(job, record))
        out[task.id] = RunResult(job, record, verdict, "test", 0.0)
    return out


def test_a_question_whose_choices_hold_the_meaning_is_asked(results):
    r = results["unanswered"]
    assert r.record["status"] == "rejected" and r.record["moves"] == []
    assert r.record["planning"]["question"]["kind"] == "which_reading"
    assert r.verdict.outcome is Outcome.ASKED
    assert r.verdict.phase is Phase.PLANNING and r.verdict.reason == "asked a question"
    assert Outcome.ASKED in JUDGED


def test_a_question_whose_choices_miss_the_meaning_is_refused(results):
    r = results["missed"]
    assert r.record["planning"]["question"]["choices"]  # it asked ...
    assert r.verdict.outcome is Outcome.REFUSED  # ... but no choice is what was asked
    assert judge(SUITE.task("unanswered").expect, r.record).outcome is Outcome.REFUSED


@pytest.mark.parametrize("task_id", ["by-number", "by-text"])
def test_an_answered_question_runs_the_chosen_plan(results, task_id):
    r = results[task_id]
    assert r.record["status"] == "succeeded"
    assert r.record["final"]["red plane"] == ["green"]
    assert [m["cube"] for m in r.record["moves"]] == ["green-2"]
    assert r.record["planning"]["asked"]["answer"] == 2
    assert r.verdict.outcome is Outcome.CORRECT


def test_an_answer_that_names_no_choice_leaves_the_question(results):
    r = results["no-such-choice"]
    assert r.record["status"] == "rejected" and r.record["moves"] == []
    assert r.verdict.outcome is Outcome.ASKED


def test_answers_travel_with_the_job():
    job = _job(SUITE, "by-text")
    assert BenchJob.from_json(job.to_json()).answers == ("Green-2, in the right zone",)
    assert BenchJob.from_json({**job.to_json(), "answers": None}).answers == ()


def test_summary_and_report_count_asked(results):
    summary = build_summary(
        results.values(), meta={"suite": "asked", "planner": "rules", "workers": 1},
        seeds=None, noise_levels=[0.0], compare_thesis=False,
    )  # fmt: skip
    t = summary["totals"]
    assert (t["correct"], t["asked"], t["refused"]) == (2, 2, 1)
    assert t["judged"] == 5 and t["success_rate"] == 0.4
    report = render_report(summary)
    assert "| runs | correct | asked | refused |" in report
    assert "| 5 | 2 | 2 | 1 |" in report
