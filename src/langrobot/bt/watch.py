"""A ready-made :class:`~langrobot.runtime.ExecutionHooks` that keeps what it sees.

Used by the CLI's callers and by tests: it collects every event and every
tick's node statuses, can stop the run by a condition, and can run a callback
after each tick (for example to disturb the cell from outside).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from langrobot.runtime import JSON, ExecutionHooks


@dataclass
class Watch:
    """Records events and ticks; ``stop_when(tick_info)`` and ``after_tick(tick_info)`` are optional."""

    stop_when: Callable[[JSON], bool] | None = None
    """Called with the last tick's info before each tick; True halts the run."""
    after_tick: Callable[[JSON], None] | None = None
    """Called after every tick with its info (``tick``, ``nodes``, ``blackboard``)."""
    events: list[JSON] = field(default_factory=list)
    """Every event, in order."""
    ticks: list[JSON] = field(default_factory=list)
    """Every tick's info, in order."""

    def hooks(self) -> ExecutionHooks:
        return ExecutionHooks(
            on_event=self.events.append, on_tick=self._on_tick, should_stop=self._should_stop
        )

    def _on_tick(self, info: JSON) -> None:
        self.ticks.append(info)
        if self.after_tick is not None:
            self.after_tick(info)

    def _should_stop(self) -> bool:
        if self.stop_when is None or not self.ticks:
            return False
        return bool(self.stop_when(self.ticks[-1]))

    def statuses(self, step: int) -> list[str]:
        """The status of plan step ``step`` (1-based) after each tick."""
        out = []
        for t in self.ticks:
            node = t["nodes"][step]  # nodes[0] is the root
            out.append(node["status"])
        return out

    def of_type(self, kind: str) -> list[JSON]:
        return [e for e in self.events if e.get("type") == kind]
