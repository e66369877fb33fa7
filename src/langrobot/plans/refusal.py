"""The thesis's refusal plan: ``{"warning": "instruction unclear or invalid: <reason>"}``.

The one place its prefix is written; every planner, the compiler and the bus build
refusals with :func:`refusal_plan`.
"""

from __future__ import annotations

from typing import Any

REFUSAL_PREFIX = "instruction unclear or invalid: "
"""The thesis's refusal text starts with this."""


def refusal_plan(reason: str) -> dict[str, Any]:
    """The refusal plan for ``reason`` (the prefix is added once, never twice)."""
    text = reason if reason.startswith(REFUSAL_PREFIX) else REFUSAL_PREFIX + reason
    return {"warning": text}
