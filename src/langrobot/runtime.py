"""The contracts between the layers that run as services.

The bus (Redis services) only knows these two roles; the concrete planner
(rules or LLM) and the concrete executor (one simulated cell) implement them.
Everything crossing them is plain JSON-able data, so it can travel through Redis.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Protocol, runtime_checkable

JSON = dict[str, Any]
"""A JSON object as it crosses a layer: the one alias every layer imports from here."""


REFUSAL_PREFIX = "instruction unclear or invalid: "
"""The thesis's refusal text starts with this."""


def refusal_plan(reason: str) -> JSON:
    """The thesis's refusal plan for ``reason``: ``{"warning": REFUSAL_PREFIX + reason}``
    (the prefix is added once, never twice)."""
    text = reason if reason.startswith(REFUSAL_PREFIX) else REFUSAL_PREFIX + reason
    return {"warning": text}


class RefusalKind(StrEnum):
    """Why a planner refused, when it knows (``PlanResult.refusal_kind``).

    ``--planner auto`` asks the LLM only after a ``NOT_UNDERSTOOD`` refusal of the
    offline planner; an ``IMPOSSIBLE`` one is final.
    """

    NOT_UNDERSTOOD = "not_understood"
    """The planner could not account for the words (a word outside its vocabulary, no
    grammar rule fits). Another planner may understand them."""
    IMPOSSIBLE = "impossible"
    """The words were understood, but the task cannot or must not be done here: more
    cubes than the scene has, an ambiguous reference, a skill the cell lacks, an attempt
    to change the planner's rules."""
    UNAVAILABLE = "unavailable"
    """The planner could not plan at all (its LLM server failed or is misconfigured);
    the same instruction may succeed later."""


class QuestionKind(StrEnum):
    """What a planner asks instead of refusing (``PlanResult.question``; docs/asking.md)."""

    WHICH_READING = "which_reading"
    """The words have several readings with different plans (an ambiguous reference,
    attachment or scope): which one is meant?"""
    MISSING = "missing"
    """A slot has no value (where a stack goes): which of the values the cell allows?"""
    DID_YOU_MEAN = "did_you_mean"
    """The instruction was not understood: is it one of these that are?"""


NONE_OF_THESE = "none of these"
"""The answer 0 of every question: no choice is taken and the refusal stands."""


@dataclass(frozen=True)
class Choice:
    """One answer to a :class:`Question`: its plan was compiled and validated before it
    was offered."""

    label: str
    """The choice in words ("green-1, in the center zone")."""
    effect: tuple[str, ...]
    """Its predicted moves in words ("move green-1 from the center zone to the red plane")."""
    instruction: str | None = None
    """The wording that selects it (planned as any instruction), when there is one."""
    program: JSON | None = None
    """The task program that selects it, when no wording does (a reading of the words)."""

    def to_dict(self) -> JSON:
        return {
            "label": self.label,
            "effect": list(self.effect),
            "instruction": self.instruction,
            "program": self.program,
        }

    @classmethod
    def from_dict(cls, data: JSON) -> Choice:
        return cls(
            label=str(data["label"]),
            effect=tuple(str(e) for e in data.get("effect") or ()),
            instruction=data.get("instruction"),
            program=data.get("program"),
        )


@dataclass(frozen=True)
class Question:
    """What a planner asks instead of refusing outright: the refusal stands (nothing
    moves) until one of ``choices`` is picked and re-planned through the validator."""

    kind: QuestionKind
    text: str
    """The question ("which green cube: 'the green cube' matches 2 cubes?")."""
    choices: tuple[Choice, ...]

    def to_dict(self) -> JSON:
        return {
            "kind": self.kind.value,
            "text": self.text,
            "choices": [c.to_dict() for c in self.choices],
        }

    @classmethod
    def from_dict(cls, data: JSON) -> Question:
        return cls(
            kind=QuestionKind(data["kind"]),
            text=str(data["text"]),
            choices=tuple(Choice.from_dict(c) for c in data.get("choices") or ()),
        )

    def describe(self, *, option: str | None = "--choose") -> list[str]:
        """The question and its numbered choices, as lines of text; ``option`` (when
        given) is the command-line option that takes a choice by its number."""
        lines = [f"question: {self.text}"]
        for n, c in enumerate(self.choices, start=1):
            if c.instruction == c.label:  # the choice is its wording ("did you mean?")
                how = [f"{option} {n}"] if option else []
            else:
                how = [f"say {c.instruction!r}" if c.instruction else "the reading's program"]
                how += [f"{option} {n}"] if option else []
            lines.append(f"  {n}. {c.label}" + (f" ({'; '.join(how)})" if how else ""))
            shown = c.effect if len(c.effect) <= 4 else c.effect[:3]
            lines.extend(f"       {e}" for e in shown)
            if len(shown) < len(c.effect):
                lines.append(f"       ... and {len(c.effect) - len(shown)} more moves")
        if self.kind is QuestionKind.DID_YOU_MEAN:
            lines.append(f"  0. {NONE_OF_THESE} (the refusal stands)")
        return lines


@dataclass
class PlanResult:
    """What a planner returns for one instruction."""

    plan: JSON
    """The thesis's plan JSON (``{"children": [...]}``) or a refusal (``{"warning": ...}``)."""
    planner: JSON
    """``{"name": "rules" | "llm", "model": str | None}`` (run record field ``planner``);
    the LLM planner adds ``host`` (never the key)."""
    planning: JSON
    """``{"attempts", "seconds", "prompt_tokens", "completion_tokens"}`` (run record field);
    the LLM planner adds ``mode``, ``output`` and ``log`` (docs/llm.md)."""
    program: JSON | None = None
    """The task program the plan was compiled from, when there is one."""
    validation: JSON | None = None
    """The validator's verdict: ``{"ok": bool, "errors": [...], "predicted_final": {...}}``."""
    refusal_kind: RefusalKind | None = None
    """For a refusal: why, when the planner knows (None: not classified)."""

    @property
    def refused(self) -> bool:
        return "warning" in self.plan

    @property
    def question(self) -> Question | None:
        """What the planner asks instead of refusing outright (a refusal may carry one,
        as ``planning["question"]``, so the run record and the bus keep it unchanged)."""
        data = self.planning.get("question")
        return Question.from_dict(data) if isinstance(data, dict) else None

    def ask(self, question: Question | None) -> PlanResult:
        """This refusal, carrying ``question`` (None or no choices: unchanged)."""
        if question is not None and question.choices and self.refused:
            self.planning["question"] = question.to_dict()
        return self

    @classmethod
    def of(
        cls,
        plan: JSON,
        *,
        planner: str,
        attempts: int = 1,
        seconds: float = 0.0,
        program: JSON | None = None,
        validation: JSON | None = None,
        refusal_kind: RefusalKind | None = None,
        extra: JSON | None = None,
    ) -> PlanResult:
        """A result that cost no LLM tokens (``planner`` is the ``name``, ``model`` is
        None). ``attempts`` is 0 for a plan no planner made (written by hand, received
        on ``json_commands``); ``extra`` adds fields to ``planning`` (e.g. the offline
        planner's ``corrections``)."""
        planning: JSON = {
            "attempts": attempts,
            "seconds": round(seconds, 6),
            "prompt_tokens": 0,
            "completion_tokens": 0,
        }
        if extra:
            planning.update(extra)
        return cls(
            plan=plan,
            planner={"name": planner, "model": None},
            planning=planning,
            program=program,
            validation=validation,
            refusal_kind=refusal_kind,
        )

    @classmethod
    def refusal(
        cls,
        reason: str,
        *,
        planner: str,
        seconds: float = 0.0,
        attempts: int = 1,
        kind: RefusalKind | None = None,
    ) -> PlanResult:
        """The refusal of ``reason`` (:func:`refusal_plan`) by ``planner``, which spent
        ``seconds`` and no tokens on it: how every planner that is not the LLM's, and
        every service that plans for one, says no."""
        return cls.of(
            refusal_plan(reason),
            planner=planner,
            attempts=attempts,
            seconds=seconds,
            refusal_kind=kind,
        )


HISTORY_LIMIT = 200
"""How many of the latest moves a planner is given as the cell's move history."""


class InstructionPlanner(Protocol):
    """Turns an instruction into a validated plan, given what the cell looks like now."""

    def plan(
        self,
        instruction: str,
        scene_map: JSON | None,
        history: list[JSON] | None = None,
    ) -> PlanResult:
        """Plan ``instruction`` on ``scene_map`` (the executor's scene map JSON).

        ``history`` is the cell's move history, oldest first (the thesis's
        ``history.json``: ``{"cube", "color", "from", "to", ...}`` per move, from
        the ground truth of earlier runs), so that "put it back" can refer to an
        earlier instruction. ``None`` means no history is known.
        """
        ...


@runtime_checkable
class ProgramPlanner(InstructionPlanner, Protocol):
    """A planner that also plans a task program directly (a reading chosen from one of its
    questions), compiled and validated like the program of an instruction."""

    def plan_program(
        self,
        program: JSON,
        scene_map: JSON | None = None,
        history: list[JSON] | None = None,
    ) -> PlanResult:
        """Plan ``program`` on ``scene_map``; never raises."""
        ...


def _noop(_: JSON) -> None:
    return None


@dataclass(frozen=True)
class Pace:
    """How fast a run is ticked against the wall clock (docs/execution.md "Pacing").

    Pacing only waits: the ticks, the simulated times and the record (apart from its
    wall-clock timings) are the same at every speed."""

    speed: float | None = None
    """Simulated seconds per wall second (1.0: real time); None: as fast as possible."""
    paused: bool = False
    """No tick runs until resumed (a stop is still obeyed)."""

    def to_dict(self) -> JSON:
        return {"speed": self.speed, "paused": self.paused}

    @classmethod
    def from_dict(cls, data: Any) -> Pace:
        """A pace from its JSON form; anything unreadable is as fast as possible."""
        if not isinstance(data, dict):
            return cls()
        speed = data.get("speed")
        ok = isinstance(speed, int | float) and not isinstance(speed, bool) and 0 < speed < 1e6
        return cls(speed=float(speed) if ok else None, paused=data.get("paused") is True)

    def describe(self) -> str:
        """``real time``, ``x10``, ``as fast as possible`` (and ``, paused``)."""
        if self.speed is None:
            text = "as fast as possible"
        elif self.speed == 1.0:
            text = "real time"
        else:
            text = f"x{self.speed:g}"
        return text + (", paused" if self.paused else "")


def parse_speed(text: str) -> Pace:
    """``--speed``: ``1`` (or ``real``, ``realtime``), ``2``, ``x10``, ``max`` (or ``0``):
    a :class:`Pace` (``ValueError`` saying what is allowed)."""
    word = text.strip().lower().removeprefix("x")
    if word in ("max", "fast", "0", "inf"):
        return Pace()
    if word in ("real", "realtime", "real-time"):
        return Pace(speed=1.0)
    try:
        speed = float(word)
    except ValueError:
        speed = -1.0
    if not 0.01 <= speed <= 1000:
        raise ValueError(
            f"a speed is a factor of real time from 0.01 to 1000 (1 = real time, x10) or "
            f"'max', got {text[:40]!r}"
        )
    return Pace(speed=speed)


def _no_pace() -> Pace | None:
    return None


@dataclass
class ExecutionHooks:
    """How a caller watches and controls one execution. All callbacks are optional."""

    on_event: Callable[[JSON], None] = _noop
    """Called with each execution event: ``{"type": "step_started" | "step_ended" |
    "tick" | "move" | "recovery" | "error", ...}``."""
    on_tick: Callable[[JSON], None] = _noop
    """Called after every tree tick with ``{"tick": n, "nodes": [...], "blackboard": {...}}``."""
    should_stop: Callable[[], bool] = field(default=lambda: False)
    """Polled once per tick; True halts the tree at that tick (status ``failed``, reason ``stopped``)."""
    wants_snapshot: Callable[[], bool] = field(default=lambda: True)
    """Asked after a tick, before :attr:`on_tick`: whether this tick's ``nodes`` and
    ``blackboard`` will be used. When False the executor passes only ``{"tick": n}``,
    except on a tick that changed a node's status or ended the run, and before it
    returns after a stop: those always come with their snapshot, so the last one a
    hook keeps is never stale."""
    pace: Callable[[], Pace | None] = _no_pace
    """Asked after every tick: how fast to go on (None: as fast as possible, unpaced).
    The executor waits against the simulated clock (:class:`langrobot.bt.pacing.Pacer`)."""

    @property
    def watches_ticks(self) -> bool:
        """Whether :attr:`on_tick` was given: without it, an executor need not gather every
        node's status and the blackboard after each tick."""
        return self.on_tick is not _noop

    @property
    def paces(self) -> bool:
        """Whether :attr:`pace` was given: without it, the run is not paced at all."""
        return self.pace is not _no_pace


class PlanExecutor(Protocol):
    """Owns one robot cell; executes plans one at a time and returns the run record."""

    def execute(
        self,
        plan: JSON,
        *,
        instruction: str | None = None,
        planning: PlanResult | None = None,
        hooks: ExecutionHooks | None = None,
    ) -> JSON:
        """Validate and run ``plan``; return the run record (docs/architecture.md "The run record").

        A refusal or an invalid plan returns a record with status ``rejected`` and
        moves nothing.
        """
        ...

    def scene_map(self) -> JSON:
        """The persisted scene map (perception + memory) in its JSON form."""
        ...
