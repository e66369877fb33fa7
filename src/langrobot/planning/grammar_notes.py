"""The grammar's rules for notes, order constraints and sequence patterns.

Clauses such as "use one cube per color only", "stop after final placement",
"finish all green placements before any blue placement" and "alternate destination
planes as much as possible": they move nothing themselves. The rules are data, in
``planning/english/notes.grammar``; their actions are in :mod:`note_actions`. This
class gives the clause rules of :mod:`grammar` their names.
"""

from __future__ import annotations

from langrobot.planning.english_grammar import english_grammar
from langrobot.planning.frames import Clause, MoveClause, NoteClause, PatternClause
from langrobot.planning.grammar_phrases import PhraseParser


class NoteRules(PhraseParser):
    """Rules for clauses that constrain or restate (from ``notes.grammar``)."""

    def one_per_color_words(self) -> bool | None:
        return english_grammar().run("one_per_color", self)

    def sorted_goal(self) -> bool | None:
        return english_grammar().run("sorted_goal", self)

    def note_clause(self) -> NoteClause | None:
        return english_grammar().run("note_clause", self)

    def ensure_clause(self) -> MoveClause | None:
        return english_grammar().run("ensure_clause", self)

    def order_clause(self) -> list[Clause] | None:
        return english_grammar().run("order_clause", self)

    def pattern_clause(self) -> PatternClause | None:
        return english_grammar().run("pattern_clause", self)
