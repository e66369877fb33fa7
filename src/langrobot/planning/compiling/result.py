"""What the compilers return: a checked plan and its prediction, or a refusal; and the plan
JSON written from a list of transfers (shared by the step-by-step compiler and the goal
solver's skill writer)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Self

from langrobot.errors import PlanningError
from langrobot.planning.compiling.steps import Transfer
from langrobot.plans.refusal import refusal_plan
from langrobot.world.state import WorldState


@dataclass
class CompileResult:
    """A compiled plan with what the world model predicts it does, or a refusal."""

    ok: bool
    """True when :attr:`plan` is a validated ``{"children": [...]}`` plan."""
    plan: dict[str, Any]
    """The thesis's plan JSON, or a refusal (:func:`langrobot.plans.refusal.refusal_plan`)."""
    predicted: WorldState
    """The state after the plan (the input state when refused)."""
    transfers: list[Transfer] = field(default_factory=list)
    """The intended transfers, in plan order, with cube ids."""
    reason: str | None = None
    """Why the program was refused (None when ok)."""
    seconds: float = 0.0
    """Compile time."""
    nodes: int = 0
    """How many partial plans the search tried."""
    notes: list[str] = field(default_factory=list)
    """What the record should say about how the plan was found ("planned as a goal ...",
    "the order costs 1 move(s) over the optimum ...")."""

    @classmethod
    def refused(cls, state: WorldState, reason: str, started: float, nodes: int = 0) -> Self:
        """A refusal: the refusal plan with ``reason``, the input state as the prediction,
        the time since ``started`` (a ``perf_counter`` reading) and the nodes tried."""
        return cls(
            ok=False,
            plan=refusal_plan(reason),
            predicted=state.copy(),
            reason=reason,
            seconds=time.perf_counter() - started,
            nodes=nodes,
        )

    @classmethod
    def accepted(
        cls,
        plan: dict[str, Any],
        predicted: WorldState,
        transfers: list[Transfer],
        started: float,
        nodes: int = 0,
        notes: list[str] | None = None,
        **more: Any,
    ) -> Self:
        """A validated plan with the validator's prediction, the time since ``started``
        (a ``perf_counter`` reading), the nodes tried, the notes, and ``more`` fields of
        a subclass."""
        return cls(
            ok=True,
            plan=plan,
            predicted=predicted,
            transfers=transfers,
            seconds=time.perf_counter() - started,
            nodes=nodes,
            notes=list(notes or []),
            **more,
        )

    def raise_if_refused(self) -> None:
        """Raise :class:`PlanningError` with the reason when the program was refused."""
        if not self.ok:
            raise PlanningError(self.reason or "refused")

    def to_dict(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "plan": self.plan,
            "reason": self.reason,
            "transfers": [t.to_dict() for t in self.transfers],
            "predicted_final": self.predicted.final(),
            "seconds": round(self.seconds, 6),
            "nodes": self.nodes,
            **({"notes": list(self.notes)} if self.notes else {}),
        }


def build_plan(transfers: list[Transfer]) -> dict[str, Any]:
    """The thesis's plan JSON for a list of transfers (one ScanSearchArea first).

    A transfer without a search ``zone`` is the held cube's: only its PlaceCube.
    """
    children: list[dict[str, Any]] = [{"behaviour": "ScanSearchArea"}]
    for t in transfers:
        if t.zone is None:
            children.append({"behaviour": "PlaceCube", "target_loc": t.target_loc})
            continue
        children.append(
            {"behaviour": "TargetedSearch", "target_color": t.color.value, "zone": t.zone.value}
        )
        children.append({"behaviour": "PickUpCube"})
        children.append({"behaviour": "PlaceCube", "target_loc": t.target_loc})
    return {"children": children}
