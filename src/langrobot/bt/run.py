"""What one execution carries while it runs: where it started, how the ticking
ended, and the events it emitted (see :class:`langrobot.bt.executor.SimExecutor`)."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

from langrobot.plans.validator import parse_plan
from langrobot.runtime import JSON, ExecutionHooks

log = logging.getLogger(__name__)


@dataclass
class RunStart:
    """Where one execution started: wall clock, simulated clock, ground-truth moves."""

    wall0: float
    sim0: float
    moves0: list[JSON] | None


@dataclass
class Ticked:
    """How the ticking ended."""

    ticks: int = 0
    stopped: bool = False
    """A stop was asked (before a tick, or between two steps within one)."""
    stopped_before: int | None = None
    """The 1-based step not started because a stop was asked within a tick."""


class Emitter:
    """Sends each execution event to the hooks and keeps it for the record."""

    def __init__(self, hooks: ExecutionHooks) -> None:
        self.hooks = hooks
        self.events: list[JSON] = []

    def __call__(self, event: JSON) -> None:
        self.events.append(event)
        try:
            self.hooks.on_event(event)
        except Exception:  # a watcher must not break the run
            log.exception("on_event hook failed")


def parse_given_plan(plan: Any) -> JSON:
    """A plan given as text parsed (``ValueError`` saying what is wrong)."""
    if not isinstance(plan, str | bytes):
        raise ValueError('a plan is a JSON object: {"children": [...]} or {"warning": "..."}')
    return parse_plan(plan)
