"""Answering a planner's question from the command line: ``--choose N`` and ``--ask``.

A refusal may carry a question (``PlanResult.question``, docs/asking.md). By default
``plan`` and ``run`` stay non-interactive: the refusal is printed with its numbered
choices and the command exits 3. ``--choose N`` re-plans choice N through the planner
and the validator (its wording as an instruction, or its program) and goes on with that
plan; ``--ask`` asks on a terminal. Nothing moves until a choice is picked.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from langrobot.planning.choosing import plan_choice
from langrobot.runtime import JSON, InstructionPlanner, PlanResult, Question
from langrobot.world.scene import SceneSpec

Prompt = Callable[[Question], int | None]
"""Asks the person: the number picked, or None (no answer)."""


def add_answer_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--choose",
        type=int,
        metavar="N",
        help="when the planner asks a question, take its choice N (re-planned and validated; "
        "0: none of these, the refusal stands)",
    )
    g.add_argument(
        "--ask",
        action="store_true",
        help="when the planner asks a question and stdin is a terminal, ask for the choice",
    )


def terminal_prompt(question: Question) -> int | None:
    """Show the question on stderr and read a number from a terminal (None otherwise)."""
    if not sys.stdin.isatty():
        return None
    for line in question.describe(option=None):
        print(line, file=sys.stderr)
    while True:
        print(f"answer 1-{len(question.choices)} (0 or Enter: none): ", end="", file=sys.stderr)
        sys.stderr.flush()
        try:
            text = input().strip()
        except EOFError:
            return None
        if not text or text == "0":  # none of these: the refusal stands
            return None
        if text.isdigit() and 1 <= int(text) <= len(question.choices):
            return int(text)
        print(f"not a choice: {text!r}", file=sys.stderr)


class AnsweringPlanner:
    """An :class:`InstructionPlanner` that answers its planner's questions: a fixed choice
    (``choose``) or one asked for (``prompt``). The result of a chosen answer is the
    re-planned choice, with ``planning["asked"]`` holding the question and the answer."""

    def __init__(
        self,
        planner: InstructionPlanner,
        scene: SceneSpec | None,
        *,
        choose: int | None = None,
        prompt: Prompt | None = None,
    ) -> None:
        self.planner = planner
        self.scene = scene
        self.choose = choose
        self.prompt = prompt

    def plan(
        self, instruction: str, scene_map: JSON | None, history: list[JSON] | None = None
    ) -> PlanResult:
        result = self.planner.plan(instruction, scene_map, history)
        question = result.question
        if question is None:
            return result
        n = self.choose if self.choose is not None else (self.prompt and self.prompt(question))
        if not n:  # no answer, or 0: none of these (the refusal stands)
            return result
        return plan_choice(self.planner, self.scene, question, n, scene_map, history)


def question_lines(
    planning: JSON | None,
    how: str = "(answer with --choose N or --ask)",
    *,
    option: str | None = "--choose",
) -> list[str]:
    """The question a refusal carries, as numbered lines and ``how`` to answer it (none
    when it carries none); ``option`` as in :meth:`Question.describe`."""
    data = (planning or {}).get("question")
    if not isinstance(data, dict):
        return []
    return [*Question.from_dict(data).describe(option=option), how]


def answered_lines(planning: JSON | None) -> list[str]:
    """What was asked and answered, when a choice was taken."""
    asked = (planning or {}).get("asked")
    if not isinstance(asked, dict):
        return []
    q = Question.from_dict(asked["question"])
    n = int(asked["answer"])
    if not 1 <= n <= len(q.choices):  # a typed instruction instead of a choice
        return [f"asked: {q.text}", f"answer (typed): {asked.get('typed')}"]
    return [f"asked: {q.text}", f"answer: {n}. {q.choices[n - 1].label}"]
