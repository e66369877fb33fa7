"""Questions in the bench: a task's ``answers`` taken, and an unanswered question judged.

A planner may refuse with a question (docs/asking.md). When the task gives ``answers``
(docs/suites.md), :func:`answer_questions` takes them in order, one per question, each
re-planned through the validator, and the answered plan runs and is judged as any plan.
When a question stands unanswered, :func:`choice_records` plans each of its choices on
the job's scene and returns their predicted records: the judge counts the run ``asked``
when the checker accepts one of them, ``refused`` when it accepts none (a question whose
choices miss the intended meaning is no better than a refusal).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from typing import Any

from langrobot.eval.bench.jobs import BenchJob
from langrobot.eval.checker import record_from_plan_result
from langrobot.runtime import JSON, InstructionPlanner, PlanResult, Question
from langrobot.world.scene import SceneSpec

log = logging.getLogger(__name__)


def answer_questions(
    planner: InstructionPlanner,
    scene: SceneSpec,
    result: PlanResult,
    answers: Sequence[int | str],
    scene_map: JSON | None,
    history: list[JSON] | None,
) -> PlanResult:
    """``result`` with its questions answered by ``answers`` in turn (a chosen plan may
    ask again); an answer that names no choice leaves the question standing."""
    from langrobot.planning.choosing import choice_number, plan_choice

    for given in answers:
        question = result.question
        if question is None:
            break
        n = choice_number(question, given)
        if n is None:
            log.info("answer %r names none of the %d choices", given, len(question.choices))
            break
        result = plan_choice(planner, scene, question, n, scene_map, history)
    return result


def question_of(record: Mapping[str, Any]) -> Question | None:
    """The question a refused run record carries, if any."""
    planning = record.get("planning")
    data = planning.get("question") if isinstance(planning, Mapping) else None
    return Question.from_dict(data) if isinstance(data, dict) else None


def choice_records(job: BenchJob, record: Mapping[str, Any]) -> list[JSON]:
    """The predicted records of the choices of the question ``record`` carries (none when
    it carries none), each planned by the offline planner on the job's scene."""
    question = question_of(record)
    if question is None or record.get("status") != "rejected":
        return []
    from langrobot.planning.choosing import plan_choice
    from langrobot.planning.rules import RulesPlanner  # only a refusal that asks needs it

    scene = job.scene_spec()
    planner = RulesPlanner(scene)
    history = [dict(m) for m in job.history]
    out = []
    for n in range(1, len(question.choices) + 1):
        result = plan_choice(planner, scene, question, n, None, history)
        out.append(record_from_plan_result(result, scene, instruction=job.text))
    return out
