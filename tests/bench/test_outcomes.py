"""Each outcome comes from a real run that does it: plan, execute on MuJoCo, judge.

The summary, report and plots are then made from those same runs.
"""

from __future__ import annotations

import json

import pytest

from langrobot.eval.bench.jobs import BenchJob, PlannerKind, make_jobs
from langrobot.eval.bench.judge import Outcome, Phase, judge
from langrobot.eval.bench.plots import write_plots
from langrobot.eval.bench.report import render_report
from langrobot.eval.bench.runner import CellRunner
from langrobot.eval.bench.summary import RunResult, build_summary
from langrobot.eval.suite import Suite, load_suite, suite_from_data
from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import PlanResult

GREEN_TO_RED = "Pick up green cube and place it on red plane"

SUITE = suite_from_data(
    [
        {
            "id": "good",
            "class": "A",
            "text": GREEN_TO_RED,
            "expect": {"final": {"red plane": ["green"]}, "moves": 1},
        },
        {
            "id": "nonsense",
            "class": "A",
            "text": "dance for me",
            "expect": {"moves": 1},
        },
        {
            "id": "blind",
            "class": "B",
            "text": GREEN_TO_RED,
            "expect": {"final": {"red plane": ["green"]}, "moves": 1},
        },
    ],
    "outcomes",
)


class OtherTaskPlanner:
    """Plans another task than the one asked: the blue plane instead of the red one."""

    def __init__(self, scene) -> None:
        self.rules = RulesPlanner(scene)

    def plan(self, instruction, scene_map, history=None) -> PlanResult:
        return self.rules.plan(instruction.replace("red plane", "blue plane"), scene_map, history)


def _job(suite: Suite, task_id: str, noise_mm: float = 0.0) -> BenchJob:
    jobs = make_jobs(suite, "test", seeds=None, noise_levels=[noise_mm], planner=PlannerKind.RULES)
    return next(j for j in jobs if j.task_id == task_id)


def _run(runner: CellRunner, suite: Suite, task_id: str, noise_mm: float = 0.0) -> RunResult:
    job = _job(suite, task_id, noise_mm)
    record = runner.run(job)
    verdict = judge(suite.task(task_id).expect, record)
    return RunResult(job, record, verdict, "test", 0.0)


@pytest.fixture(scope="module")
def results(runner) -> dict[str, RunResult]:
    out = {
        "correct": _run(runner, SUITE, "good"),
        "refused": _run(runner, SUITE, "nonsense"),
        # perception 60 mm off: the cup comes down beside the cube, twice, and gives up
        "failed": _run(runner, SUITE, "blind", noise_mm=60.0),
    }
    job = _job(SUITE, "good")
    record = runner.run(job, planner=OtherTaskPlanner(job.scene_spec()))
    out["wrong"] = RunResult(job, record, judge(SUITE.task("good").expect, record), "test", 0.0)
    return out


def test_correct(results):
    r = results["correct"]
    assert r.record["status"] == "succeeded"
    assert r.verdict.outcome is Outcome.CORRECT
    assert r.verdict.failures == [] and r.verdict.phase is None
    assert r.record["final"]["red plane"] == ["green"]


def test_refused_moves_nothing(results):
    r = results["refused"]
    assert r.record["status"] == "rejected"
    assert "warning" in r.record["plan"]
    assert r.record["moves"] == []
    assert r.verdict.outcome is Outcome.REFUSED
    assert r.verdict.phase is Phase.PLANNING and r.verdict.reason == "planner refused"
    assert "refused" in r.verdict.failures[0]


def test_failed_during_execution(results):
    r = results["failed"]
    assert r.record["status"] == "failed"
    assert r.verdict.outcome is Outcome.FAILED
    assert r.verdict.phase is Phase.EXECUTION
    assert r.verdict.reason == r.record["execution"]["failure_reason"] == "pick_failed"
    assert "PickUpCube" in r.verdict.failures[0]


def test_wrong_names_the_failed_expectation(results):
    r = results["wrong"]
    assert r.record["status"] == "succeeded"  # the robot did what it planned ...
    assert r.record["final"]["blue plane"] == ["green"]
    assert r.verdict.outcome is Outcome.WRONG  # ... which is not what was asked
    assert r.verdict.phase is Phase.PLANNING
    assert r.verdict.reason == "wrong final state"
    assert r.verdict.failures == ["final red plane (bottom -> top): expected [green], got []"]


def test_no_expectation_is_recorded_not_judged(results):
    assert judge(None, results["correct"].record).outcome is Outcome.UNJUDGED


def test_summary_report_and_plots(results, tmp_path):
    summary = build_summary(
        results.values(), meta={"suite": "outcomes", "planner": "rules", "workers": 1},
        seeds=None, noise_levels=[0.0], compare_thesis=False,
    )  # fmt: skip
    t = summary["totals"]
    assert (t["correct"], t["refused"], t["failed"], t["wrong"]) == (1, 1, 1, 1)
    assert t["success_rate"] == 0.25
    assert t["statuses"] == {"failed": 1, "rejected": 1, "succeeded": 2}
    assert summary["failure_reasons"] == {
        "planning": {"planner refused": 1, "wrong final state": 1},
        "execution": {"pick_failed": 1},
    }
    assert summary["refusals_moved_nothing"] is True
    json.dumps(summary)  # plain JSON
    plots = write_plots(summary, tmp_path)
    for name in plots:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = render_report(summary, plots)
    assert "**Wrong runs: 1.**" in text
    assert "final red plane (bottom -> top): expected [green], got []" in text
    for name in plots:
        assert f"]({name})" in text


def test_thesis_tasks_stand_beside_the_thesis(runner):
    thesis = load_suite("thesis")
    picked = suite_from_data(
        [{"id": t.id, "class": t.task_class, "text": t.text} for t in thesis.tasks[:1]],
        "thesis-part",
    )
    job = _job(picked, thesis.tasks[0].id)
    record = runner.run(job)
    r = RunResult(job, record, judge(thesis.tasks[0].expect, record), "test", 0.0)
    assert r.verdict.outcome is Outcome.CORRECT
    summary = build_summary(
        [r], meta={"suite": "thesis"}, seeds=None, noise_levels=[0.0], compare_thesis=True,
    )  # fmt: skip
    text = render_report(summary)
    assert "| C1 | 1 | 81.8% | 100.0% (1/1) | 19.5 |" in text
    assert "70.45% (62/88)" in text


class BrokenPlanner:
    """Returns figures the run record does not declare: the run cannot build its record."""

    def plan(self, instruction, scene_map, history=None) -> PlanResult:
        return PlanResult(
            plan={"children": [{"behaviour": "ScanSearchArea"}]},
            planner={"name": "rules", "model": None},
            planning={"attempts": 1, "seconds": 0.0, "prompt_tokens": 0,
                      "completion_tokens": 0, "no_such_field": 1},
        )  # fmt: skip


def test_a_run_that_raises_is_a_failed_record_not_a_dead_worker(runner):
    job = _job(SUITE, "good")
    record = runner.run(job, planner=BrokenPlanner())
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "error"
    assert record["moves"] is None and record["final"] is None  # not guessed
    verdict = judge(SUITE.task("good").expect, record)
    assert verdict.outcome is Outcome.FAILED and "error" in verdict.failures[0]


def test_a_misspelt_instruction_gives_a_record_with_its_corrections(runner):
    typo = suite_from_data(
        [{"id": "typo", "text": "Pick up green cueb and place it on red plane",
          "expect": {"final": {"red plane": ["green"]}, "moves": 1}}],
        "typo",
    )  # fmt: skip
    record = runner.run(_job(typo, "typo"))
    assert record["status"] == "succeeded", record["message"]
    assert record["planning"]["corrections"] == [{"word": "cueb", "read_as": "cube"}]
    assert judge(typo.task("typo").expect, record).outcome is Outcome.CORRECT


def test_several_seeds_give_the_matrix_and_the_worst_seeds(runner):
    two = suite_from_data(
        [{"id": t.id, "class": t.task_class, "text": t.text,
          "expect": {"moves": 1} if t.id == "nonsense" else {"final": {"red plane": ["green"]}, "moves": 1}}
         for t in SUITE.tasks if t.id in ("good", "nonsense")],
        "seeds",
    )  # fmt: skip
    jobs = make_jobs(two, "m", seeds=[0, 1], noise_levels=[0.0], planner=PlannerKind.RULES)
    assert [j.key for j in jobs] == ["good-s0", "nonsense-s0", "good-s1", "nonsense-s1"]
    results = []
    for job in jobs:
        record = runner.run(job)
        results.append(RunResult(job, record, judge(two.task(job.task_id).expect, record), "t", 0))
    summary = build_summary(
        results, meta={"suite": "seeds"}, seeds=[0, 1], noise_levels=[0.0], compare_thesis=False
    )
    cells = {c["seed"]: c for c in summary["matrix"]}
    assert cells[0]["correct"] == cells[1]["correct"] == 1
    assert cells[0]["not_correct"] == cells[1]["not_correct"] == ["nonsense"]
    assert [c["seed"] for c in summary["worst_seeds"]] == [0, 1]
    text = render_report(summary)
    assert "| seed | A | all | wrong |" in text and "| 1 | 1/2 | 1/2 | 0 |" in text
    assert "- seed 0 at 0 mm: 1/2 correct; not correct: nonsense" in text


def test_an_llm_that_cannot_be_reached_is_a_planning_refusal(runner):
    from langrobot.planning.llm import LLMConfig, LLMPlanner

    config = LLMConfig(
        model="test-model", base_url="http://127.0.0.1:9/v1", api_key="sk-test", timeout_s=1.0,
        retries=0, backoff_s=0.0, max_backoff_s=0.0,
    )  # fmt: skip
    job = _job(SUITE, "good")
    record = runner.run(job, planner=LLMPlanner(config, scene=job.scene_spec()))
    assert record["status"] == "rejected" and record["moves"] == []
    verdict = judge(SUITE.task("good").expect, record)
    assert verdict.outcome is Outcome.REFUSED and verdict.phase is Phase.PLANNING
    assert verdict.reason == "the LLM could not be used"


def test_a_task_with_a_move_history_is_planned_with_it(runner):
    # the corpus's "undo that" after both red cubes were stacked in storage
    corpus = load_suite("corpus")
    job = _job(corpus, "C195")
    assert job.history == corpus.task("C195").history
    assert BenchJob.from_json(job.to_json()) == job
    record = runner.run(job)
    assert record["status"] == "succeeded", record["message"]
    assert judge(corpus.task("C195").expect, record).outcome is Outcome.CORRECT
