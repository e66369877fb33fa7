"""The LLM planner: prompt, answer, check, repair; nothing unchecked leaves it.

:class:`LLMPlanner` implements :class:`langrobot.runtime.InstructionPlanner`. For one
instruction it builds the prompt (:mod:`.prompt`), asks the model (:mod:`.client`),
takes the JSON out of the answer (:mod:`.answer`) and checks it: in ``program`` mode
the compiler turns the task program into a skill plan on the current world state; in
``skills`` mode the answer is the plan. Either way the plan goes through the
validator. A rejected answer's problems go back to the model, up to ``attempts``
answers. A refusal of the model (``{"warning": ...}``) is passed on as a refusal. A
server that cannot be used gives a refusal of kind ``unavailable``. It never raises
for what the model or the server does, and the record keeps every attempt.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from langrobot.errors import LangrobotError, LLMError
from langrobot.planning.asking import effect_of
from langrobot.planning.compiling.compiler import compile_json
from langrobot.planning.llm.answer import (
    MAX_QUESTION_CHOICES,
    AnswerError,
    answer_schema,
    answer_token_budget,
    drop_nulls,
    extract_json,
    program_size_problem,
    strict_schema,
)
from langrobot.planning.llm.cache import ResponseCache
from langrobot.planning.llm.client import AnswerTooLargeError, ChatClient, Completion, Progress
from langrobot.planning.llm.config import LLMConfig, LLMMode
from langrobot.planning.llm.prompt import Prompt, build_prompt, repair_messages
from langrobot.planning.rules import refusal_plan, state_from_scene_map
from langrobot.plans.registry import Registry, load_registry
from langrobot.plans.validator import validate_plan
from langrobot.runtime import JSON, Choice, PlanResult, Question, QuestionKind, RefusalKind
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)


@dataclass
class Attempt:
    """One answer of the model and what langrobot made of it (run record ``planning.log``)."""

    answer: str
    errors: list[str] = field(default_factory=list)
    prompt_tokens: int = 0
    completion_tokens: int = 0
    seconds: float = 0.0
    output: str | None = None
    cached: bool = False
    finish_reason: str | None = None

    def to_dict(self, limit: int) -> JSON:
        cut = len(self.answer) > limit
        return {
            "answer": self.answer[:limit] + (" ...(cut)" if cut else ""),
            "answer_chars": len(self.answer),
            "errors": list(self.errors),
            "prompt_tokens": self.prompt_tokens,
            "completion_tokens": self.completion_tokens,
            "seconds": self.seconds,
            "output": self.output,
            "cached": self.cached,
            "finish_reason": self.finish_reason,
        }


@dataclass
class _Verdict:
    plan: JSON | None = None
    program: JSON | None = None
    validation: JSON | None = None
    warning: str | None = None
    errors: list[str] = field(default_factory=list)
    question: Question | None = None


class LLMPlanner:
    """Plans with a model on any OpenAI-compatible server (see docs/llm.md)."""

    def __init__(
        self,
        config: LLMConfig,
        *,
        scene: SceneSpec | None = None,
        registry: Registry | None = None,
        client: ChatClient | None = None,
        progress: Progress | None = None,
    ) -> None:
        self.config = config
        self.progress = progress
        """Told the tokens written so far while an answer streams in (the CLI's progress line)."""
        self.scene = scene or DEFAULT_SCENE
        """The scene planned on when :meth:`plan` gets no scene map."""
        self.registry = registry or load_registry()
        cache = ResponseCache(config.cache_dir) if config.cache_dir else None
        self.client = client or ChatClient(config, cache=cache)
        self.schema = strict_schema(answer_schema(config.mode, self.registry))
        """The strict answer schema sent as ``response_format`` (while the server takes it)."""

    @property
    def planner_info(self) -> JSON:
        return {"name": "llm", "model": self.config.model, "host": self.config.host}

    def prompt(
        self, instruction: str, scene_map: JSON | None = None, history: Sequence[JSON] | None = None
    ) -> Prompt:
        """The first request's messages (``langrobot plan --show-prompt``)."""
        return build_prompt(
            instruction,
            self._state(scene_map),
            history,
            mode=self.config.mode,
            registry=self.registry,
            history_limit=self.config.history_limit,
        )

    def request_body(self, prompt: Prompt, scene_map: JSON | None = None) -> JSON:
        """The exact request body the first attempt would send now."""
        return self.client.request_body(
            prompt.messages, self.schema, self.max_tokens(self._state(scene_map))
        )

    def plan(
        self,
        instruction: str,
        scene_map: JSON | None = None,
        history: list[JSON] | None = None,
    ) -> PlanResult:
        """Plan ``instruction`` on ``scene_map`` with the cell's move ``history``."""
        started = time.perf_counter()
        deadline = time.monotonic() + self.config.deadline_s
        attempts: list[Attempt] = []
        prompt_chars = 0
        try:
            if not isinstance(instruction, str) or not instruction.strip():
                return self._result(
                    refusal_plan("the instruction is empty"),
                    started,
                    attempts,
                    0,
                    kind=RefusalKind.IMPOSSIBLE,
                )
            state = self._state(scene_map)
            prompt = build_prompt(
                instruction,
                state,
                history,
                mode=self.config.mode,
                registry=self.registry,
                history_limit=self.config.history_limit,
            )
            prompt_chars = prompt.chars
            return self._loop(prompt, state, started, attempts, deadline)
        except LLMError as exc:
            reason = self.client.redact(str(exc))
            log.warning("LLM planning failed: %s", reason)
            return self._result(
                refusal_plan(f"the LLM planner failed: {reason}; nothing was executed"),
                started,
                attempts,
                prompt_chars,
                kind=RefusalKind.UNAVAILABLE,
            )
        except (LangrobotError, KeyError, TypeError, ValueError) as exc:
            return self._result(
                refusal_plan(f"the scene map is invalid: {exc}"),
                started,
                attempts,
                prompt_chars,
                kind=RefusalKind.IMPOSSIBLE,
            )

    # --- internals -----------------------------------------------------------------

    def _state(self, scene_map: JSON | None) -> WorldState:
        if scene_map is None:
            return WorldState.from_scene(self.scene)
        return state_from_scene_map(scene_map)

    def max_tokens(self, state: WorldState) -> int:
        """The completion budget on ``state``: sized to the answer
        (:func:`~langrobot.planning.llm.answer.answer_token_budget`), at most the config's."""
        budget = answer_token_budget(self.config.mode, state, self.registry)
        return min(budget, self.config.max_tokens or budget)

    def _loop(
        self,
        prompt: Prompt,
        state: WorldState,
        started: float,
        attempts: list[Attempt],
        deadline: float,
    ) -> PlanResult:
        messages = list(prompt.messages)
        limit = self.config.max_recorded_chars
        max_tokens = self.max_tokens(state)
        for n in range(1, self.config.attempts + 1):
            try:
                completion = self.client.complete(
                    messages,
                    self.schema,
                    max_tokens=max_tokens,
                    deadline=deadline,
                    progress=self.progress,
                )
            except AnswerTooLargeError as exc:
                attempts.append(
                    Attempt(answer="", errors=[str(exc)], output=self.client.output.value)
                )
                messages += repair_messages(
                    "(an answer too large to read)",
                    [f"{exc}; answer with one short JSON object"],
                    limit,
                )
                continue
            attempt = _attempt(completion)
            attempts.append(attempt)
            verdict = self._check(completion, state, max_tokens)
            attempt.errors = verdict.errors
            if verdict.warning is not None:
                log.info("the model refused: %s", verdict.warning)
                return self._result(
                    refusal_plan(verdict.warning),
                    started,
                    attempts,
                    prompt.chars,
                    program=verdict.program,
                )
            if verdict.question is not None:
                log.info("the model asks: %s", verdict.question.text)
                return self._result(
                    refusal_plan(f"the instruction leaves a question: {verdict.question.text}"),
                    started,
                    attempts,
                    prompt.chars,
                    kind=RefusalKind.IMPOSSIBLE,
                ).ask(verdict.question)
            if verdict.plan is not None:
                return self._result(
                    verdict.plan,
                    started,
                    attempts,
                    prompt.chars,
                    program=verdict.program,
                    validation=verdict.validation,
                )
            log.info("answer %d rejected: %s", n, "; ".join(verdict.errors))
            messages += repair_messages(completion.content, verdict.errors, limit)
        last = attempts[-1].errors if attempts else ["no answer"]
        reason = (
            f"the model gave no valid plan in {len(attempts)} attempt(s); "
            f"last problem: {'; '.join(last)}"
        )
        return self._result(refusal_plan(reason), started, attempts, prompt.chars)

    def _check(self, completion: Completion, state: WorldState, max_tokens: int) -> _Verdict:
        if completion.refusal:
            return _Verdict(warning=completion.refusal)
        problems: list[str] = []
        if completion.finish_reason == "length":
            problems.append(
                f"the answer was cut off at the token limit ({max_tokens} tokens); "
                "write a shorter answer"
            )
        try:
            data = drop_nulls(extract_json(completion.content))
        except AnswerError as exc:
            return _Verdict(errors=[*problems, f"{exc}; answer with one JSON object"])
        warning = data.get("warning")
        if isinstance(warning, str) and warning.strip():
            return _Verdict(warning=warning.strip())
        data.pop("warning", None)
        if self.config.mode is LLMMode.PROGRAM:
            if "question" in data or "choices" in data:
                return self._check_question(data, state)
            return self._check_program(data, state)
        return self._check_plan(data, state)

    def _check_question(self, data: JSON, state: WorldState) -> _Verdict:
        """A question of the model, checked as strictly as a program: each choice's
        program must compile, move something and validate, and no two choices may
        predict the same moves; else the answer is rejected and sent back."""
        text = data.get("question")
        choices = data.get("choices")
        if not isinstance(text, str) or not text.strip():
            return _Verdict(errors=['a question needs its text in "question"'])
        if not isinstance(choices, list) or not 2 <= len(choices) <= MAX_QUESTION_CHOICES:
            return _Verdict(
                errors=[f'a question needs 2 to {MAX_QUESTION_CHOICES} "choices", each a program']
            )
        offered: list[Choice] = []
        errors: list[str] = []
        seen: dict[tuple[str, ...], int] = {}
        for n, choice in enumerate(choices, start=1):
            label = choice.get("label") if isinstance(choice, dict) else None
            program = choice.get("program") if isinstance(choice, dict) else None
            if not isinstance(label, str) or not label.strip() or not isinstance(program, dict):
                errors.append(f'choice {n}: give a "label" and its "program"')
                continue
            verdict = self._check_program(program, state)
            if verdict.plan is None:
                errors += [f"choice {n} ({label}): {e}" for e in verdict.errors]
                continue
            effect = effect_of(verdict.validation)
            if effect in seen:
                errors.append(
                    f"choices {seen[effect]} and {n} predict the same moves; "
                    "offer readings with different results"
                )
                continue
            seen[effect] = n
            offered.append(Choice(label=label.strip(), effect=effect, program=program))
        if errors:
            return _Verdict(errors=errors)
        return _Verdict(question=Question(QuestionKind.WHICH_READING, text.strip(), tuple(offered)))

    def _check_program(self, data: JSON, state: WorldState) -> _Verdict:
        if "children" in data and "steps" not in data:
            return _Verdict(
                errors=[
                    'this answer is a skill plan ("children"); answer with a task program '
                    '{"steps": [...]} as described'
                ]
            )
        too_large = program_size_problem(data)
        if too_large is not None:
            return _Verdict(errors=[too_large])
        compiled = compile_json(data, state, self.registry)
        if not compiled.ok:
            return _Verdict(
                program=data, errors=[compiled.reason or "the program cannot be planned"]
            )
        if not compiled.transfers:
            return _Verdict(
                program=data,
                errors=[
                    "the program moves no cube; if the instruction asks for nothing the cell "
                    "can do, answer with a warning"
                ],
            )
        validation = validate_plan(compiled.plan, state, self.registry)
        if not validation.ok:
            return _Verdict(
                program=data, errors=[f"the compiled plan does not validate: {validation.message}"]
            )
        return _Verdict(plan=compiled.plan, program=data, validation=validation.to_dict())

    def _check_plan(self, data: JSON, state: WorldState) -> _Verdict:
        validation = validate_plan(data, state, self.registry)
        if not validation.ok:
            return _Verdict(errors=[str(e) for e in validation.errors] or [validation.message])
        return _Verdict(plan=data, validation=validation.to_dict())

    def _result(
        self,
        plan: JSON,
        started: float,
        attempts: list[Attempt],
        prompt_chars: int,
        *,
        program: JSON | None = None,
        validation: JSON | None = None,
        kind: RefusalKind | None = None,
    ) -> PlanResult:
        limit = self.config.max_recorded_chars
        planning: dict[str, Any] = {
            "attempts": len(attempts),
            "seconds": round(time.perf_counter() - started, 6),
            "prompt_tokens": sum(a.prompt_tokens for a in attempts),
            "completion_tokens": sum(a.completion_tokens for a in attempts),
            "mode": self.config.mode.value,
            "output": self.client.output.value,
            "prompt_chars": prompt_chars,
            "cached": sum(1 for a in attempts if a.cached),
            "log": [a.to_dict(limit) for a in attempts],
        }
        if kind is RefusalKind.UNAVAILABLE:
            planning["error"] = plan["warning"]
        return PlanResult(
            plan=plan,
            planner=self.planner_info,
            planning=planning,
            program=program,
            validation=validation,
            refusal_kind=kind if "warning" in plan else None,
        )


def _attempt(c: Completion) -> Attempt:
    return Attempt(
        answer=c.content if not c.refusal else f"(refusal) {c.refusal}",
        prompt_tokens=c.prompt_tokens,
        completion_tokens=c.completion_tokens,
        seconds=c.seconds,
        output=c.output.value,
        cached=c.cached,
        finish_reason=c.finish_reason,
    )
