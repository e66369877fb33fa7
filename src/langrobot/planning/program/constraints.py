"""Ordering constraints over a program's transfers, goals on its final state, and their JSON form."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from langrobot.errors import LangrobotError, choices
from langrobot.planning.program.selections import MoveSet
from langrobot.planning.program.vocabulary import (
    Pick,
    Position,
    ProgramError,
    json_field,
    object_keys,
    parse_colors,
    parse_enum,
    parse_label,
)
from langrobot.world.locations import Color, Plate, Zone, parse_location


@dataclass(frozen=True)
class OrderConstraint:
    """Each group's transfers all come before any transfer of the next group.

    "finish all green before any blue and all blue before the second red":
    groups ``[{colors: [green]}, {colors: [blue]}, {colors: [red], pick: nth, n: 2}]``.
    Strict: a transfer selected by two consecutive groups breaks the constraint
    ("a right-zone cube before the last placement on each plate" needs two transfers).
    An empty group (nothing matches) makes the constraint trivially true for it.
    """

    groups: tuple[MoveSet, ...] = json_field(min_items=2)
    """At least two groups, earliest first."""
    kind: Literal["order"] = "order"


@dataclass(frozen=True)
class StartsWithConstraint:
    """The sequence's first transfers match these patterns, one transfer each.

    "the first two placements are red -> red plane and green -> green plane"
    (``ordered``), or "first one cube of each colour" (not ordered).
    """

    moves: tuple[MoveSet, ...] = json_field(min_items=1)
    """One pattern per leading transfer (their ``pick`` is ignored)."""
    ordered: bool = True
    """True: transfer i matches pattern i; False: the leading transfers match the patterns in some order."""
    within: str | None = None
    """Count from the first transfer of the step with this id (default: the whole program)."""
    kind: Literal["starts_with"] = "starts_with"


@dataclass(frozen=True)
class ContiguousConstraint:
    """The matching transfers come one right after the other ("consecutively")."""

    moves: MoveSet
    """Which transfers form the block (``pick`` must be ``all``)."""
    position: Position = Position.ANY
    """Where the block sits in the sequence ("in the middle, not at the end")."""
    within: str | None = None
    """Positions count within the step with this id (default: the whole program)."""
    kind: Literal["contiguous"] = "contiguous"


@dataclass(frozen=True)
class AlternateConstraint:
    """No two consecutive transfers go to the same place ("alternate destination planes")."""

    moves: MoveSet = field(default_factory=MoveSet)
    """Which transfers take part (default: all)."""
    strict: bool = False
    """True: refuse when impossible; False: "as much as possible" (fewest repeats)."""
    within: str | None = None
    """Only within the step with this id (default: the whole program)."""
    kind: Literal["alternate"] = "alternate"


Constraint = OrderConstraint | StartsWithConstraint | ContiguousConstraint | AlternateConstraint
"""An ordering constraint over the program's transfers (JSON: an object with ``kind``)."""

CONSTRAINT_KINDS: tuple[str, ...] = ("order", "starts_with", "contiguous", "alternate")


def constraint_to_dict(c: Constraint) -> dict[str, Any]:
    out: dict[str, Any] = {"kind": c.kind}
    if isinstance(c, OrderConstraint):
        out["groups"] = [g.to_dict() for g in c.groups]
    elif isinstance(c, StartsWithConstraint):
        out["moves"] = [m.to_dict() for m in c.moves]
        out["ordered"] = c.ordered
    elif isinstance(c, ContiguousConstraint):
        out["moves"] = c.moves.to_dict()
        if c.position != Position.ANY:
            out["position"] = c.position.value
    elif isinstance(c, AlternateConstraint):
        if c.moves != MoveSet():
            out["moves"] = c.moves.to_dict()
        out["strict"] = c.strict
    if not isinstance(c, OrderConstraint) and c.within is not None:
        out["within"] = c.within
    return out


def constraint_from_dict(data: Any, what: str = "constraint") -> Constraint:
    if not isinstance(data, dict):
        raise ProgramError(f"{what} must be a JSON object with a 'kind'")
    kind = data.get("kind")
    if kind not in CONSTRAINT_KINDS:
        raise ProgramError(f"{what}: unknown kind {kind!r}; allowed: {choices(CONSTRAINT_KINDS)}")
    if kind == "order":
        object_keys(data, {"kind", "groups"}, what)
        groups = data.get("groups")
        if not isinstance(groups, list) or len(groups) < 2:
            raise ProgramError(
                f"{what}: an order constraint needs 'groups', a list of at least two move sets"
            )
        return OrderConstraint(
            tuple(MoveSet.from_dict(g, f"{what}.groups[{i}]") for i, g in enumerate(groups))
        )
    within = parse_label(data.get("within"), f"{what}.within")
    if kind == "starts_with":
        object_keys(data, {"kind", "moves", "ordered", "within"}, what)
        moves = data.get("moves")
        if not isinstance(moves, list) or not moves:
            raise ProgramError(
                f"{what}: starts_with needs 'moves', a non-empty list of move patterns"
            )
        return StartsWithConstraint(
            tuple(MoveSet.from_dict(m, f"{what}.moves[{i}]") for i, m in enumerate(moves)),
            ordered=bool(data.get("ordered", True)),
            within=within,
        )
    if kind == "contiguous":
        object_keys(data, {"kind", "moves", "position", "within"}, what)
        moves = MoveSet.from_dict(data.get("moves"), f"{what}.moves")
        if moves.pick != Pick.ALL:
            raise ProgramError(f"{what}.moves: a contiguous block uses pick 'all'")
        return ContiguousConstraint(
            moves, parse_enum(Position, data.get("position", "any"), f"{what}.position"), within
        )
    object_keys(data, {"kind", "moves", "strict", "within"}, what)
    return AlternateConstraint(
        MoveSet.from_dict(data.get("moves"), f"{what}.moves"),
        strict=bool(data.get("strict", False)),
        within=within,
    )


# --- goals -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CountGoal:
    """After the program, ``at`` holds exactly ``count`` cubes (of ``colors``, when given).

    "so that each colour plane ends with two cubes": one goal per plate.
    """

    at: Plate | Zone
    """The location checked in the predicted final state."""
    count: int = json_field(minimum=0)
    """How many cubes it must hold."""
    colors: tuple[Color, ...] = json_field(default=(), min_items=1)
    """Count only cubes of these colours (empty: every cube)."""

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"at": self.at.value, "count": self.count}
        if self.colors:
            out["colors"] = [c.value for c in self.colors]
        return out

    @classmethod
    def from_dict(cls, data: Any, what: str = "goal") -> CountGoal:
        data = object_keys(data, {"at", "count", "colors"}, what)
        try:
            at = parse_location(data.get("at"))
        except LangrobotError:
            raise ProgramError(
                f"{what}.at: unknown location {data.get('at')!r}; allowed: "
                f"{choices([p.value for p in Plate] + [z.value for z in Zone])}"
            ) from None
        count = data.get("count")
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            raise ProgramError(f"{what}.count must be a non-negative integer, got {count!r}")
        return cls(at, count, parse_colors(data.get("colors"), f"{what}.colors"))

    def describe(self) -> str:
        what = "/".join(c.value for c in self.colors) + " " if self.colors else ""
        return f"{self.at.value} ends with {self.count} {what}cube(s)"


def describe_constraint(c: Constraint) -> str:
    """Human text of a constraint: 'order: all green transfers before all blue transfers'."""
    if isinstance(c, OrderConstraint):
        return "order: " + " before ".join(g.describe() for g in c.groups)
    if isinstance(c, StartsWithConstraint):
        how = "in this order" if c.ordered else "in any order"
        return f"starts_with ({how}): " + "; ".join(m.pattern() for m in c.moves)
    if isinstance(c, ContiguousConstraint):
        return f"contiguous ({c.position.value}): {c.moves.describe()}"
    return "alternate: no two consecutive transfers to the same place" + (
        "" if c.strict else " (as far as possible)"
    )
