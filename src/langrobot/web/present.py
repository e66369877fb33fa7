"""Execution events as lines a person reads in the dashboard's log.

``step 4 PlaceCube(blue plane) succeeded in 3.2 s``: the step, its behaviour with
its parameter values, what happened and how long it took in simulated time. The
page puts the wall-clock time of the event in front (from the events stream's
entry id). A step's duration needs its ``step_started``; :class:`EventText`
remembers the start of recent steps of each job, per dashboard.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any

from langrobot.runtime import JSON

REMEMBERED_STEPS = 2000
"""Step starts kept for durations (a few long runs' worth)."""
MAX_CHARS = 300

ENDED = {"success": "succeeded", "failure": "failed", "running": "still running"}
PLAN_ENDED = {"succeeded": "the run succeeded", "failed": "the run failed"}


def behaviour_call(event: JSON) -> str:
    """``PlaceCube(blue plane)``: the behaviour with its parameter values."""
    params = event.get("params")
    values = ", ".join(str(v) for v in params.values()) if isinstance(params, dict) else ""
    return f"{event.get('behaviour', '?')}({values})"


class EventText:
    """Formats events one at a time; remembers when each step started."""

    def __init__(self) -> None:
        self._started: OrderedDict[tuple[str, Any], tuple[float, str]] = OrderedDict()

    def __call__(self, job: str, event: JSON) -> str:
        return self.text(job, event)[:MAX_CHARS]

    def text(self, job: str, event: JSON) -> str:
        kind = event.get("type")
        step = event.get("step")
        if kind == "step_started":
            call = behaviour_call(event)
            self._remember((job, step), (_number(event.get("sim_time")), call))
            return f"step {step} {call} started"
        if kind == "step_ended":
            return self._ended(job, event)
        if kind == "move":
            return (
                f"step {step} moved {event.get('cube')} ({event.get('color')}): "
                f"{event.get('from')} -> {event.get('to')}"
            )
        if kind == "place_check":
            verdict = "as planned" if event.get("ok") else f"saw {event.get('seen')}"
            return f"step {step} checked {event.get('location')}: {verdict}"
        if kind == "scan":
            return f"step {step} scanned the table: {event.get('detected')} objects seen"
        if kind == "recovery":
            return f"step {step} recovery: {event.get('kind')}"
        if kind == "plan_started":
            return f"run started on {event.get('executor') or 'the executor'}"
        if kind == "plan_ended":
            return PLAN_ENDED.get(str(event.get("status")), f"the run ended: {event.get('status')}")
        return _generic(event)

    def _ended(self, job: str, event: JSON) -> str:
        step = event.get("step")
        began = self._started.get((job, step))
        call = began[1] if began else f"{event.get('behaviour', '?')}"
        status = str(event.get("status"))
        line = f"step {step} {call} {ENDED.get(status, status)}"
        end = _number(event.get("sim_time"))
        if began is not None:
            line += f" in {max(0.0, end - began[0]):.1f} s"
        if event.get("message"):
            line += f": {event.get('reason') or 'failure'}: {event['message']}"
        return line

    def _remember(self, key: tuple[str, Any], value: tuple[float, str]) -> None:
        self._started[key] = value
        self._started.move_to_end(key)
        while len(self._started) > REMEMBERED_STEPS:
            self._started.popitem(last=False)


def _number(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return 0.0


def _generic(event: JSON) -> str:
    kind = event.get("type")
    parts = [
        f"{key} {event[key]}"
        for key in ("step", "behaviour", "status", "reason", "cube", "kind", "message")
        if event.get(key) not in (None, "")
    ]
    return f"{kind}: " + ", ".join(parts) if parts else str(kind)
