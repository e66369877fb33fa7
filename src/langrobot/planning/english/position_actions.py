"""The actions of ``planning/english/build.grammar`` for stacks told by position ("blue at
the bottom, red in the middle and green on top") and one stack named by its parts ("stack
green on red on the blue plate"): captured values -> build frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from dataclasses import dataclass

from langrobot.planning.english.frames import (
    BuildClause,
    Place,
    StackSpec,
)
from langrobot.planning.peg.engine import Match, by_name
from langrobot.world.locations import Color

__all__ = ["ACTIONS"]


@dataclass(frozen=True)
class Position:
    """One item of a position list: "then blue at the bottom"."""

    then: bool
    colors: tuple[Color, ...]
    """One colour, or as many of it as a count says ("two reds")."""
    end: str | None
    """bottom, middle, top, above (on the bottom), or None (a bare "then X")."""


# --- position lists ------------------------------------------------------------------------


def position_item(
    m: Match,
    then: str | None,
    count: int | None,
    plural: bool | None,
    color: Color,
    end: str | None,
) -> Position | None:
    """One item: its colour (a count of more than one needs a plural colour noun, "two
    reds"), where it goes, and whether "then" led it."""
    if count not in (None, 1) and not plural:
        return None
    return Position(then is not None, (color,) * (count or 1), end)


def stack_end(m: Match, word: str) -> str:
    """ "at the bottom" / "in the middle" / "on top"."""
    return word


def position_at(m: Match, item: Position, end: str) -> Position | None:
    """The item when it names this end (or the middle)."""
    return item if item.end == end else None


def position_then(m: Match, item: Position) -> Position | None:
    """ "then green" with no end named: it goes on what is there."""
    return item if item.end is None and item.then else None


def position_chain(m: Match, item: Position, rest: list[Position] | None) -> list[Position]:
    """An item and the items after it."""
    return [item, *(rest or [])]


def stack_positions(
    m: Match, items: list[Position], then_after: bool | None, sep_after: bool | None
) -> tuple[Color, ...] | None:
    """The stack bottom -> top; it needs both ends ("above it" is the top). Without a top,
    the last colour of a list that ends with "then" ("..., then green", or ", then"
    before a word that is no item) is the top."""
    if then_after:
        then = True
    elif sep_after:
        then = False
    else:
        then = items[-1].then
    bottom = next((i.colors for i in items if i.end == "bottom"), ())
    top = next((i.colors for i in items if i.end in ("top", "above")), ())
    middle = [c for i in items if i.end in ("middle", None) for c in i.colors]
    if not top and then and middle:
        top = (middle.pop(),)
    if not bottom or not top:
        return None
    return (*bottom, *middle, *top)


# --- one stack named by its parts ----------------------------------------------------------


def one_cube_part(m: Match, color: Color) -> tuple[Color, bool]:
    """ "green", "a green cube": one cube."""
    return (color, False)


def every_cube_part(m: Match, color: Color) -> tuple[Color, bool]:
    """ "the greens", "all the green cubes": every cube of that colour."""
    return (color, True)


def stack_top(m: Match, part: tuple[Color, bool]) -> tuple[str, tuple[Color, bool]]:
    """ "with a blue cube on top"."""
    return ("top", part)


def stack_bottom(m: Match, part: tuple[Color, bool]) -> tuple[str, tuple[Color, bool]]:
    """ "with a green at the bottom"."""
    return ("bottom", part)


def on_top(
    m: Match,
    where: Place,
    first: tuple[Color, bool],
    more: list[tuple[Color, bool]],
    end: tuple[str, tuple[Color, bool]] | None,
) -> BuildClause | None:
    """One stack from its parts, top first (at least two); a colour written as every cube
    of it may not be named twice ("the reds on top of a red": how many is not said)."""
    parts = [first, *more]
    if end is not None:
        if end[0] == "top":
            parts.insert(0, end[1])
        else:
            parts.append(end[1])
    if len(parts) < 2:
        return None
    every = [c for c, all_of in parts if all_of]
    if any(sum(1 for c, _ in parts if c == col) > 1 for col in every):
        return None
    order = tuple(c for c, _ in reversed(parts))
    return BuildClause([StackSpec(where, order, plural=tuple(every))])


ACTIONS = by_name(
    position_item,
    stack_end,
    position_at,
    position_then,
    position_chain,
    stack_positions,
    one_cube_part,
    every_cube_part,
    stack_top,
    stack_bottom,
    on_top,
)
"""The position-list actions by the name the grammar uses."""
