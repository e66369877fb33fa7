"""What travels through Redis: ids, JSON, plan results and the records the bus writes itself."""

from __future__ import annotations

import json
import os
import re
import time
import uuid
from enum import StrEnum
from typing import Any

from langrobot.record import RunRecord
from langrobot.runtime import JSON, PlanResult, RefusalKind


class JobStatus(StrEnum):
    """Where a job is (``P job:<id>`` field ``status``); the last three are run record statuses."""

    QUEUED = "queued"
    """Submitted, not planned yet (or a plan not executed yet)."""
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


REFUSAL_PREFIX = "instruction unclear or invalid: "
INTERRUPTED = "interrupted"


def new_id() -> str:
    """A fresh job id: sortable by creation time, unique across processes."""
    return f"{int(time.time() * 1000):013d}-{uuid.uuid4().hex[:10]}"


def dumps(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), default=_default)


def _default(value: Any) -> Any:
    if isinstance(value, set | frozenset | tuple):
        return list(value)
    for attr in ("to_dict", "to_json", "value"):
        v = getattr(value, attr, None)
        if v is not None:
            return v() if callable(v) else v
    return str(value)


def loads(text: str | None) -> Any:
    return None if text is None else json.loads(text)


def refusal(reason: str) -> JSON:
    """The thesis's refusal plan."""
    return {"warning": reason if reason.startswith(REFUSAL_PREFIX) else REFUSAL_PREFIX + reason}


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
    markdown code fence) -> ``(plan, None)`` or ``(None, reason)``."""
    text = raw.strip()
    m = _FENCE.match(text)
    if m:
        text = m.group(1).strip()
    try:
        plan = json.loads(text)
    except json.JSONDecodeError as exc:
        return (
            None,
            f"the plan is not valid JSON ({exc.msg} at line {exc.lineno} column {exc.colno})",
        )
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
