"""The grammar's build frame: stacks in a colour order, bottom -> top.

"Build one mixed stack on red plane in order red, green, blue", "Build two mixed
stacks: first on ... ; second on ...", "Stack cubes on the green plate with blue at the
bottom, red in the middle and green on top", "Stack green on red on the blue plate",
"Build a tower on the storage plate from the bottom up: green, blue, red". The rules are
data, in ``planning/english/build.grammar``; their actions are in :mod:`build_actions`.
This class gives the clause rules of :mod:`grammar` their names.
"""

from __future__ import annotations

from langrobot.planning.english_grammar import english_grammar
from langrobot.planning.frames import BuildClause, MoveClause
from langrobot.planning.grammar_notes import NoteRules


class BuildRules(NoteRules):
    """Rules of the build frame (from ``build.grammar``)."""

    def build_clause(self) -> BuildClause | MoveClause | None:
        return english_grammar().run("build_clause", self)

    def on_top_clause(self) -> BuildClause | None:
        return english_grammar().run("on_top_clause", self)
