"""The actions of ``planning/english/notes.grammar``: captured values -> frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from typing import Any

from langrobot.planning.english.frames import (
    Cubes,
    MoveClause,
    MoveSel,
    NoteClause,
    NoteKind,
    OrderClause,
    OrderWord,
    PatternClause,
    PatternKind,
    PickWord,
    Place,
    PlaceKind,
    Transfer,
)
from langrobot.planning.english.phrases import GrammarError
from langrobot.planning.peg.engine import Match, by_name
from langrobot.world.locations import COLOR_PLATES, Color

__all__ = ["ACTIONS"]


def listed(m: Match, first: Any, more: list[Any]) -> list[Any]:
    """A list written as its first item and the items after separators."""
    return [first, *more]


# --- notes -------------------------------------------------------------------------------


def note(m: Match, kind: str) -> NoteClause:
    """A note of this kind (``stop``, ``restate``, ``one_per_color``, ``surface_only``)."""
    return NoteClause(NoteKind(kind))


def limited(m: Match, word: str | None) -> bool:
    """Whether "else" / "other" limits a prohibition to what is not moved anyway."""
    return word is not None


def do_not_move(
    m: Match, verb: str, limited_object: bool, from_stack: bool | None, afterwards: str | None
) -> NoteClause:
    """ "do not move anything else / any other cube / from the built stack / afterwards"
    ends the plan (STOP); "do not move any cube" forbids every move (NOTHING), which a
    clause that moves cubes contradicts."""
    if limited_object or from_stack or afterwards or verb == "unstack":
        return NoteClause(NoteKind.STOP)
    return NoteClause(NoteKind.NOTHING, text=m.text)


def keep_place(m: Match, where: Place) -> NoteClause | None:
    """ "(leave) the storage stack (alone)": a plate or zone whose cubes must not move."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.ZONE):
        return None
    return NoteClause(NoteKind.KEEP, place=where)


def keep_cubes(m: Match, cubes: Cubes) -> NoteClause | None:
    """ "(leave) the blue cubes (alone)": cubes named by colour must not move; "(leave) the
    cubes in the left zone (where they are)": every cube of a zone or plate, which keeps
    that place as it is."""
    if cubes.ref is not None:
        return None
    if not (cubes.colors or cubes.exclude):
        where = cubes.source
        every = cubes.count is None and not cubes.anaphoric and not cubes.top
        if every and where is not None and where.kind in (PlaceKind.PLATE, PlaceKind.ZONE):
            return NoteClause(NoteKind.KEEP, place=where)
        return None
    return NoteClause(NoteKind.KEEP, cubes=cubes)


def matching(m: Match, where: Place) -> bool | None:
    """Accepts only "its matching plate" and the like (a sorting destination)."""
    return True if where.kind == PlaceKind.MATCHING else None


def goal_per_plate(m: Match, count: int) -> NoteClause:
    """ "... with two cubes on each color plane": a goal the plan must reach."""
    return NoteClause(NoteKind.GOAL_PER_PLATE, count=count)


# --- "ensure the first placements are ..." --------------------------------------------------


def colour_placed(m: Match, color: Color, places: Transfer) -> Transfer | None:
    """ "red to the red plane": one cube of that colour and where it goes."""
    if places.dest is None:
        return None
    cubes = Cubes(color.value, count=1, colors=(color,))
    return Transfer(
        cubes, source=places.source, dest=places.dest, rank=places.rank, over=places.over
    )


def ensure(m: Match, count: int | None, items: list[Transfer]) -> MoveClause:
    """The first ``count`` placements, in the order listed; the count must match the list."""
    n = count or 1
    if len(items) != n:
        raise GrammarError(
            f"'the first {n} placements' lists {len(items)} placement(s)", m.parser.peek()
        )
    return MoveClause("place", items, order=OrderWord.IN_THAT_ORDER)


# --- orders ------------------------------------------------------------------------------


def move_sel(m: Match, cubes: Cubes) -> MoveSel:
    """The moves of these cubes (by colour and source)."""
    colors = cubes.colors
    if cubes.exclude:
        colors = tuple(c for c in Color if c not in cubes.exclude)
    return MoveSel(colors=colors, source=cubes.source)


def before_cubes(
    m: Match, earlier: MoveSel, later: MoveSel | None, rest: bool | None, per_color: bool | None
) -> list[OrderClause]:
    """ "use center zone cubes before right zone cubes", "... before anything else"."""
    if later is None:
        if not rest:  # pragma: no cover - the grammar captures one of the two
            raise AssertionError("before_cubes without a later selection")
        others = tuple(c for c in Color if c not in earlier.colors)
        later = MoveSel(colors=others) if earlier.colors else MoveSel()
    return [OrderClause(earlier, later, per_color=bool(per_color))]


def before_all(m: Match, earlier: MoveSel, laters: list[MoveSel]) -> list[OrderClause]:
    """ "prioritize the blue stack before the green stack and the red stack"."""
    return [OrderClause(earlier, later) for later in laters]


def before_one(m: Match, earlier: MoveSel, later: MoveSel) -> list[OrderClause]:
    """ "finish all green placements before any blue placement"."""
    return [OrderClause(earlier, later)]


def at_least_before(m: Match, count: int, where: Place, later: MoveSel) -> list[OrderClause]:
    """ "take at least one cube from the right zone before finishing ...": the n-th cube
    taken from there comes before that placement."""
    if count == 1:
        first = MoveSel(source=where, pick=PickWord.FIRST)
    else:
        first = MoveSel(source=where, pick=PickWord.NTH, n=count)
    return [OrderClause(first, later)]


def ordinal(m: Match, n: int) -> tuple[PickWord, int | None]:
    """ "the first / second ... placement"."""
    return (PickWord.FIRST, None) if n == 1 else (PickWord.NTH, n)


def last(m: Match) -> tuple[PickWord, int | None]:
    """ "the final / last placement"."""
    return (PickWord.LAST, None)


def each_plate(m: Match) -> Place:
    """ "on each color plane"."""
    return Place(PlaceKind.EACH, plates=COLOR_PLATES)


def placement(
    m: Match,
    rank: tuple[PickWord, int | None] | None,
    colors: tuple[Color, ...] | None,
    dest: Place | None,
) -> MoveSel:
    """ "all green placements", "the second red placement", "the final placement on ..."."""
    pick, n = rank or (PickWord.ALL, None)
    return MoveSel(colors=colors or (), dest=dest, pick=pick, n=n)


def placement_on(m: Match, where: Place) -> MoveSel | None:
    """ "the blue stack": every placement onto that plate (or those plates)."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS):
        return None
    return MoveSel(dest=where)


# --- patterns ----------------------------------------------------------------------------


def alternate(m: Match) -> PatternClause:
    """Alternate the destination plates where possible."""
    return PatternClause(PatternKind.ALTERNATE)


def consecutive(
    m: Match, sel: MoveSel, middle: bool | None, not_at: str | None
) -> PatternClause | None:
    """These moves one after another; "in the middle (of the sequence)" places them
    there, which "not at the end / start" restates. Without "in the middle", "not at
    the end" asks for something the plan language cannot say: no match (a refusal
    unless another rule accounts for the words)."""
    if not_at is not None and not middle:
        return None
    return PatternClause(PatternKind.MIDDLE if middle else PatternKind.CONSECUTIVE, sel)


ACTIONS = by_name(
    listed,
    note,
    limited,
    do_not_move,
    keep_place,
    keep_cubes,
    matching,
    goal_per_plate,
    colour_placed,
    ensure,
    move_sel,
    before_cubes,
    before_all,
    before_one,
    at_least_before,
    ordinal,
    last,
    each_plate,
    placement,
    placement_on,
    alternate,
    consecutive,
)
"""The actions by the name the grammar uses."""
