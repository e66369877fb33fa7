"""The state behind the dashboard's API: its settings, the bus connection, the planners
previews borrow, what it reads of the cell, and the previews it stores.

A preview is stored under ``P preview:<id>`` for an hour (:data:`PREVIEW_TTL_S`) with the
records position it was planned at; ``web/previews.py`` makes them, ``web/running.py``
executes them, ``web/asking.py`` stores one per choice of a question.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.bus.connection import Connection
from langrobot.planning.words.typos import Correction
from langrobot.runtime import JSON, InstructionPlanner, PlanResult
from langrobot.web import asking
from langrobot.web.inputs import ApiError
from langrobot.web.present import EventText
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec
from langrobot.world.scene_map import state_from_scene_map
from langrobot.world.state import WorldState

PREVIEW_TTL_S = 3600
"""How long a preview can be executed (seconds)."""


@dataclass
class Settings:
    """How one dashboard process is set up (``langrobot serve`` fills it from its options)."""

    planners: Mapping[str, Callable[[], InstructionPlanner]]
    """Planner name -> factory; the first is the default choice."""
    token: str | None = None
    """Required on every request when set (always set on a non-loopback address)."""
    loopback: bool = True
    """Bound to a loopback address: the Host header must be loopback too."""
    recording_dirs: tuple[Path, ...] = ()
    """Recordings are served only from inside these directories."""
    in_process_executor: bool = False
    """Whether this process runs the cell's executor (shown by ``/api/info``)."""
    scene: SceneSpec | None = None
    """The cell's scene, for the preview's picture of the predicted result (None: none)."""


def plan_steps(plan: JSON) -> list[str]:
    """Step names as the tree builder gives them (``"<n> <Behaviour>(<params>)"``)."""
    out = []
    for i, step in enumerate(plan.get("children") or [], start=1):
        if not isinstance(step, dict):
            continue
        params = ", ".join(f"{k}={v}" for k, v in step.items() if k != "behaviour")
        out.append(f"{i} {step.get('behaviour')}({params})")
    return out


class Dashboard:
    """The state behind the API: the connection, the planners, previews."""

    def __init__(self, conn: Connection, settings: Settings) -> None:
        if not settings.planners:
            raise ValueError("the dashboard needs at least one planner")
        self.conn = conn
        self.settings = settings
        self._idle: dict[str, list[InstructionPlanner]] = {}
        """Planners not planning now, by name; a preview borrows one (or makes one)."""
        self._idle_lock = threading.Lock()
        """Held only to take or give back a planner, never while one plans."""
        self.event_text = EventText()
        """Events as lines a person reads (remembers step starts for durations)."""

    # --- reading the cell -------------------------------------------------------------

    def scene_map(self) -> JSON | None:
        return client.scene_map(self.conn)

    def state(self) -> WorldState:
        sm = self.scene_map()
        return state_from_scene_map(sm) if sm else WorldState.from_scene(DEFAULT_SCENE)

    def records_position(self) -> str:
        last = self.conn.client.xrevrange(self.conn.keys.records, count=1)
        return last[0][0] if last else "0-0"

    # --- previews ------------------------------------------------------------------------

    @contextmanager
    def borrowed_planner(self, name: str) -> Iterator[InstructionPlanner]:
        """A planner of this name for one preview alone: an idle one, or a new one when
        every one is busy (a slow LLM answer for one browser never holds up another)."""
        factories = self.settings.planners
        if name not in factories:
            raise ApiError(
                422, f"unknown planner {name!r}; the planners are: {', '.join(factories)}"
            )
        with self._idle_lock:
            idle = self._idle.setdefault(name, [])
            planner = idle.pop() if idle else None
        if planner is None:
            planner = factories[name]()
        try:
            yield planner
        finally:
            with self._idle_lock:
                self._idle[name].append(planner)

    def store(
        self, result: PlanResult, instruction: str | None, position: str, **extra: Any
    ) -> str:
        """Store ``result`` as a preview planned at records ``position``; its id."""
        preview_id = m.new_id()
        stored = {
            "instruction": instruction,
            "result": m.result_to_json(result),
            "records_position": position,
            "created": time.time(),
            **extra,
        }
        self.conn.client.set(self.conn.keys.preview(preview_id), m.dumps(stored), ex=PREVIEW_TTL_S)
        return preview_id

    def stored(self, preview_id: str) -> Any:
        """What :meth:`store` stored as ``preview_id`` (None when unknown or expired)."""
        return m.loads(self.conn.client.get(self.conn.keys.preview(preview_id)))

    def show(
        self,
        result: PlanResult,
        instruction: str | None,
        position: str,
        *,
        planner: str | None = None,
        answers_job: str | None = None,
        question_job: str | None = None,
    ) -> JSON:
        """Store ``result`` as a preview and describe it for the page (with its question's
        choices, each planned: ``web/asking.py``)."""
        extra = {"planner": planner, "answers_job": answers_job, "question_job": question_job}
        preview_id = self.store(result, instruction, position, **extra)
        validation = result.validation or {}
        executable = not result.refused and bool(validation.get("ok"))
        return {
            "preview": preview_id,
            "instruction": instruction,
            "planner": result.planner,
            "planning": result.planning,
            # misspelt words the planner read ("read 'gren' as 'green'")
            "readings": [
                Correction(c["word"], c["read_as"]).describe()
                for c in (result.planning or {}).get("corrections") or []
            ],
            "program": result.program,
            "plan": result.plan,
            "steps": plan_steps(result.plan),
            "refused": result.refused,
            "validation": validation,
            "executable": executable,
            "running": client.current(self.conn),
            "question": asking.question_payload(
                self, result, instruction, position, planner, question_job
            ),
            "answers_job": answers_job,
        }
