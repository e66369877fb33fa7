"""The thesis's figures (section 3.2), per task class, for the report to stand beside.

gpt-4o-mini in CoppeliaSim, 22 tasks per class, one run each, judged by hand.
The thesis gives no mean planning time per class, only the slowest task of each
class and "most tasks within about 4 to 10 s".
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ThesisClass:
    """One task class as the thesis reports it."""

    name: str
    title: str
    tasks: int
    succeeded: int
    bt_steps: float
    """Average BT steps per executed task (Fig. 25)."""
    tokens: float
    """Average total tokens per task (Fig. 26)."""
    max_planning_seconds: float
    """The slowest task's plan generation time (Figs. 31 to 34)."""
    attempts: float
    """Average LLM attempts per task (Fig. 35)."""
    retried: int
    """Tasks that needed more than one attempt."""

    @property
    def success_rate(self) -> float:
        return self.succeeded / self.tasks


THESIS_CLASSES: dict[str, ThesisClass] = {
    c.name: c
    for c in (
        ThesisClass("C1", "colour sorting", 22, 18, 19.5, 2187.32, 15.9, 1.00, 0),
        ThesisClass("C2", "sorting, then stack manipulation", 22, 15, 25.7, 2269.32, 14.2, 1.00, 0),
        ThesisClass("C3", "mixed-stack construction", 22, 18, 12.2, 2571.68, 21.5, 1.18, 3),
        ThesisClass("C4", "storage as a buffer", 22, 11, 26.4, 2711.41, 17.0, 1.14, 2),
    )
}
"""Classes C1 to C4 (Table 2, Figs. 24 to 35)."""

THESIS_TOTAL = (62, 88)
"""Tasks succeeded, tasks run: 70.45 %."""

THESIS_TYPICAL_PLANNING = "4 to 10 s"
"""The thesis's typical plan generation time (no mean is given)."""

THESIS_PLANNING_FAILURES: dict[str, int] = {
    "invalid storage stack build order": 6,
    "invalid storage stack unload order": 1,
    "other LLM issues (plan structure, skill use)": 4,
}
"""Planning issues (Fig. 36)."""

THESIS_EXECUTION_FAILURES: dict[str, int] = {
    "target cube not found in the required zone": 14,
    "no stack cube found in storage": 3,
    "no stack cube found": 2,
    "other execution failures": 3,
}
"""Execution failures (Fig. 37)."""
