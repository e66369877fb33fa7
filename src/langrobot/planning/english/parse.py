"""The grammar: tokens -> clause frames, by grammar rules tried in order (first match wins).

An instruction is a sequence of clauses joined by punctuation, "and", "but" and
order adverbs (first, then, next, after that, finally ...). Each clause starts
with a verb whose frame decides what may follow (see docs/offline-planner.md for
the list). Noun phrases are compositional: a quantity, adjectives (colours,
"non-red", "top", "remaining", a zone), a head noun and post-modifiers; items of
a list can share a trailing source or destination. Every token must be consumed
by some rule: if parsing stops before the end, :class:`GrammarError` names the
word where it got stuck.

The rules are grammar files (``planning/english/*.grammar``, read as one by
:mod:`langrobot.planning.english.grammar`; the notation in :mod:`langrobot.planning.peg.notation`): ``instruction`` and the
clause rules start in ``clauses.grammar``. This module is the parser they run on and
the entry points.
"""

from __future__ import annotations

from langrobot.planning.english.frames import Clause
from langrobot.planning.english.grammar import english_grammar
from langrobot.planning.english.phrases import (
    PUT_VERBS,
    UNSTACK_VERBS,
    GrammarError,
    PhraseParser,
)
from langrobot.planning.words.lexicon import Token

__all__ = ["GrammarError", "PUT_VERBS", "UNSTACK_VERBS", "parse_clauses", "parse_readings"]


class _Parser(PhraseParser):
    """The parser the grammar files run on (tokens, primitives, the Python phrase rules)."""

    # --- instruction and clauses --------------------------------------------------------

    def instruction(self) -> list[Clause]:
        """The instruction's clauses; raises :class:`GrammarError` where no rule fits."""
        return english_grammar().run("instruction", self)


def parse_clauses(tokens: list[Token]) -> list[Clause]:
    """Parse tokens into clause frames; raises :class:`GrammarError` where no rule fits."""
    return _Parser(tokens).instruction()


MAX_FORKS = 4
"""At most this many points of ambiguity are read in their other ways."""


def parse_readings(tokens: list[Token]) -> list[tuple[str, list[Clause]]]:
    """The readings of the tokens, as (description, clause frames): the first parse, then
    one parse for each other alternative of a readings group (``{ ... }`` in a grammar
    file) that matched too. One reading: its description is empty. Raises
    :class:`GrammarError` when the first parse fails; another reading that fails later on
    is no reading."""
    parser = _Parser(tokens)
    clauses = parser.instruction()
    forks = list({f.key: f for f in parser.forks}.values())[:MAX_FORKS]
    readings: list[tuple[str, list[Clause]]] = []
    seen = {repr(clauses)}
    for fork in forks:
        for alternative, description in fork.readings:
            if alternative == fork.chosen:
                continue
            other = _Parser(tokens)
            other.choices = {fork.key: alternative}
            try:
                got = other.instruction()
            except GrammarError:
                continue
            if repr(got) not in seen:
                seen.add(repr(got))
                readings.append((description, got))
    if not readings:
        return [("", clauses)]
    chosen = [d for f in forks for k, d in f.readings if k == f.chosen]
    return [("; ".join(chosen), clauses), *readings]
