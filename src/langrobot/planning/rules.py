"""The offline planner: instruction -> task program -> validated plan, with no model and no network.

:class:`RulesPlanner` implements :class:`langrobot.runtime.InstructionPlanner`.
It parses the instruction with :func:`langrobot.planning.understand.parse_instruction`,
compiles the program on the current world state, and validates the plan. It
never raises for a bad instruction: a refusal comes back as the thesis's
refusal plan (:func:`langrobot.plans.refusal.refusal_plan`).
"""

from __future__ import annotations

import json
import logging
import time
from typing import Any

from langrobot.errors import LangrobotError, NotUnderstoodError, PlanningError
from langrobot.planning.asking import ask_did_you_mean, ask_open, reading_choice
from langrobot.planning.building.terms import InexpressibleError, OpenError
from langrobot.planning.compiling.compiler import CompileResult, compile_program
from langrobot.planning.english.grammar import english_grammar
from langrobot.planning.program import TaskProgram
from langrobot.planning.program.history import read_history
from langrobot.planning.understand import Understood, understand
from langrobot.plans.refusal import refusal_plan
from langrobot.plans.registry import Registry, load_registry
from langrobot.plans.validator import validate_plan
from langrobot.runtime import JSON, PlanResult, Question, QuestionKind, RefusalKind
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec
from langrobot.world.scene_map import state_from_scene_map
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)


def _stuck_at(exc: Exception | None) -> int | None:
    """Where a not-understood refusal says the planner stopped understanding."""
    return exc.stuck_at if isinstance(exc, NotUnderstoodError) else None


class RulesPlanner:
    """Deterministic planner over the cell's vocabulary (see docs/offline-planner.md)."""

    def __init__(self, scene: SceneSpec | None = None, registry: Registry | None = None) -> None:
        self.scene = scene or DEFAULT_SCENE
        """The scene planned on when :meth:`plan` gets no scene map."""
        self.registry = registry or load_registry()
        """The skill registry plans are checked against."""
        english_grammar()  # the grammar files are read and checked now, not at the first plan

    def plan(
        self,
        instruction: str,
        scene_map: JSON | None = None,
        history: list[JSON] | None = None,
    ) -> PlanResult:
        """Plan one instruction on ``scene_map`` (or on the planner's scene).

        ``history`` is the cell's move history (see ``InstructionPlanner``): "put it
        back", "undo that" and "the cubes you moved last time" refer to it.

        Never raises: a bad instruction, a broken scene map and (defensively) a bug in a
        lower layer all come back as a refusal plan.
        """
        started, cpu = time.perf_counter(), time.thread_time()
        try:
            result = self._plan(instruction, scene_map, history, started, asking=True)
        except Exception as exc:  # a bug below us must not crash a service loop
            log.exception("offline planner failed on %r", instruction)
            reason = f"internal error in the offline planner ({type(exc).__name__}: {exc})"
            result = self._result(refusal_plan(reason), started, kind=None)
        # the planning thread's own CPU time: wall time minus what other processes took
        # from it on a busy machine (docs/bench.md, "Planning time inside bench")
        result.planning["cpu_seconds"] = round(time.thread_time() - cpu, 6)
        return result

    def _plan(
        self,
        instruction: str,
        scene_map: JSON | None,
        history: list[JSON] | None,
        started: float,
        *,
        asking: bool,
    ) -> PlanResult:
        program_json: dict[str, Any] | None = None
        if not isinstance(instruction, str):
            return self._result(
                refusal_plan("the instruction must be text"), started, kind=RefusalKind.IMPOSSIBLE
            )
        try:
            state = (
                state_from_scene_map(scene_map)
                if scene_map is not None
                else WorldState.from_scene(self.scene)
            )
        except (LangrobotError, KeyError, TypeError, ValueError) as exc:
            return self._result(
                refusal_plan(f"the scene map is invalid: {exc}"),
                started,
                kind=RefusalKind.IMPOSSIBLE,
            )
        try:
            past = read_history(history)
        except PlanningError as exc:
            return self._result(
                refusal_plan(f"the move history is invalid: {exc}"),
                started,
                kind=RefusalKind.IMPOSSIBLE,
            )
        understood = understand(instruction, state, past if history is not None else None)
        corrections = [c.to_dict() for c in understood.corrections]
        for c in understood.corrections:
            log.info("%s", c.describe())
        if understood.refusal is not None or understood.program is None:
            exc = understood.refusal or PlanningError("the instruction cannot be planned")
            log.info("refused %r: %s", instruction, exc)
            kind = (
                RefusalKind.NOT_UNDERSTOOD
                if isinstance(exc, NotUnderstoodError)
                else RefusalKind.IMPOSSIBLE
            )
            refused = self._result(
                refusal_plan(str(exc)), started, kind=kind, corrections=corrections
            )
            if asking:

                def plan_wording(wording: str) -> PlanResult:
                    return self._plan(
                        wording, scene_map, history, time.perf_counter(), asking=False
                    )

                if isinstance(exc, OpenError):
                    refused.ask(ask_open(instruction, exc, state, plan_wording))
                elif kind is RefusalKind.NOT_UNDERSTOOD:
                    stuck = _stuck_at(exc)

                    def where_stuck(wording: str) -> int | None:
                        got = understand(wording, state, past if history is not None else None)
                        return _stuck_at(got.refusal)

                    refused.ask(ask_did_you_mean(instruction, plan_wording, stuck, where_stuck))
            return refused
        program = understood.program
        program_json = program.to_dict()
        compiled = compile_program(program, state, self.registry, history=past)
        ambiguity = self._ambiguity(understood, compiled, state)
        if ambiguity is not None:
            reason, question = ambiguity
            log.info("refused %r: %s", instruction, reason)
            return self._result(
                refusal_plan(reason),
                started,
                program_json,
                kind=RefusalKind.IMPOSSIBLE,
                corrections=corrections,
            ).ask(question)
        if not compiled.ok:
            log.info("refused %r: %s", instruction, compiled.reason)
            return self._result(
                refusal_plan(compiled.reason or "the task cannot be planned"),
                started,
                program_json,
                kind=RefusalKind.IMPOSSIBLE,
                corrections=corrections,
            )
        if not compiled.transfers:
            return self._result(
                refusal_plan(
                    "nothing to do: no cube in the scene matches what the instruction names"
                ),
                started,
                program_json,
                kind=RefusalKind.IMPOSSIBLE,
                corrections=corrections,
            )
        validation = validate_plan(compiled.plan, state, self.registry)
        if not validation.ok:  # the compiler validates; this is a second, independent check
            return self._result(
                refusal_plan(f"the compiled plan does not validate: {validation.message}"),
                started,
                program_json,
                validation.to_dict(),
                kind=RefusalKind.IMPOSSIBLE,
                corrections=corrections,
            )
        return self._result(
            compiled.plan,
            started,
            program_json,
            validation.to_dict(),
            corrections=corrections,
            notes=compiled.notes,
        )

    def _ambiguity(
        self, understood: Understood, compiled: CompileResult, state: WorldState
    ) -> tuple[str, Question | None] | None:
        """Why the instruction is refused as ambiguous: its readings lead to different plans
        (or one can be planned and another cannot); None when they all agree. With the
        reason comes the question whose choices are the readings that validate."""
        if not understood.alternatives or understood.program is None:
            return None
        # (description, compiled or None, why it cannot be done, its program)
        outcomes: list[tuple[str, CompileResult | None, str, TaskProgram | None]] = [
            (understood.reading, compiled, compiled.reason or "", understood.program)
        ]
        for alt in understood.alternatives:
            if alt.program is not None:
                got = compile_program(alt.program, state, self.registry)
                outcomes.append((alt.description, got, got.reason or "", alt.program))
            elif isinstance(alt.refusal, InexpressibleError):
                # a reading the program cannot say is still a reading: named, not dropped
                outcomes.append((alt.description, None, str(alt.refusal), None))
            # any other reading the builder refuses is no reading (the scene rules it out)
        done = [c for _, c, _, _ in outcomes if c is not None and c.ok]
        plans = {json.dumps(c.plan, sort_keys=True) for c in done}
        if len(outcomes) == 1 or (len(plans) <= 1 and len(done) == len(outcomes)):
            return None
        if not done:
            return None  # no reading can be planned: the first reading's own reason stands
        said = []
        for k, (description, c, why, _) in enumerate(outcomes, start=1):
            if c is not None and c.ok:
                what = ", ".join(
                    f"{t.cube} {t.source.value} -> {t.destination.value}" for t in c.transfers
                )
            else:
                what = f"cannot be done ({why})"
            said.append(f"({k}) {description}: {what}")
        reason = (
            "the instruction can be read in more than one way, with different results: "
            + "; ".join(said)
            + "; say which"
            + (
                " (for example, give each item its own 'from ...')"
                if any("'from " in d for d, _, _, _ in outcomes)
                else ""
            )
        )
        choices = []
        for description, c, _, program in outcomes:
            if c is not None and c.ok and program is not None:
                verdict = validate_plan(c.plan, state, self.registry).to_dict()
                choice = reading_choice(description, program.to_dict(), verdict)
                if choice is not None:
                    choices.append(choice)
        text = "which reading is meant? they lead to different moves"
        if any(c is None for _, c, _, _ in outcomes):
            text += "; a reading the task program cannot say (see the refusal) is not offered"
        return reason, Question(QuestionKind.WHICH_READING, text, tuple(choices))

    def plan_program(
        self,
        program: JSON,
        scene_map: JSON | None = None,
        history: list[JSON] | None = None,
    ) -> PlanResult:
        """Plan a task program (a reading chosen from a question) on ``scene_map``: it is
        compiled and validated like the program of an instruction. Never raises."""
        started = time.perf_counter()
        try:
            state = (
                state_from_scene_map(scene_map)
                if scene_map is not None
                else WorldState.from_scene(self.scene)
            )
            task = TaskProgram.from_dict(program)
            past = read_history(history)
        except (LangrobotError, KeyError, TypeError, ValueError) as exc:
            return self._result(
                refusal_plan(f"the chosen program cannot be planned: {exc}"),
                started,
                kind=RefusalKind.IMPOSSIBLE,
            )
        compiled = compile_program(task, state, self.registry, history=past)
        if not compiled.ok or not compiled.transfers:
            reason = compiled.reason or "nothing to do"
            return self._result(refusal_plan(reason), started, program, kind=RefusalKind.IMPOSSIBLE)
        validation = validate_plan(compiled.plan, state, self.registry)
        if not validation.ok:
            return self._result(
                refusal_plan(f"the compiled plan does not validate: {validation.message}"),
                started,
                program,
                validation.to_dict(),
                kind=RefusalKind.IMPOSSIBLE,
            )
        return self._result(compiled.plan, started, program, validation.to_dict())

    @staticmethod
    def _result(
        plan: JSON,
        started: float,
        program: JSON | None = None,
        validation: JSON | None = None,
        *,
        kind: RefusalKind | None = None,
        corrections: list[JSON] | None = None,
        notes: list[str] | None = None,
    ) -> PlanResult:
        return PlanResult.of(
            plan,
            planner="rules",
            seconds=time.perf_counter() - started,
            program=program,
            validation=validation,
            refusal_kind=kind,
            # misspelt words read as vocabulary words (run record: planning)
            # how the plan was found, when it was planned as a goal (docs/goals.md)
            extra={
                **({"corrections": corrections} if corrections else {}),
                **({"notes": list(notes)} if notes else {}),
            }
            or None,
        )
