"""The actions of ``planning/english/phrases.grammar`` for transfer items: captured values
-> :class:`~langrobot.planning.english.frames.Transfer` items, the additions of their
prepositional phrases, parentheses and order words; and the word-class tests the file
calls as ``$name``.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.english.frames import Cubes, Place, PlaceKind, Transfer
from langrobot.planning.english.phrases import (
    Addition,
    PhraseParser,
    apply_prepositions,
)
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import Kind
from langrobot.world.locations import Color

__all__ = ["ACTIONS", "PHRASES"]


def transfer_of(m: Match, cubes: Cubes) -> Transfer:
    """A transfer item of these cubes (where from and where to follow)."""
    return Transfer(cubes)


def transfer_top_of(m: Match, where: Place) -> Transfer | None:
    """ "(unstack) the storage stack": the top cube of a plate's stack or of the stacks."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS):
        return None
    return Transfer(Cubes(f"all cubes of {where.describe()}"), source=where)


def listed_prepositions(m: Match, items: list[Addition]) -> list[Addition]:
    """The additions of the prepositional phrases, in the order written."""
    return items


def prep_source(m: Match, where: Place) -> Addition:
    """ "from the right zone", "off the storage stack", "out of storage": the source."""
    return ("source", m.start, where)


def prep_each_other(m: Match, each_at: int, where: Place | None) -> Addition:
    """ "on top of each other on the blue plate": the plate (for several cubes)."""
    return ("each_other", m.start, (each_at, where))


def prep_on_top(m: Match) -> Addition:
    """ "on top": on the stack the latest clause built or placed onto."""
    return ("dest", m.start, (Place(PlaceKind.LAST), None))


def prep_dest(m: Match, dest: tuple[Place, Color | None] | None) -> Addition:
    """ "to the red plane", "onto the blue cube": the destination (None: no place follows
    the preposition, which ends the phrases)."""
    return ("dest", m.start, dest)


def dest_appositive(
    m: Match, where: Place, over: Color | bool | None
) -> tuple[Place, Color | None]:
    """A destination and the colour of the cube it lands on (", on top of the green one")."""
    return where, over if isinstance(over, Color) else None


def prep_back(m: Match, where_at: int | None) -> Addition:
    """ "back (where it was)": back where the cubes came from (``where_at``: where the
    words "where it was" start)."""
    return ("back", m.start, where_at)


def back_where(m: Match, where_at: int, where: Place) -> int:
    """ "(back) where it came from": it restates "back"; the value is where it starts."""
    return where_at


def here(m: Match) -> int:
    """The position of the next word."""
    return m.start


def prep_rank(m: Match, word: str) -> Addition:
    """ "first", "second", "last": the item's rank in the clause's order."""
    return ("rank", m.start, {"first": 1, "second": 2, "third": 3, "last": 99}.get(word, 1))


def paren_source(m: Match, where: Place) -> tuple[str, Place]:
    """ "(both from center)": where all the cubes come from."""
    return ("source", where)


def paren_unchanged(m: Match) -> tuple[str, None]:
    """ "(both ..." without "from": the phrase is left as it is."""
    return ("unchanged", None)


def paren_part(m: Match, count: int, additions: list[Addition]) -> Transfer | None:
    """ "one from center": so many cubes and where they come from."""
    sub = Transfer(Cubes(f"{count}", count=count))
    if apply_prepositions(sub, additions) is not None:
        return None
    return sub


def paren_split(m: Match, first: Transfer, more: list[Transfer]) -> tuple[str, list[Transfer]]:
    """ "(one from center and one from right)": the phrase split by source."""
    return ("split", [first, *more])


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
    transfer_of,
    transfer_top_of,
    listed_prepositions,
    prep_source,
    prep_each_other,
    prep_on_top,
    prep_dest,
    dest_appositive,
    prep_back,
    back_where,
    here,
    prep_rank,
    paren_source,
    paren_unchanged,
    paren_part,
    paren_split,
    order_that,
    order_any,
    order_written,
    order_reverse,
    order_colors,
)
"""The transfer-item actions by the name the grammar uses."""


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
