"""The actions of ``planning/english/goals.grammar``: captured values -> goal clauses.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from dataclasses import replace

from langrobot.planning.english.cube_actions import _plural
from langrobot.planning.english.frames import GoalClause, GoalKind, Place, PlaceKind
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.program.goals import GoalOrder
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone

__all__ = ["ACTIONS"]


def goal_place(m: Match, where: Place) -> tuple[Plate | Zone, ...] | None:
    """The plates or zones a place phrase names (one, or several: "the left and right
    zones"); None for any other place ("the surface", "matching plates")."""
    if where.kind == PlaceKind.PLATE and where.plate is not None:
        return (where.plate,)
    if where.kind == PlaceKind.ZONE:
        zones = where.zones or ((where.zone,) if where.zone is not None else ())
        return zones or None
    if where.kind == PlaceKind.STACKS and where.plates:
        return where.plates
    return None


def swap_goal(
    m: Match, first: tuple[Plate | Zone, ...], second: tuple[Plate | Zone, ...] | str
) -> GoalClause | None:
    """Two places swap what they hold: written as two places, or as one phrase naming two
    ("the red and blue stacks"; ``second`` is then the word ``none``)."""
    places = (*first, *(second if isinstance(second, tuple) else ()))
    if len(places) != 2 or places[0] == places[1]:
        return None
    return GoalClause(GoalKind.SWAP, places)


def only_goal(m: Match, where: tuple[Plate | Zone, ...], colors: tuple[Color, ...]) -> GoalClause:
    """Each place named holds cubes of these colours only."""
    return GoalClause(GoalKind.ONLY, where, tuple(dict.fromkeys(colors)))


def with_order(m: Match, clause: GoalClause, order: str | None) -> GoalClause:
    """The goal clause with the order the user states for it (None: none)."""
    return replace(clause, order=GoalOrder(order) if order else None)


def clear_goal(m: Match, where: tuple[Plate | Zone, ...], order: str) -> GoalClause:
    """The places end empty, with the order the user states."""
    return GoalClause(GoalKind.CLEAR, where, order=GoalOrder(order))


def restore_goal(m: Match) -> GoalClause:
    """The layout of the start of the cell's history comes back."""
    return GoalClause(GoalKind.RESTORE)


# --- end states stated ------------------------------------------------------------------


def all_plates(m: Match, color: str | None) -> tuple[Plate, ...]:
    """ "all plates": the four plates; "all the colour plates": the three of a colour."""
    return COLOR_PLATES if color else tuple(Plate)


def empty_state(m: Match) -> GoalClause:
    """ "... should be empty": the places end with nothing on them."""
    return GoalClause(GoalKind.CLEAR)


def only_state(m: Match, colors: tuple[Color, ...]) -> GoalClause:
    """ "... should hold only red cubes"."""
    return GoalClause(GoalKind.ONLY, colors=tuple(dict.fromkeys(colors)))


def stack_state(m: Match, colors: tuple[Color, ...]) -> GoalClause:
    """ "... should hold red, green and blue from the bottom up": exactly this stack."""
    return GoalClause(GoalKind.STACK, colors=colors)


def stated(m: Match, where: tuple[Plate | Zone, ...], state: GoalClause) -> GoalClause:
    """The end state stated, of the places named."""
    return replace(state, places=where, stated=True)


def emptied(m: Match, where: tuple[Plate | Zone, ...]) -> GoalClause:
    """ "nothing should be left on P": P ends empty."""
    return GoalClause(GoalKind.CLEAR, where, stated=True)


def _after_so_that(m: Match) -> bool:
    """Whether the words follow "so that": then they say what the clause before does (a
    note of notes.grammar), not a goal of their own."""
    before = [t.text for t in m.parser.t[max(m.start - 2, 0) : m.start]]
    return before == ["so", "that"]


def own_colour_only(m: Match) -> GoalClause | None:
    """ "each plate should hold only cubes of its own colour", read as: no colour plate holds
    a cube of another colour (cubes elsewhere stay)."""
    if _after_so_that(m):
        return None
    return GoalClause(GoalKind.ONLY_OWN, COLOR_PLATES, stated=True)


def own_colour_sorted(m: Match) -> GoalClause | None:
    """The same words, read as: every cube ends on the plate of its colour."""
    if _after_so_that(m):
        return None
    return GoalClause(GoalKind.SORTED, stated=True)


def goal_cubes(m: Match, colors: tuple[Color, ...], noun: str) -> tuple[tuple[Color, ...], bool]:
    """ "the red cube" / "the red and blue cubes": the colours, and whether the noun is
    plural (every cube of them) or singular (the one cube of its colour)."""
    return tuple(dict.fromkeys(colors)), _plural(noun)


def cubes_placed(
    m: Match, cubes: tuple[tuple[Color, ...], bool], where: tuple[Plate | Zone, ...]
) -> GoalClause | None:
    """ "the red cube should be on the blue plate": every cube of these colours ends there
    (one place only)."""
    colors, plural = cubes
    if len(where) != 1 or (not plural and len(colors) != 1):
        return None
    return GoalClause(GoalKind.PLACED, where, colors, every=plural, stated=True)


ACTIONS = by_name(
    own_colour_only,
    own_colour_sorted,
    goal_cubes,
    cubes_placed,
    goal_place,
    swap_goal,
    only_goal,
    restore_goal,
    with_order,
    clear_goal,
    all_plates,
    empty_state,
    only_state,
    stack_state,
    stated,
    emptied,
)
"""The actions by the name the grammar uses."""
