"""Goal statements: what must be true at the end, not how to get there.

A :class:`Goal` is a list of conditions on the final state (and keep constraints on
the whole plan). The goal solver (:mod:`langrobot.planning.compiling.goal_solver`) orders the
moves; the conditions only say what the cell must look like afterwards.

A cube is named in a condition by its colour (``"green"``: any green cube does) or by
its id (``"green-2"``: exactly that cube). Where identity does not matter, say the
colour: either of two green cubes then meets "keeping its order".
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Literal

from langrobot.errors import LangrobotError, choices
from langrobot.planning.program.vocabulary import (
    ProgramError,
    json_field,
    object_keys,
    parse_colors,
    parse_enum,
    parse_plate,
)
from langrobot.world.locations import Color, Location, Plate, Zone, parse_color, parse_location

_CUBE_ID = re.compile(r"^(red|green|blue)-[1-9][0-9]*$")


class Others(StrEnum):
    """What may happen to the places a goal does not name."""

    KEEP = "keep"
    """Nothing is put on a plate the goal does not name; cubes are taken from it only when
    the goal needs a cube under them (they go to a surface zone)."""
    FREE = "free"
    """Any plate may be used on the way (the end state of unnamed places is free)."""


class GoalOrder(StrEnum):
    """An order the user states for a goal step ("one at a time", "top cube first"); the
    solver keeps it, and the plan's notes say what it costs."""

    ANY = "any"
    """"in any order": the solver chooses freely (as when no order is said)."""
    ONE_AT_A_TIME = "one_at_a_time"
    """"one at a time", "one by one": one cube per pick and place. Every plan of this
    single-arm cell moves so; the plan is checked for it."""
    TOP_FIRST = "top_first"
    """"top cube first": the step's first move takes the top cube of the plate its first
    condition names."""


def is_cube_id(item: str) -> bool:
    """True for a cube id (``red-1``), False for a colour name."""
    return bool(_CUBE_ID.match(item))


def item_color(item: str) -> Color:
    """The colour of a cube item (a colour name or a cube id)."""
    return Color(item.split("-")[0])


@dataclass(frozen=True)
class StackGoal:
    """The plate holds exactly this stack, bottom -> top ("red at the bottom, then green")."""

    at: Plate
    """The plate."""
    cubes: tuple[str, ...] = json_field(min_items=1)
    """Bottom -> top: a colour (any cube of it) or a cube id (exactly that cube)."""
    kind: Literal["stack"] = "stack"

    def describe(self) -> str:
        return f"{self.at.value} holds exactly {', '.join(self.cubes)} (bottom to top)"


@dataclass(frozen=True)
class ContentsGoal:
    """The place holds exactly these cubes, in any order (empty: the place is cleared)."""

    at: Plate | Zone
    """A plate or a surface zone."""
    cubes: tuple[str, ...] = ()
    """Colours or cube ids; a colour listed twice means two cubes of it."""
    kind: Literal["contents"] = "contents"

    def describe(self) -> str:
        what = ", ".join(self.cubes) if self.cubes else "nothing"
        return f"{self.at.value} holds exactly {what} (any order)"


@dataclass(frozen=True)
class OnlyColorsGoal:
    """The place holds only cubes of these colours ("the red plane holds only red cubes")."""

    at: Plate | Zone
    """A plate or a surface zone."""
    colors: tuple[Color, ...] = json_field(min_items=1)
    """The colours allowed there."""
    at_least_one: bool = False
    """Also at least one cube (False: it may end empty)."""
    kind: Literal["only"] = "only"

    def describe(self) -> str:
        least = ", at least one" if self.at_least_one else ""
        return f"{self.at.value} holds only {'/'.join(c.value for c in self.colors)} cubes{least}"


@dataclass(frozen=True)
class ColorCountGoal:
    """The place holds exactly ``count`` cubes of a colour (or of any colour)."""

    at: Plate | Zone
    """A plate or a surface zone."""
    count: int = json_field(minimum=0)
    """How many."""
    color: Color | None = None
    """Which colour is counted (omitted: every cube)."""
    kind: Literal["count"] = "count"

    def describe(self) -> str:
        what = f"{self.color.value} " if self.color else ""
        return f"{self.at.value} holds exactly {self.count} {what}cube(s)"


@dataclass(frozen=True)
class SortedGoal:
    """Every selected cube lies on the plate of its own colour (``matching``), or on a plate
    of another colour (``mismatched``: any plate but its own, the storage plate included)."""

    colors: tuple[Color, ...] = json_field(default=(), min_items=1)
    """Select the cubes of these colours (omitted, with no ``cubes``: every cube)."""
    cubes: tuple[str, ...] = json_field(default=(), min_items=1)
    """Select these cube ids."""
    mismatched: bool = False
    """False: its own colour's plate; True: a plate of another colour."""
    kind: Literal["sorted"] = "sorted"

    def describe(self) -> str:
        which = ", ".join([*self.cubes, *(f"every {c.value}" for c in self.colors)]) or "every"
        where = "a plate of another colour" if self.mismatched else "its own colour's plate"
        return f"{which} cube on {where}"


@dataclass(frozen=True)
class KeepGoal:
    """These cubes are never moved, and nothing is taken from or put on these places."""

    cubes: tuple[str, ...] = ()
    """Cube ids that must not move."""
    places: tuple[Plate | Zone, ...] = ()
    """Places that must not change."""
    kind: Literal["keep"] = "keep"

    def describe(self) -> str:
        names = [*self.cubes, *(p.value for p in self.places)]
        return f"keep {', '.join(names) or 'nothing'} unchanged"


GoalCondition = StackGoal | ContentsGoal | OnlyColorsGoal | ColorCountGoal | SortedGoal | KeepGoal
"""One condition of a goal."""

PlaceCondition = StackGoal | ContentsGoal | OnlyColorsGoal | ColorCountGoal
"""A condition on what one place (its ``at``) holds at the end."""

GOAL_KINDS: dict[str, type] = {
    "stack": StackGoal,
    "contents": ContentsGoal,
    "only": OnlyColorsGoal,
    "count": ColorCountGoal,
    "sorted": SortedGoal,
    "keep": KeepGoal,
}


@dataclass(frozen=True)
class Goal:
    """An end state: every condition holds after the plan; keep conditions hold throughout."""

    conditions: tuple[GoalCondition, ...] = json_field(min_items=1)
    """The conditions, all of which must hold."""
    others: Others = Others.KEEP
    """What may happen to the places the conditions do not name."""
    order: GoalOrder | None = None
    """An order the user states (omitted: none was said; the solver chooses)."""

    def describe(self) -> str:
        said = {
            None: "",
            GoalOrder.ANY: " (in any order)",
            GoalOrder.ONE_AT_A_TIME: " (one at a time)",
            GoalOrder.TOP_FIRST: " (top cube first)",
        }
        return "; ".join(c.describe() for c in self.conditions) + said[self.order]

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "conditions": [condition_to_dict(c) for c in self.conditions],
            "others": self.others.value,
        }
        if self.order is not None:
            out["order"] = self.order.value
        return out

    @classmethod
    def from_dict(cls, data: Any, what: str = "goal") -> Goal:
        data = object_keys(data, {"conditions", "others", "order"}, what)
        raw = data.get("conditions")
        if not isinstance(raw, list) or not raw:
            raise ProgramError(f"{what}.conditions must be a non-empty list of conditions")
        conds = tuple(condition_from_dict(c, f"{what}.conditions[{i}]") for i, c in enumerate(raw))
        others = parse_enum(Others, data.get("others", "keep"), f"{what}.others")
        order = data.get("order")
        if order is not None:
            order = parse_enum(GoalOrder, order, f"{what}.order")
        return cls(conds, others, order)


# --- JSON -------------------------------------------------------------------------------


def _items(value: Any, what: str, *, ids_only: bool = False) -> tuple[str, ...]:
    if value is None:
        return ()
    if not isinstance(value, list):
        raise ProgramError(f"{what} must be a list of colours or cube ids")
    out = []
    for item in value:
        key = " ".join(str(item).strip().lower().split())
        if is_cube_id(key):
            out.append(key)
            continue
        if not ids_only:
            try:
                out.append(parse_color(key).value)
                continue
            except LangrobotError:
                pass
        allowed = "a cube id such as red-1" if ids_only else "a colour or a cube id such as red-1"
        raise ProgramError(f"{what}: {item!r} is not {allowed}")
    return tuple(out)


def _place(value: Any, what: str) -> Plate | Zone:
    try:
        loc: Location = parse_location(value)
    except LangrobotError:
        raise ProgramError(
            f"{what}: unknown place {value!r}; allowed: "
            f"{choices([p.value for p in Plate] + [z.value for z in Zone])}"
        ) from None
    return loc


def condition_from_dict(data: Any, what: str) -> GoalCondition:
    """Read one condition's JSON form (``kind`` says which); errors say what is allowed."""
    if not isinstance(data, dict) or data.get("kind") not in GOAL_KINDS:
        got = data.get("kind") if isinstance(data, dict) else data
        raise ProgramError(f"{what}.kind: unknown {got!r}; allowed: {choices(GOAL_KINDS)}")
    kind = data["kind"]
    if kind == "stack":
        data = object_keys(data, {"kind", "at", "cubes"}, what)
        cubes = _items(data.get("cubes"), f"{what}.cubes")
        if not cubes:
            raise ProgramError(f"{what}.cubes must name at least one cube (bottom first)")
        return StackGoal(parse_plate(data.get("at"), f"{what}.at"), cubes)
    if kind == "contents":
        data = object_keys(data, {"kind", "at", "cubes"}, what)
        return ContentsGoal(_place(data.get("at"), f"{what}.at"), _items(data.get("cubes"), what))
    if kind == "only":
        data = object_keys(data, {"kind", "at", "colors", "at_least_one"}, what)
        colors = parse_colors(data.get("colors"), f"{what}.colors")
        if not colors:
            raise ProgramError(f"{what}.colors must list at least one colour")
        return OnlyColorsGoal(
            _place(data.get("at"), f"{what}.at"), colors, bool(data.get("at_least_one", False))
        )
    if kind == "count":
        data = object_keys(data, {"kind", "at", "count", "color"}, what)
        count = data.get("count")
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            raise ProgramError(f"{what}.count must be a non-negative integer, got {count!r}")
        color = parse_colors(data["color"], f"{what}.color")[0] if data.get("color") else None
        return ColorCountGoal(_place(data.get("at"), f"{what}.at"), count, color)
    if kind == "sorted":
        data = object_keys(data, {"kind", "colors", "cubes", "mismatched"}, what)
        return SortedGoal(
            parse_colors(data.get("colors"), f"{what}.colors"),
            _items(data.get("cubes"), f"{what}.cubes", ids_only=True),
            bool(data.get("mismatched", False)),
        )
    data = object_keys(data, {"kind", "cubes", "places"}, what)
    places = data.get("places") or []
    if not isinstance(places, list):
        raise ProgramError(f"{what}.places must be a list of places")
    return KeepGoal(
        _items(data.get("cubes"), f"{what}.cubes", ids_only=True),
        tuple(_place(p, f"{what}.places") for p in places),
    )


def condition_to_dict(c: GoalCondition) -> dict[str, Any]:
    """The canonical JSON form of a condition."""
    out: dict[str, Any] = {"kind": c.kind}
    if isinstance(c, StackGoal | ContentsGoal):
        out.update(at=c.at.value, cubes=list(c.cubes))
    elif isinstance(c, OnlyColorsGoal):
        out.update(at=c.at.value, colors=[x.value for x in c.colors])
        if c.at_least_one:
            out["at_least_one"] = True
    elif isinstance(c, ColorCountGoal):
        out.update(at=c.at.value, count=c.count)
        if c.color is not None:
            out["color"] = c.color.value
    elif isinstance(c, SortedGoal):
        if c.colors:
            out["colors"] = [x.value for x in c.colors]
        if c.cubes:
            out["cubes"] = list(c.cubes)
        if c.mismatched:
            out["mismatched"] = True
    else:
        if c.cubes:
            out["cubes"] = list(c.cubes)
        if c.places:
            out["places"] = [p.value for p in c.places]
    return out
