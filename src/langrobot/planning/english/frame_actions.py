"""The actions of ``planning/english/frames.grammar``: captured values -> clause frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from langrobot.planning.english.clause_actions import take_trail
from langrobot.planning.english.frames import (
    Clause,
    Composite,
    CompositeClause,
    Cubes,
    DescribeClause,
    HeldClause,
    MoveClause,
    NoteClause,
    NoteKind,
    OrderWord,
    Place,
    PlaceKind,
    RefKind,
    SortClause,
    Transfer,
)
from langrobot.planning.english.phrases import _MARKS, GrammarError, PhraseParser
from langrobot.planning.peg.engine import Match, by_name
from langrobot.world.locations import Color, Plate

__all__ = ["ACTIONS", "PHRASES", "Trailing"]


# --- places ------------------------------------------------------------------------------


def plate_of(m: Match, where: Place) -> Plate | None:
    """The plate a place names (a plate, not a zone or several plates)."""
    if where.kind != PlaceKind.PLATE or where.plate is None:
        return None
    return where.plate


def plate_or_zone(m: Match, where: Place) -> Place | None:
    """Accepts a plate or a zone (a place that holds cubes one can name)."""
    return where if where.kind in (PlaceKind.PLATE, PlaceKind.ZONE) else None


# --- unstacking order --------------------------------------------------------------------


def unstack_order(m: Match, first: Plate, more: list[Plate]) -> MoveClause:
    """The top cube of each plate, unstacked in the order the plates are listed."""
    items = [
        Transfer(
            Cubes(f"top of {p.value}", count=1, top=True),
            source=Place(PlaceKind.PLATE, plate=p),
        )
        for p in (first, *more)
    ]
    return MoveClause("unstack", items, order=OrderWord.IN_THAT_ORDER, pick_only=True)


# --- buffer and clear --------------------------------------------------------------------


@dataclass
class Trailing:
    """A move clause whose trail the move frame reads next (``move_trail`` of
    clauses.grammar), then :meth:`finish`."""

    clause: MoveClause
    fill: Place | None = None
    """Where the items that still say nowhere to go go, after the trail (a buffer)."""

    def finish(self) -> MoveClause:
        """The clause, its items without a destination sent to ``fill``."""
        if self.fill is not None:
            for it in self.clause.items:
                if it.dest is None:
                    it.dest = self.fill
        return self.clause


def trailed(m: Match, got: Trailing, trail: list[tuple[str, Any, int]]) -> MoveClause:
    """The clause with the parts of the move frame's trail that fit it, then finished."""
    take_trail(m.parser, got.clause, trail)
    return got.finish()


def stage_items(m: Match, first: Transfer, more: list[Transfer]) -> MoveClause:
    """Transfers without a verb; a place written once at the end goes to the others."""
    items = [first, *more]
    PhraseParser.distribute(items)
    return MoveClause("stage", items)


def buffer(m: Match, where: Place, clause: MoveClause) -> Trailing:
    """The staged items go to the buffer unless they say otherwise."""
    return Trailing(clause, fill=where)


def take_apart(m: Match) -> str:
    """ "take apart" clears."""
    return "clear"


def cleared_place(m: Match, where: Place) -> Place | None:
    """Accepts a plate, several plates or a zone (what can be cleared)."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS, PlaceKind.ZONE):
        return None
    return where


def _lists_items(verb: str, where: Place) -> bool:
    """Whether "clear/empty/unload P" may go on with what happens to P's cubes."""
    return where.kind in (PlaceKind.PLATE, PlaceKind.ZONE) and verb in ("clear", "empty", "unload")


def _sourced(cubes: Cubes, where: Place, places: Transfer) -> Transfer:
    return Transfer(cubes, source=where, dest=places.dest, rank=places.rank, over=places.over)


def clear_putting(m: Match, verb: str, where: Place, places: Transfer) -> MoveClause | None:
    """ "empty the right zone, putting its cubes on the red plate": all of them go there."""
    if not _lists_items(verb, where) or places.dest is None:
        return None
    item = _sourced(Cubes(f"all cubes of {where.describe()}"), where, places)
    return MoveClause("clear", [item], clears=where)


def list_mark(m: Match, word: str | None) -> str:
    """The rank a marker gives its item ("" when there is none)."""
    return _MARKS[word] if word is not None else ""


def everything_else(m: Match, places: Transfer) -> Transfer:
    """ "everything else (to storage)": the cubes still there."""
    return Transfer(
        Cubes("everything else", remaining=True),
        source=places.source,
        dest=places.dest,
        rank=places.rank,
        over=places.over,
    )


def clear_item(
    m: Match, mark: str, item: Transfer, goes: Transfer | str
) -> tuple[str, Transfer] | None:
    """An item of a cleared place's list, with its marker; "the blue cube goes to the
    blue plate" (only where nothing said before where it goes; ``none``: no "goes")."""
    if isinstance(goes, Transfer):
        if item.dest is not None:
            return None
        item.dest = goes.dest
        item.source = item.source or goes.source
        item.rank = goes.rank if goes.rank is not None else item.rank
        item.over = goes.over or item.over
    return mark, item


def clear_listed(
    m: Match, verb: str, where: Place, listed: list[tuple[str, Transfer]]
) -> MoveClause | None:
    """Each item from the place cleared, in the written order: every item says where it
    goes, "everything else" comes last, "reds to the red plate" are the place's cubes of
    that colour, and the markers agree with where their items are written."""
    if not _lists_items(verb, where):
        return None
    items: list[Transfer] = []
    for _, item in listed:
        if item.dest is None or (items and items[-1].cubes.text == "everything else"):
            return None
        ref = item.cubes.ref
        if ref is not None and ref.kind == RefKind.COLOR and ref.color is not None:
            plural = item.cubes.text.endswith("s")
            item.cubes = Cubes(item.cubes.text, count=None if plural else 1, colors=(ref.color,))
        elif ref is not None:
            return None
        own = item.source or item.cubes.source
        if own is not None and own != where:
            return None
        item.source, item.cubes = where, item.cubes.with_(source=None)
        items.append(item)
    if not PhraseParser.marks_fit([mark or None for mark, _ in listed]):
        return None
    return MoveClause("move", items, order=OrderWord.IN_THAT_ORDER, clears=where)


def clear_by(m: Match, where: Place, inner: Clause | list[Clause]) -> Clause | None:
    """ "clear P by moving ... from each ...": the inner clause, "each" being P (or each
    of P's plates)."""
    plates = where.plates or ((where.plate,) if where.plate else ())
    if isinstance(inner, SortClause):
        if inner.cubes.source is not None and inner.cubes.source.kind == PlaceKind.EACH:
            inner.cubes = inner.cubes.with_(source=where)
        return inner
    if not isinstance(inner, MoveClause):
        return None
    if where.kind == PlaceKind.ZONE or len(plates) == 1:
        for it in inner.items:
            if it.cubes.source is not None and it.cubes.source.kind == PlaceKind.EACH:
                it.cubes = it.cubes.with_(source=where)
            if it.source is not None and it.source.kind == PlaceKind.EACH:
                it.source = where
    inner.each = plates
    return inner


def clear_all(
    m: Match, verb: str, where: Place, listed: bool | None, places: Transfer
) -> Trailing | None:
    """Every cube of the place, to where the words after it say (a zone's cubes need
    somewhere to go; a plate's are picked up when nothing says where). Not after
    "unstack", nor where the place's cubes are listed (": ...", ", putting its cubes
    ..."): a list that does not fit refuses the clause."""
    if verb == "unstack" or (listed and _lists_items(verb, where)):
        return None
    item = _sourced(Cubes(f"all cubes of {where.describe()}"), where, places)
    if where.kind == PlaceKind.ZONE and item.dest is None:
        return None
    clears = where if where.kind == PlaceKind.ZONE else None
    return Trailing(MoveClause("clear", [item], pick_only=item.dest is None, clears=clears))


# --- composite moves ---------------------------------------------------------------------


def swap_tops(m: Match, first: Plate, second: Plate) -> CompositeClause | None:
    """Swap the top cubes of two (different) plates."""
    if first == second:
        return None
    return CompositeClause(Composite.SWAP_TOPS, (first, second))


def swap_selected(m: Match, first: Cubes, second: Cubes) -> CompositeClause:
    """Swap two cubes named by selections."""
    return CompositeClause(Composite.SWAP_CUBES, (), cubes=(first, second))


def cube_at(m: Match, cubes: Cubes, where: Place) -> Cubes | None:
    """ "the blue cube on the blue plate": a selection without a source, and where it is."""
    if cubes.source is not None:
        return None
    return cubes.with_(source=where)


def with_source(m: Match, cubes: Cubes) -> Cubes | None:
    """A selection that says where its cubes are (what follows is not its place)."""
    return cubes if cubes.source is not None else None


def reverse_built(m: Match) -> CompositeClause:
    """ "reverse it": the stack the instruction built before."""
    return CompositeClause(Composite.REVERSE, ())


def reverse_stack(m: Match, plate: Plate) -> CompositeClause:
    """Reverse the stack on this plate."""
    return CompositeClause(Composite.REVERSE, (plate,))


def moved_order(m: Match, order: str) -> Composite:
    """Whether a moved stack keeps its order (``kept``) or ends upside down (``reversed``)."""
    return Composite.MOVE_STACK_REVERSED if order == "reversed" else Composite.MOVE_STACK


def move_stack(m: Match, source: Plate, target: Plate, kind: Composite) -> CompositeClause | None:
    """Move a whole stack from one plate to another (different) one."""
    if target == source:
        return None
    return CompositeClause(kind, (source, target))


# --- the held cube -----------------------------------------------------------------------


def one_cube(m: Match, noun: str) -> bool | None:
    """Accepts a singular cube noun ("the cube you hold", not "the cubes ...")."""
    return None if noun.endswith("s") else True


def first_words(m: Match, clause: HeldClause) -> HeldClause | None:
    """Accepts the clause only as the instruction's first words ("put it down ...")."""
    return clause if m.start == 0 else None


def held_back(m: Match) -> HeldClause:
    """The held cube goes back where it came from."""
    return HeldClause(Place(PlaceKind.ORIGIN))


def held_to(m: Match, where: Place) -> HeldClause:
    """The held cube goes to this place."""
    return HeldClause(where)


def held_here(m: Match) -> HeldClause:
    """The held cube is put down without a place named (the planner chooses)."""
    return HeldClause(None)


# --- describing and tidying --------------------------------------------------------------


def describe(m: Match, where: Place, wrong: str | None, cubes: Cubes) -> DescribeClause:
    """ "the red plane holds the (wrong) cubes ...": names cubes for a later "them"."""
    return DescribeClause(where, cubes, wrong=wrong is not None)


def sort_everything(m: Match) -> SortClause:
    """Sort all cubes onto their plates."""
    return SortClause(Cubes("all cubes"))


# --- sort frame --------------------------------------------------------------------------

Mod = tuple[str, Any, int]
"""What a sort says after its object: (kind, value, where its words start)."""


def sort_cubes(m: Match, cubes: Cubes | None) -> SortClause:
    """Sort these cubes (all cubes when the sort names none)."""
    return SortClause(cubes or Cubes("all cubes"))


def sort_as_stacks(
    m: Match, full: list[str], count: int | None, where: Place | None
) -> SortClause | None:
    """ "build the three color stacks (on their matching plates)": a sort of every cube.
    Any other count, or another place than the matching plates, is not a sort."""
    if not (full or count):
        return None
    if where is not None and where.kind != PlaceKind.MATCHING:
        return None
    return SortClause(Cubes("all cubes"))


def three(m: Match, count: int) -> int | None:
    """ "(build the) three (color stacks)": one stack per colour; another count is not a sort."""
    return count if count == 3 else None


def cubes_at(m: Match, where: Place) -> Cubes | None:
    """ "the storage area", "the center zone" as what to sort: the cubes at that place."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.ZONE):
        return None
    return Cubes(f"the cubes at {where.describe()}", source=where)


def sort_part(m: Match, cubes: Cubes, where: Place) -> tuple[SortClause, int]:
    """ "(, and) the blue cubes onto the blue plane": another sort, the verb shared (and
    where its words start)."""
    return SortClause(cubes, dest=where), m.start


def sort_mod(m: Match, kind: str, value: Any = None) -> Mod | None:
    """One thing a sort says after its object; "in the order" needs two colours or more."""
    if kind == "plate_order" and len(value) < 2:
        return None
    return (kind, value, m.start)


def rounds(m: Match, count: int, colors: tuple[Color, ...]) -> Mod | None:
    """ "in three rounds: first red, second green, third blue": the plates filled in this
    order, one colour per round named."""
    return ("plate_order", colors, m.start) if len(colors) == count else None


def _apply_mods(clause: SortClause, mods: list[Mod]) -> int | None:
    """Applies the modifiers in the order written, up to one that contradicts the cubes
    named before it (a second source, a second exception, an exception of every colour
    named): where its words start, or None when every modifier fits."""
    for kind, value, start in mods:
        cubes = clause.cubes
        if kind == "dest":
            clause.dest = value
        elif kind == "source":
            if cubes.source is not None:
                return start
            clause.cubes = cubes.with_(source=value)
        elif kind == "exception":
            excluded, elsewhere = value
            if cubes.exclude or cubes.source:
                return start
            colors = tuple(c for c in cubes.colors if c not in excluded)
            if cubes.colors and not colors:
                return start  # "sort the red cubes except the red ones": nothing is left
            clause.cubes = cubes.with_(exclude=excluded, colors=colors, source=elsewhere)
        elif kind == "last":
            clause.last = True
        elif kind == "plate_order":
            clause.plate_order = value
        elif kind == "plan":
            clause.plan.extend(value)
    return None


def late_selection(m: Match, cubes: Cubes, mods: list[Mod]) -> tuple[Cubes, list[Mod], int]:
    """ "(sort by colour) all the cubes in the left zone": the object after the modifiers."""
    return cubes, mods, m.start


def sort_colon(m: Match, kind: str, value: Any) -> tuple[str, Any, int]:
    """What follows a sort's colon: the plates in order (``plates``) or its plan (``plan``)."""
    return kind, value, m.start


def _give_back(m: Match, clause: SortClause, start: int) -> SortClause:
    """The sort ends before the words from ``start`` on: they are given back to the parser
    (for the next clause, or a refusal that quotes them)."""
    m.parser.i = start
    return clause


def sort(
    m: Match,
    clause: SortClause,
    mods: list[Mod],
    late: tuple[Cubes, list[Mod], int] | None,
    gaps: list[tuple[SortClause, int]],
    colon: tuple[str, Any, int] | None,
) -> SortClause | list[Clause] | None:
    """The sort with its modifiers; an object written after them only where the verb named
    none ("sort by colour all the cubes ..."); more sorts sharing the verb only after a sort
    that says where its cubes go; then (not after such sorts) ": first the red plate, ..."
    (the plates in order, where no order was given before) or ": <clauses>" (its plan).
    Where the words do not fit, the sort ends before them."""
    stop = _apply_mods(clause, mods)
    if stop is not None:
        return _give_back(m, clause, stop)
    if late is not None:
        cubes, more_mods, start = late
        if clause.cubes.text != "all cubes" or clause.cubes.colors:
            return _give_back(m, clause, start)
        clause.cubes = cubes
        stop = _apply_mods(clause, more_mods)
        if stop is not None:
            return _give_back(m, clause, stop)
    if gaps:
        if clause.dest is None:
            return _give_back(m, clause, gaps[0][1])
        if colon is not None:
            m.parser.i = colon[2]
        return [clause, *(gap for gap, _ in gaps)]
    if colon is not None:
        kind, value, _ = colon
        if kind == "plates":
            if clause.plate_order:
                return None  # an order given twice
            clause.plate_order = value
        else:
            clause.plan = value
    return clause


def process(m: Match, cubes: Cubes, mods: list[Mod]) -> SortClause | None:
    """ "process right-zone cubes (first)": a sort of these cubes (up to a modifier that
    contradicts them)."""
    clause = SortClause(cubes)
    stop = _apply_mods(clause, mods)
    return clause if stop is None else _give_back(m, clause, stop)


def start_with(m: Match, cubes: Cubes, mods: list[Mod]) -> SortClause | None:
    """ "(move the blue cubes to storage,) starting with the one in the centre": the part
    that comes first. After another clause it orders that clause's cubes and moves nothing
    of its own (``SortClause.starting``); as the first clause it is a sort of these cubes."""
    clause = process(m, cubes, mods)
    if clause is not None and m.start > 0 and m.parser.t[m.start - 1].text == ",":
        clause.starting = True
        clause.first = True
    return clause


def first_one(m: Match, cubes: Cubes, mods: list[Mod]) -> SortClause | None:
    """ "(sort the cubes:) the first one should be a green cube": one cube sorted before the
    others, as "starting with a green cube"; only right after the colon of a sort."""
    if cubes.count != 1 or cubes.ref is not None or m.parser.t[m.start - 1].text != ":":
        return None
    return process(m, cubes, mods)


def elaboration(m: Match, first: list[Clause], more: list[list[Clause]]) -> list[Clause]:
    """The clauses of a colon's elaboration, in the order written."""
    return [c for got in (first, *more) for c in got]


# --- plates named in order ---------------------------------------------------------------

_INITIAL = ("initialize", "start", "begin")

Part = tuple[tuple[Color, ...], str | None, bool | None, str | None]


def plate_part(m: Match, colors: tuple[Color, ...], rank: str | None, more: bool | None) -> Part:
    """One part of "the blue plane first, then the green plane": colours, rank word, whether
    another part follows."""
    return colors, rank, more, None


def with_rest(m: Match, part: Part, rest: str | None) -> Part:
    """A part to sort, "with the remaining cubes" or not."""
    return part[0], part[1], part[2], rest


def _rank_fits(word: str, position: int, more: bool) -> bool:
    """Whether a rank word written on the part at ``position`` (0-based) agrees with it."""
    if word == "first":
        return position == 0
    if word == "second":
        return position == 1
    if word == "third":
        return position == 2
    if word == "last":
        return position > 0 and not more
    return position > 0  # "next"


def plate_sort(
    m: Match, verb: str, first: Part, more: list[Part], unfinished: bool | None
) -> list[Clause] | None:
    """Each part a sort of its colours (or, after "initialize", one cube of them onto its
    plate), in the order written. A rank word that contradicts that order is refused; a
    list that goes on with words no part fits is not this clause."""
    parts = [first, *more]
    for position, (colors, rank, follows, _) in enumerate(parts):
        if rank is not None and not _rank_fits(rank, position, bool(follows)):
            raise GrammarError(
                f"'{' and '.join(c.value for c in colors)} {rank}' contradicts the "
                "order the parts are written in"
            )
    if unfinished:
        return None
    out: list[Clause] = []
    for colors, _, _, rest in parts:
        text = " and ".join(c.value for c in colors)
        if verb in _INITIAL:
            cubes = Cubes(f"one {text} cube", count=1, colors=colors)
            out.append(MoveClause(verb, [Transfer(cubes, dest=Place(PlaceKind.MATCHING))]))
        else:
            cubes = Cubes(f"{text} cubes", colors=colors)
            out.append(SortClause(cubes.with_(remaining=True) if rest is not None else cubes))
    return out


# --- parts of a sort ---------------------------------------------------------------------

_BREAKS = frozenset(
    (",", ";", "then", "and", "but", ":", "first", "firstly", "next", "finally", "lastly")
    + ("second", "secondly", "third", "thirdly")
)
_ORDERING = _BREAKS - {",", ";", "and", "but"}


def after_break(p: PhraseParser) -> bool | None:
    """(A phrase) The word before is a separator or an order word: a part of a sort may
    follow (", the blue ones first", "then green")."""
    return True if p.i > 0 and p.t[p.i - 1].text in _BREAKS else None


def part_named(m: Match, cubes: Cubes) -> tuple[Cubes, bool] | None:
    """A part named by a cube selection ("the blue ones"); a part names some of the cubes
    (by colour or place), not cubes named before; "the rest" after an order word ("then
    the rest") is the cubes not named yet."""
    if cubes.ref is not None:
        return None
    rest = cubes.remaining and not cubes.colors and m.parser.t[m.start - 1].text in _ORDERING
    if not (cubes.colors or cubes.exclude or cubes.source or rest):
        return None
    return cubes, False


def part_from(m: Match, cubes: Cubes, where: Place) -> tuple[Cubes, bool] | None:
    """A part named by a selection and where it lies ("the ones from the center")."""
    if cubes.source is not None or where.kind not in (PlaceKind.ZONE, PlaceKind.PLATE):
        return None
    return part_named(m, cubes.with_(source=where))


def part_colors(m: Match, colors: tuple[Color, ...]) -> tuple[Cubes, bool]:
    """A part named by colours only ("green", "red and blue cubes")."""
    return Cubes(" and ".join(c.value for c in colors), colors=colors), False


def part_place(m: Match, where: Place) -> tuple[Cubes, bool] | None:
    """A part named by a plate or zone ("the right-hand zone")."""
    if where.kind not in (PlaceKind.ZONE, PlaceKind.PLATE):
        return None
    return Cubes(where.describe(), source=where), True


def part_mark(m: Match, mark: str) -> tuple[str, str | None, str | None]:
    """ "included" / "too" / "as well" (``included``) or "last" (``last``)."""
    return mark, None, None


def part_order(
    m: Match, first: str | None, next_: str | None
) -> tuple[str, str | None, str | None]:
    """ "first", "next", "second" ... or nothing, before the end of the part."""
    return "order", first, next_


def elliptic(
    m: Match, part: tuple[Cubes, bool], tail: tuple[str, str | None, str | None]
) -> Clause | None:
    """A part of the sort before it: "included" restates it; "last", "first", "next" order
    it; an unmarked part only continues a sequence ("blue first, then green"), and a bare
    place needs its marker ("the right zone first")."""
    cubes, place_only = part
    if not (cubes.colors or cubes.exclude or cubes.source or cubes.remaining):
        return None  # a part names some of the cubes (or "the rest", see part_named)
    mark, first_word, next_word = tail
    if mark == "included":
        return NoteClause(NoteKind.RESTATE)
    part_cubes = cubes.with_(count=None, anaphoric=False, exact=False)
    if mark == "last":
        return SortClause(part_cubes, last=True, elliptic=True)
    before = m.parser.t[m.start - 1].text
    first = first_word is not None or before in ("first", "firstly")
    marked = next_word is not None or first
    if not marked and (place_only or before not in _ORDERING):
        return None
    return SortClause(part_cubes, first=first, elliptic=True)


ACTIONS = by_name(
    plate_of,
    plate_or_zone,
    trailed,
    stage_items,
    buffer,
    take_apart,
    cleared_place,
    clear_putting,
    list_mark,
    everything_else,
    clear_item,
    clear_listed,
    clear_by,
    clear_all,
    unstack_order,
    swap_tops,
    swap_selected,
    cube_at,
    with_source,
    reverse_built,
    reverse_stack,
    moved_order,
    move_stack,
    one_cube,
    first_words,
    held_back,
    held_to,
    held_here,
    describe,
    sort_everything,
    sort_cubes,
    sort_as_stacks,
    cubes_at,
    sort_part,
    sort_mod,
    rounds,
    late_selection,
    sort_colon,
    sort,
    process,
    elaboration,
    plate_part,
    with_rest,
    three,
    plate_sort,
    part_named,
    part_from,
    first_one,
    part_colors,
    part_place,
    part_mark,
    part_order,
    elliptic,
    start_with,
)
"""The actions by the name the grammar uses."""


PHRASES: dict[str, Callable[..., Any]] = {"after_break": after_break}
"""Tests of the words around the parser's position, called as ``$name``."""
