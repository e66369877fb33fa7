"""The actions of ``planning/english/clauses.grammar``: captured values -> frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match. :data:`PHRASES` are the few tests of
a token's form that the file calls as ``$name`` (what a word class cannot say).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.frames import (
    Clause,
    Cubes,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    Ref,
    RefKind,
    SortClause,
    Transfer,
)
from langrobot.planning.grammar_file import Match
from langrobot.planning.grammar_phrases import PhraseParser
from langrobot.planning.note_actions import value

__all__ = ["ACTIONS", "PHRASES"]


# --- tests of a token's form (phrases) --------------------------------------------------


def gerund(p: PhraseParser) -> bool | None:
    """A verb in its -ing form comes next ("(after) sorting", "(after) staging")."""
    tok = p.peek()
    if tok is None or tok.verb is None or not tok.text.endswith("ing"):
        return None
    return True


# --- clause ------------------------------------------------------------------------------


def clause_list(m: Match, got: Clause | list[Clause]) -> list[Clause]:
    """What a clause rule returned, as a list of clauses."""
    return got if isinstance(got, list) else [got]


def fronted(m: Match, role: str, where: Place) -> tuple[str, Place]:
    """A place written before the verb, as a source (``src``) or destination (``dst``)."""
    return role, where


def recap_sort(m: Match) -> list[Clause]:
    """ "after sorting, ...": the sort already asked for, recalled."""
    return [SortClause(Cubes("all cubes"), recap=True)]


def recap_core(m: Match, core: list[Clause]) -> list[Clause] | None:
    """ "after staging all three, ...": a clause already asked for, recalled. Only a
    recap of cubes already named can be skipped."""
    for c in core:
        if isinstance(c, MoveClause) and any(it.cubes.ref is None for it in c.items):
            return None
        if isinstance(c, SortClause | MoveClause):
            c.recap = True
    return core


# --- undo frame --------------------------------------------------------------------------


def undo(m: Match, kind: str) -> MoveClause:
    """Cubes of the move history back where they came from, the last moved first:
    ``it`` the cube of the latest move, ``them`` every cube of the latest instruction."""
    cubes = Cubes(m.text, ref=Ref(RefKind(kind), past=True))
    return MoveClause(
        "return", [Transfer(cubes, dest=Place(PlaceKind.ORIGIN))], order=OrderWord.REVERSE
    )


# --- move frame --------------------------------------------------------------------------


def verb_as(m: Match, verb: str) -> str:
    """The verb a phrasal verb stands for ("pick up and place" -> move)."""
    return verb


ACTIONS: dict[str, Callable[..., Any]] = {
    fn.__name__: fn
    for fn in (
        value,
        clause_list,
        fronted,
        recap_sort,
        recap_core,
        undo,
        verb_as,
    )
}
"""The actions by the name the grammar uses."""

PHRASES: dict[str, Callable[..., Any]] = {"gerund": gerund}
"""Tests of a token's form, called as ``$name``."""
