"""The thesis's refusal plan: ``{"warning": REFUSAL_PREFIX + reason}``.

Every planner, the compiler and the bus build refusals with :func:`refusal_plan`.
Its prefix is written once, in :mod:`langrobot.runtime` (the contract between the
layers, where :meth:`PlanResult.refusal <langrobot.runtime.PlanResult.refusal>` needs
it); the plan contract names both here.
"""

from __future__ import annotations

from langrobot.runtime import REFUSAL_PREFIX, refusal_plan

__all__ = ["REFUSAL_PREFIX", "refusal_plan"]
