"""What the skills of one execution share: the cell, the memory, the blackboard, the policy.

One :class:`SkillContext` is made per execution by the executor and handed to
every behaviour of the tree. It is the only way a behaviour reaches the world:
the cell (through :class:`~langrobot.cell.interface.Cell`), the memory world
state (the world model the skills decide with), the perception step, and the
event sink. Nothing in it is global: two executions never share a context.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from langrobot.cell.interface import Cell
from langrobot.plans.registry import Registry, load_registry
from langrobot.runtime import JSON
from langrobot.world.effects import FailureReason
from langrobot.world.state import WorldState


@dataclass(frozen=True)
class RecoveryPolicy:
    """Which recoveries the skills may try, and how often (docs/execution.md "Recovery")."""

    enabled: bool = True
    """False: every failure ends the step at once (a drop fails with reason ``dropped``)."""
    search_rescans: int = 1
    """Rescans a TargetedSearch that found nothing may do before it fails."""
    pick_retries: int = 4
    """Extra pick attempts (each after a rescan) when the cube did not attach."""
    drop_recoveries: int = 2
    """Times a PlaceCube may find and pick again a cube dropped in transport."""
    place_rebuilds: int = 3
    """Cubes a PlaceCube may pick again and put back when its check after the
    place finds its stack incomplete (the placed cube or cubes under it fell)."""


@dataclass
class Memory:
    """The executor's knowledge between executions: the world model state and its origin."""

    state: WorldState
    """The world state the skills decide with (cubes, piles with perceived xy, the tool)."""
    perceived: bool = False
    """True once a scan has given the piles their positions; before, no position is trusted."""
    plates: list[Any] = field(default_factory=list)
    """The plates the last scan saw (:class:`~langrobot.perception.observe.SeenPlate`)."""
    discrepancies: list[str] = field(default_factory=list)
    """What the last scan found different from memory."""
    scans: int = 0
    """How many scans have been merged into this memory."""


@dataclass
class SkillContext:
    """Everything the behaviours of one execution share (made by the executor)."""

    cell: Cell
    """The robot cell; the skills act only through its interface."""
    memory: Memory
    """The world model memory; updated by the skills after each physical success."""
    namespace: str
    """Blackboard namespace of this execution (``/langrobot/run/<id>``)."""
    registry: Registry = field(default_factory=load_registry)
    """The skill registry (parameters, blackboard keys, time limits)."""
    tick_seconds: float = 0.1
    """Simulated seconds one tick advances the running arm operation."""
    recovery: RecoveryPolicy = field(default_factory=RecoveryPolicy)
    """Which recoveries are allowed."""
    noise_mm: float = 0.0
    """Perception noise (standard deviation, mm) passed to the scan."""
    rng: random.Random = field(default_factory=lambda: random.Random(0))
    """Random source for perception noise (seeded by the executor)."""
    emit: Callable[[JSON], None] = field(default=lambda _e: None)
    """Event sink: ``{"type": "step_started" | "step_ended" | "move" | "recovery" | ...}``."""
    recoveries: list[JSON] = field(default_factory=list)
    """Every recovery tried in this execution (also emitted as ``recovery`` events)."""
    pickup_history: list[JSON] = field(default_factory=list)
    """Picks of this execution (the thesis's ``pickup_history``)."""
    stack_history: list[JSON] = field(default_factory=list)
    """Placements of this execution (the thesis's ``stack_history`` / ``history.json``)."""
    last_search: JSON | None = None
    """The last TargetedSearch's request: ``{"color", "zone", "cube", "location"}``."""

    def record_recovery(self, kind: str, step: int, behaviour: str, **details: Any) -> JSON:
        """Log one recovery (``execution.recoveries``) and emit it as an event."""
        entry = {"kind": kind, "step": step, "behaviour": behaviour, **details}
        entry["sim_time"] = round(self.cell.time(), 3)
        self.recoveries.append(entry)
        self.emit({"type": "recovery", **entry})
        return entry


@dataclass(frozen=True)
class StepFailure:
    """Why a behaviour ended in FAILURE: the reason code and a message for people."""

    reason: FailureReason
    message: str
