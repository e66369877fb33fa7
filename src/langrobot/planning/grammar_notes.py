"""The grammar's rules for notes, order constraints and sequence patterns.

Clauses such as "use one cube per color only", "stop after final placement",
"finish all green placements before any blue placement" and "alternate destination
planes as much as possible": they move nothing themselves. The rules are data, in
``planning/english/notes.grammar``; their actions are in :mod:`note_actions`. This
class gives the clause rules of :mod:`grammar` their names, and the file its phrase
rules (places and cube selections, still written in Python).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

from langrobot.planning.frames import Clause, Cubes, MoveClause, NoteClause, PatternClause, Transfer
from langrobot.planning.grammar_file import GrammarFile, load_grammar
from langrobot.planning.grammar_phrases import PhraseParser
from langrobot.planning.note_actions import ACTIONS


def _places(p: PhraseParser) -> Transfer:
    """Whatever prepositional phrases follow ("from the right zone to the red plane")."""
    item = Transfer(Cubes(""))
    p.prepositions(item)
    return item


PHRASES: dict[str, Callable[..., Any]] = {
    "place": PhraseParser.place,
    "selection": PhraseParser.selection,
    "color_list": PhraseParser.color_list,
    "places": _places,
}
"""The phrase rules written in Python that the grammar file calls as ``$name``."""


@cache
def notes_grammar() -> GrammarFile:
    """``notes.grammar``, read and checked once."""
    return load_grammar("notes.grammar", ACTIONS, PHRASES)


class NoteRules(PhraseParser):
    """Rules for clauses that constrain or restate (from ``notes.grammar``)."""

    def one_per_color_words(self) -> bool | None:
        return notes_grammar().run("one_per_color", self)

    def sorted_goal(self) -> bool | None:
        return notes_grammar().run("sorted_goal", self)

    def note_clause(self) -> NoteClause | None:
        return notes_grammar().run("note_clause", self)

    def ensure_clause(self) -> MoveClause | None:
        return notes_grammar().run("ensure_clause", self)

    def order_clause(self) -> list[Clause] | None:
        return notes_grammar().run("order_clause", self)

    def pattern_clause(self) -> PatternClause | None:
        return notes_grammar().run("pattern_clause", self)
