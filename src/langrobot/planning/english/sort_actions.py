"""The actions of ``planning/english/frames.grammar`` for the sort frame: captured values ->
sort clauses and their modifiers, plates named in order, and the elliptic parts of a sort
(", blue first", "then the green plate").

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

from langrobot.planning.english.frames import (
    Clause,
    Cubes,
    ExceptedAt,
    MoveClause,
    NoteClause,
    NoteKind,
    Place,
    PlaceKind,
    SortClause,
    Transfer,
)
from langrobot.planning.english.phrases import GrammarError, PhraseParser
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import ORDERING_WORDS, PART_SEPARATORS, VERB_CLASSES
from langrobot.world.locations import Color

__all__ = ["ACTIONS", "PHRASES"]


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


def sort_part(m: Match, cubes: Cubes, where: Place) -> SortClause:
    """ "(, and) the blue cubes onto the blue plane": another sort, the verb shared."""
    return SortClause(cubes, dest=where)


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
            if cubes.exclude or cubes.source:
                return start
            if isinstance(value, ExceptedAt):
                # "except the green cube in the right zone": said on the scene by the
                # builder (building/exceptions.py)
                clause.cubes = cubes.with_(exclude=value.colors, exclude_at=value)
                continue
            excluded, elsewhere = value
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


def sort_colon(m: Match, kind: str, value: Any) -> tuple[str, Any]:
    """What follows a sort's colon: the plates in order (``plates``) or its plan (``plan``)."""
    return kind, value


def sort_mods(m: Match, head: SortClause, mods: list[Mod]) -> SortClause | None:
    """A copy of the sort with its modifiers; None where one contradicts the cubes named
    before it (the yielding repetition then gives it back: the sort ends before it).
    ``head`` is left as it is, for those tries."""
    clause = replace(head, plan=list(head.plan))
    return clause if _apply_mods(clause, mods) is None else None


def sort_late(
    m: Match, head: SortClause, mods: list[Mod], cubes: Cubes, late: list[Mod]
) -> SortClause | None:
    """ "sort by colour all the cubes in the left zone": the object written after the
    modifiers (only where the verb named none) with its own modifiers."""
    clause = sort_mods(m, head, mods)
    if clause is None or clause.cubes.text != "all cubes" or clause.cubes.colors:
        return None
    clause.cubes = cubes
    return clause if _apply_mods(clause, late) is None else None


def sort(m: Match, body: SortClause, colon: tuple[str, Any] | None) -> SortClause | None:
    """The sort, then ": first the red plate, ..." (the plates in order, where no order was
    given before) or ": <clauses>" (its plan)."""
    clause = replace(body, plan=list(body.plan))
    if colon is not None:
        kind, value = colon
        if kind == "plates":
            if clause.plate_order:
                return None  # an order given twice
            clause.plate_order = value
        else:
            clause.plan = value
    return clause


def sort_parts(m: Match, body: SortClause, gaps: list[SortClause]) -> list[Clause] | None:
    """The sort, then more sorts sharing its verb (", and the blue cubes onto the blue
    plane"), only after a sort that says where its cubes go."""
    if body.dest is None:
        return None
    return [replace(body, plan=list(body.plan)), *(replace(gap) for gap in gaps)]


def process(m: Match, cubes: Cubes, mods: list[Mod]) -> SortClause | None:
    """ "process right-zone cubes (first)": a sort of these cubes (up to a modifier that
    contradicts them)."""
    clause = SortClause(cubes)
    return clause if _apply_mods(clause, mods) is None else None


def start_with(m: Match, cubes: Cubes, mods: list[Mod]) -> SortClause | None:
    """ "(move the blue cubes to storage,) starting with the one in the centre": the part
    that comes first. After another clause it orders that clause's cubes and moves nothing
    of its own (``SortClause.starting``); as the first clause it is a sort of these cubes."""
    clause = process(m, cubes, mods)
    if clause is not None and m.start > 0 and m.parser.t[m.start - 1].text == ",":
        clause.starting = True
        clause.first = True
    return clause


def start_with_colors(m: Match, colors: tuple[Color, ...], mods: list[Mod]) -> SortClause | None:
    """ "(sort the cubes,) starting with blue": the cubes of these colours come first."""
    return start_with(m, part_colors(m, colors)[0], mods)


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
        if verb in VERB_CLASSES["initializing"]:
            cubes = Cubes(f"one {text} cube", count=1, colors=colors)
            out.append(MoveClause(verb, [Transfer(cubes, dest=Place(PlaceKind.MATCHING))]))
        else:
            cubes = Cubes(f"{text} cubes", colors=colors)
            out.append(SortClause(cubes.with_(remaining=True) if rest is not None else cubes))
    return out


# --- parts of a sort ---------------------------------------------------------------------

_ORDERING = ORDERING_WORDS
_BREAKS = PART_SEPARATORS | ORDERING_WORDS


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


def at_stack_end(m: Match, colors: tuple[Color, ...], end: str) -> SortClause:
    """ "the green ones at the bottom" / "the reds on top" after a move onto one plate: those
    cubes are placed first (the bottom) or last (the top)."""
    cubes = Cubes(m.text, colors=colors)
    return SortClause(
        cubes, first=end == "bottom", last=end == "top", elliptic=True, stack_end=True
    )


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
    if mark == "order" and first_word is not None and cubes.anaphoric and cubes.count == 1:
        # ", the one from the centre first": one cube of the clause before comes first, as
        # ", starting with the one from the centre"
        return SortClause(cubes, first=True, starting=True)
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
    sort_cubes,
    sort_as_stacks,
    cubes_at,
    sort_part,
    sort_mod,
    rounds,
    sort_mods,
    sort_late,
    sort_parts,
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
    start_with_colors,
    at_stack_end,
)
"""The sort-frame actions by the name the grammar uses."""


PHRASES: dict[str, Callable[..., Any]] = {"after_break": after_break}
"""Tests of the words around the parser's position, called as ``$name``."""
