"""The actions of ``planning/english/frames.grammar``: captured values -> clause frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.frames import (
    Composite,
    CompositeClause,
    Cubes,
    DescribeClause,
    HeldClause,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    SortClause,
    Transfer,
)
from langrobot.planning.grammar_file import Match
from langrobot.world.locations import Plate

__all__ = ["ACTIONS"]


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


ACTIONS: dict[str, Callable[..., Any]] = {
    fn.__name__: fn
    for fn in (
        plate_of,
        plate_or_zone,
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
}
"""The actions by the name the grammar uses."""
