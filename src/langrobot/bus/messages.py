"""What travels through Redis: ids, JSON, plan results and the records the bus writes itself."""

from __future__ import annotations

import json
import os
import re
import time
import uuid
from enum import Enum, StrEnum
from typing import Any, Protocol, runtime_checkable

from langrobot.plans.limits import InputLimitError, JsonLimits, loads_json
from langrobot.plans.refusal import refusal_plan
from langrobot.record import RunRecord
from langrobot.runtime import JSON, PlanResult, RefusalKind


class JobStatus(StrEnum):
    """Where a job is (``P job:<id>`` field ``status``); the last three are run record statuses."""

    QUEUED = "queued"
    """Submitted, not planned yet (or a plan not executed yet)."""
    NEEDS_ANSWER = "needs_answer"
    """The planner asked a question (``P question:<id>``); nothing is planned until
    someone answers it (``langrobot answer``, the dashboard)."""
    PLANNED = "planned"
    """The planner published its plan (or refusal)."""
    RUNNING = "running"
    """The executor is running it."""
    SUCCEEDED = "succeeded"
    """Record stored: the tree ended in SUCCESS."""
    FAILED = "failed"
    """Record stored: FAILURE, stopped or interrupted."""
    REJECTED = "rejected"
    """Record stored: refused or invalid, nothing moved."""


class Source(StrEnum):
    """Where a plan in the plans stream came from (field ``source``)."""

    INSTRUCTION = "instruction"
    """Planned by the planner service from a submitted instruction."""
    JSON_COMMANDS = "json_commands"
    """Published on the thesis's pub/sub channel."""
    PLAN = "plan"
    """Queued directly as plan JSON (``langrobot submit --plan``)."""


SOURCE_LABELS = {
    Source.INSTRUCTION.value: "plan",
    Source.JSON_COMMANDS.value: "plan from json_commands",
    Source.PLAN.value: "plan queued with submit --plan",
}
"""How a message names where a plan came from."""


def source_label(source: str) -> str:
    return SOURCE_LABELS.get(source, f"plan from {source}")


PLANNED = "planned"
"""``kind`` of an instructions-stream entry that is already planned (a dashboard's or
shell's previewed ``PlanResult``): the planner forwards it unchanged, in queue order."""

ANSWER = "answer"
"""``kind`` of an instructions-stream entry that answers a job's question (field
``answer``: ``{answer, client, token, at}``): the planner plans the choice, in queue order."""

INTERRUPTED = "interrupted"
DEAD_LETTER = "dead_letter"
"""``failure_reason`` of a message that crashed a consumer too often (moved to ``P dead``)."""

FIELD_LIMITS = JsonLimits(max_bytes=16 << 20, max_depth=64, max_number_chars=64)
"""Limits on the JSON the services write into stream fields themselves (a plan result
with its program and validation); outside plan text has the stricter plan limits."""


def new_id() -> str:
    """A fresh job id: sortable by creation time, unique across processes."""
    return f"{int(time.time() * 1000):013d}-{uuid.uuid4().hex[:10]}"


def dumps(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), default=_default)


@runtime_checkable
class _HasToDict(Protocol):
    def to_dict(self) -> Any: ...


@runtime_checkable
class _HasToJson(Protocol):
    def to_json(self) -> Any: ...


def _default(value: Any) -> Any:
    """What :func:`dumps` writes for a value JSON has no type for: a set or tuple as a
    list, an enum as its value, an object by its ``to_dict()`` (or ``to_json()``), and
    anything else as its ``str``."""
    if isinstance(value, set | frozenset | tuple):
        return list(value)
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, _HasToDict):
        return value.to_dict()
    if isinstance(value, _HasToJson):
        return value.to_json()
    return str(value)


def loads(text: str | None) -> Any:
    """JSON from a Redis value, under :data:`FIELD_LIMITS` (raises ValueError)."""
    return None if text is None else loads_json(text, FIELD_LIMITS, what="the message")


refusal = refusal_plan
"""The thesis's refusal plan (:func:`langrobot.plans.refusal.refusal_plan`)."""


def result_to_json(result: PlanResult) -> JSON:
    return {
        "plan": result.plan,
        "planner": result.planner,
        "planning": result.planning,
        "program": result.program,
        "validation": result.validation,
        "refusal_kind": result.refusal_kind.value if result.refusal_kind else None,
    }


def result_from_json(data: JSON) -> PlanResult:
    return PlanResult(
        plan=data.get("plan") or {},
        planner=data.get("planner") or {"name": "unknown", "model": None},
        planning=data.get("planning") or {},
        program=data.get("program"),
        validation=data.get("validation"),
        refusal_kind=RefusalKind(data["refusal_kind"]) if data.get("refusal_kind") else None,
    )


_FENCE = re.compile(r"^\s*```[a-zA-Z]*\s*\n?(.*?)\n?\s*```\s*$", re.DOTALL)


def parse_plan_text(raw: str) -> tuple[JSON | None, str | None]:
    """Plan JSON as published on ``json_commands`` (an LLM's reply, maybe in a
    markdown code fence) -> ``(plan, None)`` or ``(None, reason)``; parsed under the
    plan limits (:mod:`langrobot.plans.limits`): never raises."""
    text = raw.strip() if isinstance(raw, str) else raw
    if isinstance(text, str):
        m = _FENCE.match(text) if len(text) < (1 << 20) else None
        if m:
            text = m.group(1).strip()
    try:
        plan = loads_json(text, what="the plan")
    except InputLimitError as exc:
        return None, str(exc)
    except Exception as exc:  # pragma: no cover - anything else is refused as well
        return None, f"the plan cannot be read: {type(exc).__name__}"
    if not isinstance(plan, dict):
        return None, (
            'the plan must be a JSON object {"children": [...]} or {"warning": ...}, '
            f"not {type(plan).__name__}"
        )
    return plan, None


def bus_record(
    *,
    instruction: str | None,
    result: PlanResult | None,
    plan: JSON | None,
    message: str,
    failure_reason: str,
    status: str = "failed",
) -> JSON:
    """A run record the bus writes itself, when the executor could not: the plan was
    interrupted (the executor died) or the executor raised. The cell's state is not
    known, so ``moves`` and ``final`` are ``null`` (not guessed)."""
    return RunRecord.unknown_outcome(
        instruction=instruction,
        plan=plan,
        message=message,
        failure_reason=failure_reason,
        planner=result.planner if result else None,
        planning=result.planning if result else None,
        status=status,  # type: ignore[arg-type]
    ).to_json()


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
