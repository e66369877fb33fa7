"""The offline planner's grammar as one whole: the grammar files of ``planning/english``
with their action tables and the tests written in Python that they call (``$name``).

A topic adds its file to :data:`FILES` and its actions to :data:`ACTION_TABLES`; an
action name may be used by one table only, and a rule name by one file only (both are
checked when the grammar is loaded).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache
from pathlib import Path
from typing import Any

from langrobot.planning.english.build_actions import ACTIONS as BUILD_ACTIONS
from langrobot.planning.english.clause_actions import ACTIONS as CLAUSE_ACTIONS
from langrobot.planning.english.clause_actions import PHRASES as CLAUSE_PHRASES
from langrobot.planning.english.cube_actions import ACTIONS as CUBE_ACTIONS
from langrobot.planning.english.frame_actions import ACTIONS as FRAME_ACTIONS
from langrobot.planning.english.goal_actions import ACTIONS as GOAL_ACTIONS
from langrobot.planning.english.modifier_actions import ACTIONS as MODIFIER_ACTIONS
from langrobot.planning.english.modifier_actions import PHRASES as MODIFIER_PHRASES
from langrobot.planning.english.note_actions import ACTIONS as NOTE_ACTIONS
from langrobot.planning.english.phrase_actions import ACTIONS as PHRASE_ACTIONS
from langrobot.planning.english.phrase_actions import PHRASES as PHRASE_TESTS
from langrobot.planning.english.place_actions import ACTIONS as PLACE_ACTIONS
from langrobot.planning.english.position_actions import ACTIONS as POSITION_ACTIONS
from langrobot.planning.english.sort_actions import ACTIONS as SORT_ACTIONS
from langrobot.planning.english.sort_actions import PHRASES as SORT_PHRASES
from langrobot.planning.english.transfer_actions import ACTIONS as TRANSFER_ACTIONS
from langrobot.planning.peg.engine import GrammarFile, GrammarFileError, load_grammar

__all__ = ["ENGLISH", "FILES", "PHRASES", "english_grammar"]

ENGLISH = Path(__file__).parent
"""Where the grammar files are (this package)."""

FILES: tuple[str, ...] = (
    "notes.grammar",
    "clauses.grammar",
    "frames.grammar",
    "phrases.grammar",
    "build.grammar",
    "goals.grammar",
    "modifiers.grammar",
)
"""The grammar files, in the order they are read."""

ACTION_TABLES: tuple[Mapping[str, Callable[..., Any]], ...] = (
    NOTE_ACTIONS,
    CLAUSE_ACTIONS,
    FRAME_ACTIONS,
    SORT_ACTIONS,
    PLACE_ACTIONS,
    CUBE_ACTIONS,
    PHRASE_ACTIONS,
    TRANSFER_ACTIONS,
    BUILD_ACTIONS,
    POSITION_ACTIONS,
    GOAL_ACTIONS,
    MODIFIER_ACTIONS,
)
"""The action tables of the files."""


PHRASES: dict[str, Callable[..., Any]] = {
    **CLAUSE_PHRASES,
    **SORT_PHRASES,
    **PHRASE_TESTS,
    **MODIFIER_PHRASES,
}
"""The tests written in Python that the grammar files call as ``$name`` (they consume nothing)."""


def _actions() -> dict[str, Callable[..., Any]]:
    merged: dict[str, Callable[..., Any]] = {}
    for table in ACTION_TABLES:
        for name, fn in table.items():
            if name in merged and merged[name] is not fn:
                raise GrammarFileError(f"two action tables define {name!r}")
            merged[name] = fn
    return merged


@cache
def english_grammar() -> GrammarFile:
    """All grammar files, read and checked once."""
    return load_grammar(ENGLISH, FILES, _actions(), PHRASES)
