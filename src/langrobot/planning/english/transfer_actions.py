"""The actions of ``planning/english/phrases.grammar`` for transfer items: what an item
moves, its prepositional phrases, a place read again as where the cubes go, and
parentheses.

A transfer item's prepositional phrases are read as pieces (:data:`Addition`) by a
yielding repetition, and :func:`added` adds them to the item in order: an action rejects
the item when one contradicts it, and the repetition gives that piece back with the words
after it. So the phrases stop before the first that contradicts the item, with no action
moving the cursor. The actions work on copies: a yielding repetition calls them again with
the same values.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from langrobot.planning.english.frames import Cubes, Located, Place, PlaceKind, Transfer
from langrobot.planning.english.phrases import GrammarError
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import Token
from langrobot.world.locations import Color

__all__ = ["ACTIONS", "Addition", "added"]

Addition = tuple[str, int, Any]
"""What one piece of the prepositional phrases adds to a transfer item: (what, where it
starts, value)."""

_RANKS = {"first": 1, "second": 2, "third": 3, "last": 99}


def added(item: Transfer, pieces: Sequence[Addition]) -> tuple[Transfer, int]:
    """A copy of ``item`` with the pieces added in order, up to the first that contradicts
    it (a second source or destination, a preposition with no place after it), and how
    many were added. "on top of each" takes one cube "on top of each" (the piece "other
    ..." is not added) and several cubes only onto a plate; "where it was" after "back"
    restates it only where "back" gave the destination."""
    item = replace(item)
    gave_back = False
    for k, (what, _, value) in enumerate(pieces):
        before = pieces[k - 1][0] if k else None
        if what == "source":
            if item.source is not None:
                return item, k
            item.source = value
        elif what == "dest":
            if value is None or item.dest is not None:
                return item, k
            item.dest, over = value
            if over is not None:
                item.over = over
        elif what == "each":
            if item.dest is not None:
                return item, k
            if item.cubes.count == 1:
                item.dest = Place(PlaceKind.EACH)
            elif not _plate_next(pieces, k):
                return item, k
        elif what == "each_other":
            if before != "each" or item.cubes.count == 1:
                return item, k
            item.dest = value
        elif what == "back":
            gave_back = item.dest is None
            if gave_back:
                item.dest = Place(PlaceKind.ORIGIN)
        elif what == "where":
            if before != "back" or not gave_back:
                return item, k
        elif what == "rank":
            item.rank = value
    return item, len(pieces)


def _plate_next(pieces: Sequence[Addition], k: int) -> bool:
    """Whether "on top of each" (piece ``k``) goes on with "other on <a plate>"."""
    if k + 1 >= len(pieces):
        return False
    what, _, where = pieces[k + 1]
    return what == "each_other" and where is not None and where.kind == PlaceKind.PLATE


# --- items ------------------------------------------------------------------------------


def transfer_of(m: Match, cubes: Cubes) -> Transfer:
    """A transfer item of these cubes (where from and where to follow)."""
    return Transfer(cubes)


def transfer_top_of(m: Match, where: Place) -> Transfer | None:
    """ "(unstack) the storage stack": the top cube of a plate's stack or of the stacks."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS):
        return None
    return Transfer(Cubes(f"all cubes of {where.describe()}"), source=where)


def with_places(m: Match, item: Transfer, pieces: list[Addition]) -> Transfer | None:
    """The item with its prepositional phrases, or None when one contradicts it."""
    got, n = added(item, pieces)
    return got if n == len(pieces) else None


def placed_transfer(
    m: Match, item: Transfer, pieces: list[Addition], end: bool | None
) -> Transfer | None:
    """After put/place/set: the item with its prepositional phrases; where they add
    nothing (none follows, nor "down" ...), a cube phrase that ends with where its cubes
    lie has those words read as where they go ("put a red cube in the bottom zone": where
    it lies would leave it nowhere), when that reading gives a destination and ends with
    the phrase."""
    got = with_places(m, item, pieces)
    if got is None or pieces or end is not None:
        return got
    return _placed(item) or got


def _placed(item: Transfer) -> Transfer | None:
    located: Located | None = item.cubes.located
    if located is None or item.source is not None or item.dest is not None:
        return None
    placed = Transfer(item.cubes.with_(source=None, text=located.text, located=None))
    got, n = added(placed, located.pieces)
    stop = located.pieces[n][1] if n < len(located.pieces) else located.reading_end
    return got if got.dest is not None and stop == located.phrase_end else None


def located_reading(m: Match, pieces: list[Addition]) -> tuple[tuple[Addition, ...], int]:
    """A cube phrase's place read again as prepositional phrases: the pieces, and where
    they end."""
    return tuple(pieces), m.parser.i


_LEADS = ("open", "sourced", "first")


def places(m: Match, lead: str, pieces: list[Addition]) -> Transfer | None:
    """Prepositional phrases as an item of no cubes (``lead`` says what they follow, see
    ``places(item)`` in the grammar); "first" ones must give a source or a destination."""
    if lead not in _LEADS:
        raise ValueError(f"places({lead}): the rule is called with one of {', '.join(_LEADS)}")
    item = Transfer(Cubes(""), source=Place(PlaceKind.ORIGIN) if lead == "sourced" else None)
    got = with_places(m, item, pieces)
    if got is not None and lead == "first" and got.dest is None and got.source is None:
        return None
    return got


# --- the pieces of the prepositional phrases --------------------------------------------


def prep_source(m: Match, where: Place) -> Addition:
    """ "from the right zone", "off the storage stack", "out of storage": the source."""
    return ("source", m.start, where)


def prep_each(m: Match) -> Addition:
    """ "on top of each" (before "other on|onto")."""
    return ("each", m.start, None)


def prep_each_other(m: Match, where: Place | None) -> Addition:
    """ "(on top of each) other on the blue plate": the plate (for several cubes)."""
    return ("each_other", m.start, where)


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


def prep_back(m: Match) -> Addition:
    """ "back": back where the cubes came from."""
    return ("back", m.start, None)


def prep_where(m: Match, where: Place) -> Addition:
    """ "(back) where it was / where it came from": it restates "back"."""
    return ("where", m.start, None)


def prep_rank(m: Match, word: str) -> Addition:
    """ "first", "second", "last": the item's rank in the clause's order."""
    return ("rank", m.start, _RANKS.get(word, 1))


# --- parentheses ------------------------------------------------------------------------

Parenthesis = tuple[str, Any, Token | None]
"""What a parenthesis says: (what, value, its "(" where it splits the phrase)."""


def paren_source(m: Match, where: Place) -> Parenthesis:
    """ "(both from center)": where all the cubes come from."""
    return ("source", where, None)


def paren_unchanged(m: Match) -> Parenthesis:
    """ "(both ..." without "from": the phrase is left as it is."""
    return ("unchanged", None, None)


def paren_part(m: Match, count: int, pieces: list[Addition]) -> Transfer | None:
    """ "one from center": so many cubes and where they come from (all its phrases apply)."""
    return with_places(m, Transfer(Cubes(f"{count}", count=count)), pieces)


def paren_split(m: Match, first: Transfer, more: list[Transfer]) -> Parenthesis:
    """ "(one from center and one from right)": the phrase split by source."""
    return ("split", [first, *more], m.parser.t[m.start])


def with_parenthesis(m: Match, item: Transfer, paren: Parenthesis | None) -> Transfer:
    """The item with what its parenthesis says: a source, or its cubes split by source."""
    if paren is None:
        return item
    what, value, at = paren
    item = replace(item)
    if what == "source":
        item.source = value
    elif what == "split":
        total = sum(s.cubes.count or 0 for s in value)
        if item.cubes.count is not None and total != item.cubes.count:
            raise GrammarError(
                f"the parenthesis splits {item.cubes.text!r} into {total} cubes, "
                f"but the phrase names {item.cubes.count}",
                at,
            )
        split = tuple((s.cubes.count, s.source) for s in value)
        item.cubes = item.cubes.with_(split=split)
    return item


ACTIONS = by_name(
    transfer_of,
    transfer_top_of,
    with_places,
    placed_transfer,
    located_reading,
    places,
    prep_source,
    prep_each,
    prep_each_other,
    prep_on_top,
    prep_dest,
    dest_appositive,
    prep_back,
    prep_where,
    prep_rank,
    paren_source,
    paren_unchanged,
    paren_part,
    paren_split,
    with_parenthesis,
)
"""The transfer-item actions by the name the grammar uses."""
