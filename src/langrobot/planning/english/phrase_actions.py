"""The actions of ``planning/english/phrases.grammar`` for order words and marked colour
sequences (those of transfer items are in
:mod:`~langrobot.planning.english.transfer_actions`); and the word-class tests the file
calls as ``$name``.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.english.phrases import PhraseParser
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import Kind
from langrobot.world.locations import Color

__all__ = ["ACTIONS", "PHRASES"]


def here(m: Match) -> int:
    """The position of the next word."""
    return m.start


def appositive_restates(m: Match) -> bool:
    """ ", one on top of the other": what putting several cubes on one plate does anyway."""
    return True


def order_that(m: Match) -> tuple[str]:
    """ "in that order", "respectively": the order written."""
    return ("that",)


def order_any(m: Match) -> tuple[str]:
    """ "in any order": the order is left open."""
    return ("any",)


def order_written(m: Match) -> tuple[str]:
    """ "one by one", "one after another": the order written, unless one was given."""
    return ("written",)


def order_reverse(m: Match) -> tuple[str]:
    """ "in reverse order"."""
    return ("reverse",)


def order_colors(m: Match, colors: tuple[Color, ...]) -> tuple[str, tuple[Color, ...]] | None:
    """ "in order blue, green, red": the colours in that order (at least two)."""
    if len(colors) < 2:
        return None
    return ("colors", colors)


def marked_color(m: Match, mark: str, color: Color) -> tuple[str | None, Color]:
    """One part of a sequence of colours with markers: its marker's rank (None without
    one) and its colour."""
    return mark or None, color


def marked_colors(
    m: Match, first: tuple[str | None, Color], more: list[tuple[str | None, Color]]
) -> tuple[Color, ...] | None:
    """The colours of a sequence with markers: two or more, the first marked "first",
    and every marker agreeing with the position it is written at."""
    parts = [first, *more]
    marks = [mark for mark, _ in parts]
    if len(parts) < 2 or marks[0] != "first" or not PhraseParser.marks_fit(marks):
        return None
    return tuple(color for _, color in parts)


ACTIONS = by_name(
    marked_color,
    marked_colors,
    appositive_restates,
    here,
    order_that,
    order_any,
    order_written,
    order_reverse,
    order_colors,
)
"""The order-word and colour-sequence actions by the name the grammar uses."""


def noun_word(p: PhraseParser) -> bool | None:
    """The next word is a noun of the cell (the class of the word, not a lemma)."""
    tok = p.peek()
    return True if tok is not None and tok.kind == Kind.NOUN else None


def verb_word(p: PhraseParser) -> bool | None:
    """The next word is a verb the grammar has a frame for."""
    tok = p.peek()
    return True if tok is not None and tok.kind == Kind.VERB else None


PHRASES: dict[str, Callable[..., Any]] = {"noun_word": noun_word, "verb_word": verb_word}
"""Tests of the next word's class that the file calls as ``$name`` (they consume nothing)."""
