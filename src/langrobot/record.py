"""The run record: one typed definition, its JSON form and its JSON Schema.

Every execution, from the command line, a service or a benchmark, produces one
record (docs/architecture.md "The run record"). :class:`RunRecord` and the dataclasses it
holds are the only place its fields are written down:

- the executor, the bus and the benchmark build records with :meth:`RunRecord.new`
  and :meth:`RunRecord.unknown_outcome`, and finish them with :func:`conform`,
  which refuses a key the dataclasses do not declare;
- :meth:`RunRecord.to_json` / :meth:`RunRecord.from_json` convert to and from the
  JSON form that Redis, files and ``--json`` carry;
- :func:`run_record_schema` generates the JSON Schema (draft 2020-12) from the
  dataclasses and their attribute docstrings; ``scripts/export_record_schema.py``
  publishes it as ``docs/run-record.schema.json`` and a test keeps the file current.

Adding a field is a one-place change: add it (with a default and a docstring) to
the dataclass here, regenerate the schema, and set it where the record is filled in.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cache
from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, TypeAdapter

from langrobot.runtime import JSON

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

_CONFIG = ConfigDict(extra="forbid", json_schema_serialization_defaults_required=True)
"""Unknown keys are errors. What every record check and conversion uses."""
_SCHEMA_CONFIG = ConfigDict(_CONFIG, use_attribute_docstrings=True)
"""For the JSON Schema only: the attribute docstrings become its descriptions (reading
them parses this module's source, which would cost every run a large part of its
record's time; no check depends on them)."""

Status = Literal["succeeded", "failed", "rejected"]


@dataclass
class SceneRecord:
    """The scene the execution started from: a scene file's content (``seed``, ``cubes``)."""

    __pydantic_config__ = _CONFIG

    seed: int
    """Seed of the positions inside zones, of random spots and of perception noise."""
    cubes: dict[str, list[str]]
    """Location name -> cube colours (plates bottom -> top); unnamed locations are empty."""


@dataclass
class PlannerRecord:
    """Who wrote the plan."""

    __pydantic_config__ = _CONFIG

    name: str
    """``rules`` (offline planner), ``llm`` or ``manual`` (a hand-written plan)."""
    model: str | None = None
    """The LLM's model name with ``llm``; null otherwise."""
    host: str | None = None
    """With ``llm``: the LLM server's host (and port); never a key, user or path."""
    auto: bool = False
    """The planner was chosen by ``--planner auto`` (the LLM only when the offline planner
    did not understand the words)."""


@dataclass
class LLMAttemptRecord:
    """One answer of the LLM and what langrobot made of it."""

    __pydantic_config__ = _CONFIG

    answer: str
    """The answer's text, cut to ``max_recorded_chars`` (empty when too large to read)."""
    answer_chars: int = 0
    """The answer's full length in characters."""
    errors: list[str] = field(default_factory=list)
    """The problems found (validator, compiler, parsing) and sent back; empty when accepted."""
    prompt_tokens: int = 0
    """Prompt tokens of this request, as the server reported (0 when it did not)."""
    completion_tokens: int = 0
    """Completion tokens of this request, as the server reported."""
    seconds: float = 0.0
    """Wall-clock seconds of this request, retries included."""
    output: Literal["json_schema", "json_object", "text"] | None = None
    """How the answer's shape was constrained."""
    cached: bool = False
    """The answer came from the response cache (no request was made)."""
    finish_reason: str | None = None
    """The server's ``finish_reason`` (``length``: cut off at the token limit)."""


@dataclass
class CorrectionRecord:
    """A misspelt word of the instruction and the vocabulary word the offline planner read."""

    __pydantic_config__ = _CONFIG

    word: str
    """The word as typed (lower-cased)."""
    read_as: str
    """The vocabulary word it was read as."""


@dataclass
class ChoiceRecord:
    """One choice of a planner's question; its plan validated before it was offered."""

    __pydantic_config__ = _CONFIG

    label: str
    """The choice in words."""
    effect: list[str] = field(default_factory=list)
    """Its predicted moves in words ("move green-1 from the center zone to the red plane")."""
    instruction: str | None = None
    """The wording that selects it, when one does."""
    program: dict[str, Any] | None = None
    """The task program that selects it, when no wording does (a reading of the words)."""


@dataclass
class QuestionRecord:
    """What the planner asked instead of refusing outright (docs/asking.md)."""

    __pydantic_config__ = _CONFIG

    kind: Literal["which_reading", "missing", "did_you_mean"]
    """Which reading is meant, what is missing, or did you mean."""
    text: str
    """The question in words."""
    choices: list[ChoiceRecord] = field(default_factory=list)
    """The choices, numbered from 1 in this order."""


@dataclass
class AskedRecord:
    """A question the planner asked and the choice that answered it."""

    __pydantic_config__ = _CONFIG

    question: QuestionRecord
    """The question as it was asked."""
    answer: int
    """The number of the choice taken (from 1); its plan is the one that ran. 0: none
    of them, the person typed an instruction instead (``typed``)."""
    typed: str | None = None
    """The instruction typed as the answer, when no choice was taken."""


@dataclass
class PlanningRecord:
    """What planning cost."""

    __pydantic_config__ = _CONFIG

    attempts: int = 0
    """Planner attempts (LLM calls, or 1 for the rules planner; 0 for a hand-written plan)."""
    seconds: float = 0.0
    """Wall-clock seconds spent planning."""
    cpu_seconds: float | None = None
    """CPU seconds of the planning thread (the offline planner; null for others). On a
    busy machine, wall time minus this is time other processes took."""
    prompt_tokens: int = 0
    """LLM prompt tokens (0 without an LLM)."""
    completion_tokens: int = 0
    """LLM completion tokens (0 without an LLM)."""
    mode: Literal["program", "skills"] | None = None
    """With the LLM: what the model wrote, a task program or the skill plan."""
    output: Literal["json_schema", "json_object", "text"] | None = None
    """With the LLM: the output constraint in use at the end (the strongest the server took)."""
    prompt_chars: int = 0
    """With the LLM: characters of the first request's messages."""
    cached: int = 0
    """With the LLM: answers taken from the response cache."""
    log: list[LLMAttemptRecord] = field(default_factory=list)
    """With the LLM: every attempt, in order."""
    error: str | None = None
    """With the LLM: why it could not plan at all (server unreachable, time-outs, bad key)."""
    rules_refusal: str | None = None
    """With ``--planner auto``: the offline planner's refusal that sent the instruction on."""
    corrections: list[CorrectionRecord] = field(default_factory=list)
    """Misspelt words the offline planner read as vocabulary words (empty when none)."""
    question: QuestionRecord | None = None
    """On a refusal: what the planner asks instead (nothing moved; answer it with one of
    the choices)."""
    asked: AskedRecord | None = None
    """When the plan is an answer to a question: the question and the choice taken."""
    notes: list[str] = field(default_factory=list)
    """How the plan was found, when the goal solver planned it ("planned as a goal ...",
    "the order costs 1 move(s) over the optimum (5 against 4)"; docs/goals.md)."""


@dataclass(slots=True)
class ExecutionRecord:
    """How the Behaviour Tree ran. Null figures mean the execution's outcome is unknown."""

    __pydantic_config__ = _CONFIG

    bt_steps: int | None = 0
    """Plan steps that ran to an end (SUCCESS or FAILURE): the thesis's "BT steps"."""
    sim_seconds: float | None = 0.0
    """Simulated seconds the execution took."""
    wall_seconds: float | None = 0.0
    """Wall-clock seconds the execution took (validation included)."""
    failed_behaviour: str | None = None
    """Skill name of the step that failed, was running when stopped, or was rejected."""
    failure_reason: str | None = None
    """Why: a world-model failure reason (``target_not_found``, ``dropped``, ``stopped``,
    ``invalid_plan``, ``interrupted``, ...); null on success and for a refusal."""
    failed_step: int | None = None
    """1-based index of that step in the plan."""
    ticks: int | None = 0
    """Tree ticks until the end."""
    recoveries: list[JSON] = field(default_factory=list)
    """Each recovery: ``kind``, ``step``, ``behaviour``, details, ``sim_time``."""
    holding: str | None = None
    """The cube left on the suction cup at the end (an id, or ``unknown cube``), else null."""
    held_at_start: str | None = None
    """The cube that was on the suction cup when the executor started (an id, or ``unknown
    cube``), reported in the executor's first record; else null."""


@dataclass
class MoveRecord:
    """One cube released at a location other than the one it was picked from (ground truth)."""

    __pydantic_config__ = _CONFIG

    cube: str
    """Stable cube id, e.g. ``green-1``."""
    color: str
    """The cube's colour."""
    from_: Annotated[str, Field(alias="from")]
    """Zone or plate name where it was picked up (``loose`` when it was not placed)."""
    to: str
    """Zone or plate name where it came to rest (``loose`` when it is in no location)."""


@dataclass
class LooseCubeRecord:
    """A cube that is neither in a plate's stack nor flat in a zone (ground truth)."""

    __pydantic_config__ = _CONFIG

    cube: str
    """Stable cube id."""
    color: str
    """The cube's colour."""
    where: str
    """The zone or plate its centre is over, or ``off_table``."""
    position: list[float]
    """Centre of the cube in the world frame (m), ``[x, y, z]``."""
    reason: str
    """Why it does not count as placed, e.g. ``tilted 38 deg``."""


@dataclass
class RecordingRecord:
    """A video of the execution (``langrobot run --record``, ``langrobot serve --record-dir``)."""

    __pydantic_config__ = _CONFIG

    file: str
    """Path of the MP4 or GIF file, as the recording process saw it."""
    format: Literal["mp4", "gif"]
    """The file's format."""
    view: str
    """Which view of the cell was recorded (``perspective`` or ``overhead``)."""
    fps: float
    """Frames per simulated second."""
    frames: int
    """Frames sampled: ``floor(sim_seconds * fps) + 1`` (a GIF merges repeated ones)."""


@dataclass(slots=True)
class RunRecord:
    """One execution's record: what was asked, planned, done, and where the cubes ended.

    ``moves`` and ``final`` come from the cell's ground truth only, never from the
    plan or perception; they are null when the cell's state is not known (the
    executor died mid-plan, or the cell offers no ground truth).
    """

    __pydantic_config__ = _CONFIG

    instruction: str | None
    """The instruction as typed; null for a hand-written plan."""
    scene: SceneRecord | None
    """The scene the execution started from; null when the bus could not know it."""
    planner: PlannerRecord | None
    """Who wrote the plan; null when the bus could not know it."""
    status: Status
    """``succeeded`` (the tree ended in SUCCESS and the ground truth is as the validator
    predicted), ``failed`` (it ran and failed, was stopped, or ended elsewhere than
    predicted) or ``rejected`` (refused or invalid: nothing moved)."""
    message: str
    """One sentence on the outcome: ``placed N cubes``, ``step N Behaviour failed: ...``,
    ``invalid plan: ...``, ``refused: ...``."""
    plan: Any
    """The plan JSON (``{"children": [...]}`` or ``{"warning": ...}``); whatever was given
    (text, a list) when it was not a plan object."""
    planning: PlanningRecord | None = field(default_factory=PlanningRecord)
    """What planning cost; null when the bus could not know it."""
    execution: ExecutionRecord = field(default_factory=ExecutionRecord)
    """How the tree ran."""
    moves: list[MoveRecord] | None = field(default_factory=list)
    """This execution's moves, from ground truth; null when the cell's state is unknown."""
    final: dict[str, list[str]] | None = field(default_factory=dict)
    """Ground truth at the end: every location -> colours (plates bottom -> top), plus
    ``held`` / ``loose`` when used; null when the cell's state is unknown."""
    loose_cubes: list[LooseCubeRecord] = field(default_factory=list)
    """Ground truth: cubes in no location, with where they are and why."""
    program: JSON | None = None
    """The task program the plan was compiled from, when there is one."""
    validation: JSON | None = None
    """The validator's verdict (``ok``, ``errors``, ``predicted_final``, ``predicted_moves``);
    null when the plan was not validated."""
    history: list[JSON] = field(default_factory=list)
    """This execution's placements (the thesis's ``history.json`` entries)."""
    events: list[JSON] = field(default_factory=list)
    """Every execution event, in order."""
    bus: JSON | None = None
    """Set by the Redis services: job ``id``, ``source``, ``executor``, ``seconds`` and,
    for an interrupted plan, ``interrupted``."""
    recording: RecordingRecord | None = None
    """The execution's video, when one was recorded."""
    cell_session: str | None = None
    """The cell session whose move history this execution's moves joined (set by the
    executor service; ``langrobot.bus.history``); null without the bus."""

    # --- building ------------------------------------------------------------------

    @classmethod
    def new(
        cls,
        *,
        instruction: str | None,
        scene: JSON | None,
        plan: Any,
        planner: JSON | None = None,
        planning: JSON | None = None,
    ) -> RunRecord:
        """A record before running: ``rejected`` with no message until the executor says more.

        ``planner`` / ``planning`` default to a hand-written plan's: ``{"name": "manual",
        "model": null}`` and zero counts.
        """
        return cls(
            instruction=instruction,
            scene=SceneRecord(**scene) if scene is not None else None,
            planner=_load(PlannerRecord, planner or {"name": "manual", "model": None}),
            status="rejected",
            message="",
            plan=plan,
            planning=_load(PlanningRecord, planning) if planning is not None else PlanningRecord(),
        )

    @classmethod
    def unknown_outcome(
        cls,
        *,
        instruction: str | None,
        plan: Any,
        message: str,
        failure_reason: str,
        planner: JSON | None = None,
        planning: JSON | None = None,
        status: Status = "failed",
    ) -> RunRecord:
        """A record whose execution's outcome is unknown (the executor died or raised):
        ``scene``, figures, ``moves`` and ``final`` are null, never guessed."""
        return cls(
            instruction=instruction,
            scene=None,
            planner=_load(PlannerRecord, planner) if planner is not None else None,
            status=status,
            message=message,
            plan=plan,
            planning=_load(PlanningRecord, planning) if planning is not None else None,
            execution=ExecutionRecord(
                bt_steps=None,
                sim_seconds=None,
                wall_seconds=None,
                failure_reason=failure_reason,
                ticks=None,
            ),
            moves=None,
            final=None,
        )

    def set_ground_truth(
        self,
        *,
        moves: list[JSON] | None,
        final: dict[str, list[str]] | None,
        loose_cubes: list[JSON],
    ) -> None:
        """What the cell's ground truth says happened, from its JSON forms (``moves`` and
        ``final`` None: the cell's state is unknown)."""
        self.moves = None if moves is None else [_load(MoveRecord, m) for m in moves]
        self.final = None if final is None else _load(dict[str, list[str]], final)
        self.loose_cubes = [_load(LooseCubeRecord, c) for c in loose_cubes]

    # --- JSON form -----------------------------------------------------------------

    def to_json(self) -> JSON:
        """The JSON form (every field present; ``MoveRecord.from_`` written ``from``)."""
        return _adapter().dump_python(self, mode="json", by_alias=True)

    @classmethod
    def from_json(cls, data: JSON) -> RunRecord:
        """Parse a record's JSON form; an unknown or mistyped field raises ``ValueError``."""
        return _adapter().validate_python(data)


def conform(record: JSON) -> JSON:
    """A record dict checked against :class:`RunRecord` and returned in its JSON form.

    Every producer passes its record through here before handing it out, so a key
    written anywhere but the dataclasses fails at once (``ValueError``).
    """
    return RunRecord.from_json(record).to_json()


def _load(cls: Any, data: Any) -> Any:
    return _adapter_of(cls).validate_python(data)


@cache
def _adapter_of(cls: Any) -> TypeAdapter[Any]:
    return TypeAdapter(cls)


@cache
def _adapter() -> TypeAdapter[RunRecord]:
    return TypeAdapter(RunRecord)


def run_record_schema() -> JSON:
    """The JSON Schema (draft 2020-12) of the run record's JSON form, from the dataclasses
    and their attribute docstrings."""
    with _described():
        schema = TypeAdapter(RunRecord).json_schema(mode="serialization", by_alias=True)
    return {
        "$schema": SCHEMA_DIALECT,
        "title": "langrobot run record",
        **{k: v for k, v in schema.items() if k != "title"},
    }


@contextmanager
def _described() -> Iterator[None]:
    """The record's dataclasses with :data:`_SCHEMA_CONFIG` while the schema is generated."""
    classes = [c for c in globals().values() if getattr(c, "__pydantic_config__", None) is _CONFIG]
    for c in classes:
        c.__pydantic_config__ = _SCHEMA_CONFIG
    try:
        yield
    finally:
        for c in classes:
            c.__pydantic_config__ = _CONFIG
