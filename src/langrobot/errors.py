"""One root error class, and one error per subsystem.

Every message says what was wrong and what is allowed instead, so that a person
(or an LLM planner) can act on it.
"""

from __future__ import annotations


class LangrobotError(Exception):
    """Root of every error langrobot raises on purpose."""


class SceneError(LangrobotError):
    """A scene file or scene description is invalid."""


class WorldError(LangrobotError):
    """A skill cannot be applied to the symbolic world state."""


class CellError(LangrobotError):
    """The simulated cell cannot do what was asked (unreachable pose, bad setup)."""


class PerceptionError(LangrobotError):
    """The camera images cannot be turned into a scene map."""


class RegistryError(LangrobotError):
    """The skill registry is malformed or a skill/parameter is not in it."""


class PlanError(LangrobotError):
    """A skill plan is malformed or fails validation; nothing was executed."""


class PlanningError(LangrobotError):
    """An instruction cannot be turned into a plan (refusal with a reason)."""


class NotUnderstoodError(PlanningError):
    """The offline planner cannot account for the instruction's words (a word outside its
    vocabulary, no grammar rule fits). Any other :class:`PlanningError` from the parser
    means the words were understood and the task was refused for what it asks."""

    def __init__(self, reason: str, stuck_at: int | None = None) -> None:
        super().__init__(reason)
        self.stuck_at = stuck_at
        """The index of the instruction's word (as ``planning.words.lexicon.tokenize``
        counts them) where the planner stopped understanding: the unknown word, or where
        the grammar got stuck; None when no one word is the place."""


class LLMError(PlanningError):
    """The LLM planner is misconfigured or its server cannot be used (the message never
    holds the API key)."""


class BusError(LangrobotError):
    """The Redis data layer is unreachable or misused."""


def choices(values) -> str:
    """Format allowed values for an error message: ``'a', 'b' or 'c'``."""
    items = [repr(str(v)) for v in values]
    if not items:
        return "(none)"
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " or " + items[-1]
