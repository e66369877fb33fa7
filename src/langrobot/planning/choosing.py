"""Taking an answer to a planner's question: the choice planned again through the validator.

A question's choices were planned and validated when they were offered, on the scene of
that moment. The answer is planned again, on the scene as it is now: choice ``n``'s
wording by the planner that asked (its program by the planner's ``plan_program``, or the
offline planner's), or a typed instruction like any instruction. Only that plan can run;
``planning["asked"]`` keeps the question and the answer (docs/asking.md).
"""

from __future__ import annotations

from langrobot.planning.words.lexicon import normalize
from langrobot.runtime import JSON, InstructionPlanner, PlanResult, ProgramPlanner, Question
from langrobot.world.scene import SceneSpec


def choice_problem(question: Question, n: int) -> str | None:
    """Why ``n`` is not a choice of ``question`` (listing the valid ones), or None."""
    if 1 <= n <= len(question.choices):
        return None
    valid = "; ".join(f"{i}. {c.label}" for i, c in enumerate(question.choices, start=1))
    return (
        f"choice {n} is not one of the question's {len(question.choices)} choices "
        f"(1-{len(question.choices)}): {valid}"
    )


def choice_number(question: Question, answer: int | str) -> int | None:
    """The number (from 1) of the choice ``answer`` names: its number, or its label or
    wording (case, spelling and spacing aside); None when it names none. A suite task's
    ``answers`` are read so (docs/suites.md)."""
    if isinstance(answer, int) or str(answer).strip().isdigit():
        n = int(answer)
        return n if choice_problem(question, n) is None else None
    said = normalize(str(answer)).strip(" .!")
    for n, c in enumerate(question.choices, start=1):
        names = [c.label] + ([c.instruction] if c.instruction else [])
        if any(normalize(name).strip(" .!") == said for name in names):
            return n
    return None


def plan_choice(
    planner: InstructionPlanner,
    scene: SceneSpec | None,
    question: Question,
    n: int,
    scene_map: JSON | None,
    history: list[JSON] | None = None,
) -> PlanResult:
    """Choice ``n`` (1-based) of ``question``, re-planned through the validator; a number
    that is not a choice gives a refusal naming the valid ones (carrying the question)."""
    problem = choice_problem(question, n)
    if problem is not None:
        return PlanResult.refusal(problem, planner="rules").ask(question)
    choice = question.choices[n - 1]
    if choice.instruction is not None:
        result = planner.plan(choice.instruction, scene_map, history)
    else:
        if isinstance(planner, ProgramPlanner):
            by_program: ProgramPlanner = planner
        else:
            from langrobot.planning.rules import RulesPlanner

            by_program = RulesPlanner(scene)
        result = by_program.plan_program(choice.program or {}, scene_map, history)
    result.planning["asked"] = {"question": question.to_dict(), "answer": n}
    return result


def plan_typed(
    planner: InstructionPlanner,
    question: Question,
    text: str,
    scene_map: JSON | None,
    history: list[JSON] | None = None,
) -> PlanResult:
    """A typed answer (an instruction instead of a choice's number), planned like any
    instruction; ``asked`` records it with ``answer`` 0 ("none of the choices")."""
    result = planner.plan(text, scene_map, history)
    result.planning["asked"] = {"question": question.to_dict(), "answer": 0, "typed": text}
    return result
