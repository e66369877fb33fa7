"""The actions of ``planning/english/frames.grammar``: captured values -> clause frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from langrobot.planning.english.clause_actions import TrailPart, take_trail
from langrobot.planning.english.frames import (
    Clause,
    Composite,
    CompositeClause,
    Cubes,
    DescribeClause,
    HeldClause,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    RefKind,
    SortClause,
    Transfer,
)
from langrobot.planning.english.phrases import PhraseParser
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import LIST_MARKS
from langrobot.world.locations import Plate

__all__ = ["ACTIONS", "Trailing"]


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
    """A move clause whose trail the move frame reads next (``move_trail_part*~`` of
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


def trailed(m: Match, got: Trailing, trail: list[TrailPart]) -> MoveClause | None:
    """The clause with the parts of the move frame's trail, then finished (None if a
    part does not fit it)."""
    clause = take_trail(got.clause, trail)
    return None if clause is None else replace(got, clause=clause).finish()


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
    return LIST_MARKS[word] if word is not None else ""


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
    """Every cube of the place, to where the words after it say (when nothing says where,
    they are picked up, and a clause after it may say where they go; when none does, the
    place is cleared as a goal: ``GoalRules.cleared``). Not after "unstack", nor where the
    place's cubes are listed (": ...", ", putting its cubes ..."): a list that does not
    fit refuses the clause."""
    if verb == "unstack" or (listed and _lists_items(verb, where)):
        return None
    item = _sourced(Cubes(f"all cubes of {where.describe()}"), where, places)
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
)
"""The actions by the name the grammar uses."""
