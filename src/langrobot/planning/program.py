"""Task programs: what an instruction asks for, not how the robot does it.

A :class:`TaskProgram` is a short list of steps (sort, move, stack, unstack,
return) and a list of ordering constraints between the cube transfers those
steps produce. It is the meeting point of the planners: the offline parser
writes programs, an LLM may write them as JSON, and the compiler
(:mod:`langrobot.planning.compiler`) turns them into skill plans on the world
model. Step order *is* clause order ("first", "then", "finally"); constraints
express everything else ("blue plane first", "right-zone cubes consecutively in
the middle", ...).

Every structure has ``to_dict()`` / ``from_dict()``; :func:`program_schema`
gives the JSON Schema of the JSON form (published as docs/task-program.schema.json
by scripts/export_program_schema.py). The language is described for people in
docs/task-programs.md.

References: a step with ``bind: "it"`` binds the cubes it moves, in the order it
moves them, to the label ``it``; a later :class:`CubeSet` with ``ref: "it"``
means exactly those cubes. Labels are free text chosen by the writer ("it",
"both", "them", "those cubes").
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Literal

from langrobot.errors import LangrobotError, PlanningError, choices
from langrobot.world.locations import (
    COLOR_PLATES,
    Color,
    Location,
    Plate,
    Zone,
    parse_color,
    parse_location,
)

PROGRAM_VERSION = 1
"""Version of the JSON form; ``from_dict`` accepts this version (or none)."""


class ProgramError(PlanningError):
    """A task program is malformed (the message says what is allowed)."""


# --- vocabulary -------------------------------------------------------------------


class Source(StrEnum):
    """Where cubes are taken from (a :class:`CubeSet`'s ``from``; a transfer's pick location)."""

    LEFT = "left"
    """The left surface zone."""
    RIGHT = "right"
    """The right surface zone."""
    TOP = "top"
    """The top surface zone."""
    BOTTOM = "bottom"
    """The bottom surface zone."""
    CENTER = "center"
    """The center surface zone."""
    SURFACE = "surface"
    """Any of the five surface zones (a cube that lies on the table, not on a plate)."""
    RED_PLANE = "red plane"
    """The red plate's stack."""
    GREEN_PLANE = "green plane"
    """The green plate's stack."""
    BLUE_PLANE = "blue plane"
    """The blue plate's stack."""
    STORAGE = "storage area"
    """The storage (yellow) plate's stack."""
    STACKS = "stacks"
    """Any of the red, green and blue plate stacks."""
    PLATES = "plates"
    """Any of the four plate stacks, storage included."""

    def covers(self, loc: Location) -> bool:
        """True when a cube resting at ``loc`` is taken from this source."""
        if self == Source.SURFACE:
            return isinstance(loc, Zone)
        if self == Source.STACKS:
            return loc in COLOR_PLATES
        if self == Source.PLATES:
            return isinstance(loc, Plate)
        return loc.value == self.value


class Target(StrEnum):
    """Where a step puts cubes (``to``)."""

    RED_PLANE = "red plane"
    """On the red plate's stack."""
    GREEN_PLANE = "green plane"
    """On the green plate's stack."""
    BLUE_PLANE = "blue plane"
    """On the blue plate's stack."""
    STORAGE = "storage area"
    """On the storage (yellow) plate's stack."""
    MATCHING = "matching"
    """The plate of the cube's own colour (red cube -> red plane)."""
    RANDOM = "random"
    """A free spot on the surface, chosen by the cell (``PlaceCube(random)``)."""
    ON_RED = "red cube"
    """On top of an exposed red cube."""
    ON_GREEN = "green cube"
    """On top of an exposed green cube."""
    ON_BLUE = "blue cube"
    """On top of an exposed blue cube."""
    ORIGIN = "origin"
    """Back where the cube was before this program last moved it (must be a plate)."""


class RefOrder(StrEnum):
    """In which order a step moves the cubes of a reference."""

    ANY = "any"
    """Whatever order the compiler finds (exposed tops first; constraints decide)."""
    AS_BOUND = "as_bound"
    """The order in which the reference's cubes were bound ("in that order")."""
    REVERSE = "reverse"
    """The reverse of that order ("in reverse order")."""


class Pick(StrEnum):
    """Which of the transfers a :class:`MoveSet` matches."""

    ALL = "all"
    """Every matching transfer."""
    FIRST = "first"
    """The first matching transfer."""
    LAST = "last"
    """The last matching transfer ("the final placement on each plate")."""
    NTH = "nth"
    """The n-th matching transfer (1-based; ``n`` says which): "the second red"."""


class Position(StrEnum):
    """Where a contiguous block of transfers must sit in the sequence."""

    ANY = "any"
    """Anywhere, as long as the block is unbroken."""
    START = "start"
    """The block opens the sequence."""
    MIDDLE = "middle"
    """Neither the first nor the last transfer is in the block."""
    END = "end"
    """The block closes the sequence."""


Count = int | Literal["all"]
"""How many cubes a move takes: a positive number or ``"all"`` of the matching cubes."""


# --- JSON helpers -------------------------------------------------------------------


_SYNONYMS: dict[type[StrEnum], dict[str, StrEnum]] = {
    Target: {
        "sort planes": Target.MATCHING,  # the registry's PlaceCube value
        "matching plate": Target.MATCHING,
        "matching plane": Target.MATCHING,
        "own plate": Target.MATCHING,
        "surface": Target.RANDOM,
        "random surface": Target.RANDOM,
        "free spot": Target.RANDOM,
        "back": Target.ORIGIN,
    },
    Source: {
        "any": Source.SURFACE,  # the registry's TargetedSearch zone "any"
        "table": Source.SURFACE,
        "stack": Source.STACKS,
    },
}
"""Other words accepted on input (JSON written by people or an LLM); output is canonical."""


def _enum(cls: type[StrEnum], value: Any, what: str) -> Any:
    key = " ".join(str(value).strip().lower().replace("_", " ").split())
    for member in cls:
        if key == member.value.replace("_", " "):
            return member
    if key in _SYNONYMS.get(cls, {}):
        return _SYNONYMS[cls][key]
    if cls is Source or cls is Target:
        try:
            loc: Location | None = parse_location(key)
        except LangrobotError:  # not a location name
            loc = None
        if loc is not None and loc.value in {m.value for m in cls}:
            return cls(loc.value)
    raise ProgramError(f"{what}: unknown value {value!r}; allowed: {choices(m.value for m in cls)}")


def _colors(value: Any, what: str) -> tuple[Color, ...]:
    if value is None:
        return ()
    items = [value] if isinstance(value, str) else list(value)
    out = []
    for item in items:
        try:
            out.append(parse_color(item))
        except LangrobotError:
            raise ProgramError(
                f"{what}: unknown colour {item!r}; allowed: {choices(c.value for c in Color)}"
            ) from None
    return tuple(out)


def _sources(value: Any, what: str) -> tuple[Source, ...]:
    if value is None:
        return ()
    items = [value] if isinstance(value, str) else list(value)
    return tuple(_enum(Source, item, what) for item in items)


def _plate(value: Any, what: str) -> Plate:
    try:
        loc: Location | None = parse_location(value)
    except LangrobotError:
        loc = None
    if not isinstance(loc, Plate):
        raise ProgramError(
            f"{what}: {value!r} is not a plate; allowed: {choices(p.value for p in Plate)}"
        )
    return loc


def _keys(data: Any, allowed: set[str], what: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ProgramError(f"{what} must be a JSON object, got {type(data).__name__}")
    extra = sorted(set(data) - allowed)
    if extra:
        raise ProgramError(f"{what}: unknown key(s) {extra}; allowed: {choices(sorted(allowed))}")
    return data


def _label(value: Any, what: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or not value.strip():
        raise ProgramError(f"{what} must be a non-empty string")
    return value.strip()


def _count(value: Any, what: str) -> Count:
    if value == "all":
        return "all"
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ProgramError(f"{what} must be a positive integer or 'all', got {value!r}")
    return value


def _drop_empty(d: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in d.items() if v not in (None, [], ())}


# --- cube and move selections --------------------------------------------------------


@dataclass(frozen=True)
class CubeSet:
    """Which cubes a step works on. Empty fields do not restrict."""

    colors: tuple[Color, ...] = ()
    """Only cubes of these colours (empty: any colour)."""
    sources: tuple[Source, ...] = ()
    """Only cubes resting at one of these sources when taken (JSON ``from``; empty: anywhere)."""
    ref: str | None = None
    """Only the cubes bound to this label by an earlier step."""
    unmoved: bool = False
    """Only cubes that no earlier step of this program moved ("the cubes not yet touched")."""

    def to_dict(self) -> dict[str, Any]:
        out = _drop_empty(
            {
                "colors": [c.value for c in self.colors],
                "from": [s.value for s in self.sources],
                "ref": self.ref,
            }
        )
        if self.unmoved:
            out["unmoved"] = True
        return out

    def describe(self) -> str:
        """Short human text: 'green cube from right of 'them''."""
        text = ("/".join(c.value for c in self.colors) + " cube") if self.colors else "cube"
        if self.sources:
            text += " from " + "/".join(s.value for s in self.sources)
        if self.ref:
            text += f" of {self.ref!r}"
        if self.unmoved:
            text += " not yet moved"
        return text

    @classmethod
    def from_dict(cls, data: Any, what: str = "cubes") -> CubeSet:
        data = _keys(data or {}, {"colors", "from", "ref", "unmoved"}, what)
        return cls(
            colors=_colors(data.get("colors"), f"{what}.colors"),
            sources=_sources(data.get("from"), f"{what}.from"),
            ref=_label(data.get("ref"), f"{what}.ref"),
            unmoved=bool(data.get("unmoved", False)),
        )


@dataclass(frozen=True)
class MoveSet:
    """Which cube transfers a constraint talks about. Empty fields do not restrict."""

    colors: tuple[Color, ...] = ()
    """Transfers of cubes of these colours."""
    sources: tuple[Source, ...] = ()
    """Transfers that pick from one of these sources (JSON ``from``)."""
    to: tuple[Plate | Zone, ...] = ()
    """Transfers that end at one of these locations (JSON ``to``: plate or zone names)."""
    step: str | None = None
    """Transfers made by the step with this ``id``."""
    ref: str | None = None
    """Transfers of cubes bound to this label (at the end of the program)."""
    pick: Pick = Pick.ALL
    """All matching transfers, or only the first, the last or the n-th."""
    n: int | None = None
    """For ``pick: nth``: which one (1-based)."""

    def to_dict(self) -> dict[str, Any]:
        out = _drop_empty(
            {
                "colors": [c.value for c in self.colors],
                "from": [s.value for s in self.sources],
                "to": [t.value for t in self.to],
                "step": self.step,
                "ref": self.ref,
            }
        )
        if self.pick != Pick.ALL:
            out["pick"] = self.pick.value
        if self.n is not None:
            out["n"] = self.n
        return out

    @classmethod
    def from_dict(cls, data: Any, what: str = "moves") -> MoveSet:
        data = _keys(data or {}, {"colors", "from", "to", "step", "ref", "pick", "n"}, what)
        to_raw = data.get("to")
        to_items = [] if to_raw is None else [to_raw] if isinstance(to_raw, str) else list(to_raw)
        to: list[Plate | Zone] = []
        for item in to_items:
            try:
                to.append(parse_location(item))
            except LangrobotError:
                raise ProgramError(
                    f"{what}.to: unknown location {item!r}; allowed: "
                    f"{choices([p.value for p in Plate] + [z.value for z in Zone])}"
                ) from None
        pick = _enum(Pick, data.get("pick", "all"), f"{what}.pick")
        n = data.get("n")
        if pick == Pick.NTH:
            if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                raise ProgramError(f"{what}: pick 'nth' needs n, a positive integer; got {n!r}")
        elif n is not None:
            raise ProgramError(f"{what}: n is only used with pick 'nth' (pick is {pick.value!r})")
        return cls(
            colors=_colors(data.get("colors"), f"{what}.colors"),
            sources=_sources(data.get("from"), f"{what}.from"),
            to=tuple(to),
            step=_label(data.get("step"), f"{what}.step"),
            ref=_label(data.get("ref"), f"{what}.ref"),
            pick=pick,
            n=n,
        )

    def pattern(self) -> str:
        """The move set read as a pattern for one transfer: 'red transfer to red plane'."""
        return self.describe().removeprefix("all ").replace("transfers", "transfer")

    def describe(self) -> str:
        """Short human text: 'transfer no. 2 of the red transfers from center'."""
        parts = []
        if self.colors:
            parts.append("/".join(c.value for c in self.colors))
        parts.append("transfer" if self.pick in (Pick.FIRST, Pick.LAST) else "transfers")
        if self.sources:
            parts.append("from " + "/".join(s.value for s in self.sources))
        if self.to:
            parts.append("to " + "/".join(t.value for t in self.to))
        if self.step:
            parts.append(f"of step {self.step!r}")
        if self.ref:
            parts.append(f"of {self.ref!r}")
        head = {
            Pick.ALL: "all",
            Pick.FIRST: "the first",
            Pick.LAST: "the last",
            Pick.NTH: f"transfer no. {self.n} of the",  # "... of the red transfers"
        }[self.pick]
        return f"{head} {' '.join(parts)}"


# --- steps ------------------------------------------------------------------------------


@dataclass(frozen=True)
class SortStep:
    """Put every selected cube that is not on its matching plate onto it ("sort all cubes")."""

    cubes: CubeSet = field(default_factory=CubeSet)
    """Which cubes (default: every cube; "the remaining cubes" is the default too)."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the cubes this step moves, in move order."""
    op: Literal["sort"] = "sort"


@dataclass(frozen=True)
class MoveStep:
    """Move ``count`` selected cubes to ``to`` ("move one red cube from center to storage")."""

    to: Target
    """Destination."""
    count: Count = 1
    """How many cubes ("both" = 2, or "all" of the matching cubes)."""
    cubes: CubeSet = field(default_factory=CubeSet)
    """Which cubes qualify (cubes already at the destination never do)."""
    order: RefOrder = RefOrder.ANY
    """With ``cubes.ref``: in which order the reference's cubes are moved."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the cubes this step moves, in move order."""
    op: Literal["move"] = "move"


@dataclass(frozen=True)
class StackStep:
    """Build a stack on a plate, bottom -> top, one cube per listed colour."""

    at: Plate
    """The plate the stack stands on."""
    order: tuple[Color, ...]
    """Colours bottom -> top; one cube is placed per entry."""
    sources: tuple[Source, ...] = (Source.SURFACE,)
    """Where its cubes may come from (JSON ``from``; default: surface cubes only)."""
    on_top: bool = False
    """Allow building on cubes already on the plate (default: the plate must be empty)."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the stack's cubes, bottom -> top."""
    op: Literal["stack"] = "stack"


@dataclass(frozen=True)
class UnstackStep:
    """Take the top cube(s) off plate stacks, one plate after the other, in the listed order."""

    sources: tuple[Plate, ...]
    """The plates to unstack from, in order (JSON ``from``)."""
    count: int = 1
    """How many top cubes to take from each plate."""
    to: Target = Target.RANDOM
    """Where the removed cubes go (default: random free surface spots)."""
    colors: tuple[Color, ...] = ()
    """Expected colours of the removed cubes ("one top red cube from the red stack"); empty: any."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the removed cubes, in removal order."""
    op: Literal["unstack"] = "unstack"


@dataclass(frozen=True)
class ReturnStep:
    """Bring the cubes of a reference back: to their matching plate, or to where they came from."""

    ref: str
    """The label of the cubes to return ("it", "both", "those cubes")."""
    to: Target = Target.MATCHING
    """``matching`` (its colour's plate, the default), ``origin`` (where it was before its
    last move) or any other target."""
    order: RefOrder = RefOrder.ANY
    """In which order the cubes are returned."""
    colors: tuple[Color, ...] = ()
    """Return only the reference's cubes of these colours ("return only the green cube")."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the returned cubes, in move order."""
    op: Literal["return"] = "return"


SimpleStep = SortStep | MoveStep | StackStep | UnstackStep | ReturnStep
"""A step that moves cubes itself."""


@dataclass(frozen=True)
class GroupStep:
    """Several steps whose order the instruction leaves open ("move red to red plane and
    blue to blue plane"): the compiler tries the written order first, then the others.
    The sub-steps are not interleaved."""

    steps: tuple[SimpleStep, ...]
    """The sub-steps (no nested groups)."""
    ordered: bool = False
    """True: keep the written order (then the group is only a grouping)."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``): all transfers of the sub-steps."""
    bind: str | None = None
    """Label bound to every cube the group moves, in move order."""
    op: Literal["group"] = "group"


Step = SimpleStep | GroupStep
"""One step of a task program (JSON: an object with ``op``)."""

STEP_OPS: tuple[str, ...] = ("sort", "move", "stack", "unstack", "return", "group")


def step_to_dict(step: Step) -> dict[str, Any]:
    """The JSON form of one step."""
    out: dict[str, Any] = {"op": step.op}
    if isinstance(step, SortStep):
        if step.cubes != CubeSet():
            out["cubes"] = step.cubes.to_dict()
    elif isinstance(step, MoveStep):
        out["count"] = step.count
        if step.cubes != CubeSet():
            out["cubes"] = step.cubes.to_dict()
        out["to"] = step.to.value
        if step.order != RefOrder.ANY:
            out["order"] = step.order.value
    elif isinstance(step, StackStep):
        out["at"] = step.at.value
        out["order"] = [c.value for c in step.order]
        if step.sources != (Source.SURFACE,):
            out["from"] = [s.value for s in step.sources]
        if step.on_top:
            out["on_top"] = True
    elif isinstance(step, UnstackStep):
        out["from"] = [p.value for p in step.sources]
        if step.count != 1:
            out["count"] = step.count
        out["to"] = step.to.value
        if step.colors:
            out["colors"] = [c.value for c in step.colors]
    elif isinstance(step, ReturnStep):
        out["ref"] = step.ref
        out["to"] = step.to.value
        if step.order != RefOrder.ANY:
            out["order"] = step.order.value
        if step.colors:
            out["colors"] = [c.value for c in step.colors]
    elif isinstance(step, GroupStep):
        out["steps"] = [step_to_dict(s) for s in step.steps]
        if step.ordered:
            out["ordered"] = True
    if step.id is not None:
        out["id"] = step.id
    if step.bind is not None:
        out["bind"] = step.bind
    return out


_COMMON = {"op", "id", "bind"}


def step_from_dict(data: Any, what: str = "step") -> Step:
    """Parse one step's JSON form; raises :class:`ProgramError` naming the problem."""
    if not isinstance(data, dict):
        raise ProgramError(f"{what} must be a JSON object with an 'op'")
    op = data.get("op")
    if op not in STEP_OPS:
        raise ProgramError(f"{what}: unknown op {op!r}; allowed: {choices(STEP_OPS)}")
    ident = _label(data.get("id"), f"{what}.id")
    bind = _label(data.get("bind"), f"{what}.bind")
    if op == "group":
        _keys(data, _COMMON | {"steps", "ordered"}, what)
        subs = data.get("steps")
        if not isinstance(subs, list) or not subs:
            raise ProgramError(f"{what}: a group needs 'steps', a non-empty list of steps")
        parsed = []
        for i, sub in enumerate(subs):
            one = step_from_dict(sub, f"{what}.steps[{i}]")
            if isinstance(one, GroupStep):
                raise ProgramError(f"{what}.steps[{i}]: groups do not nest")
            parsed.append(one)
        return GroupStep(tuple(parsed), bool(data.get("ordered", False)), ident, bind)
    if op == "sort":
        _keys(data, _COMMON | {"cubes"}, what)
        return SortStep(CubeSet.from_dict(data.get("cubes"), f"{what}.cubes"), ident, bind)
    if op == "move":
        _keys(data, _COMMON | {"count", "cubes", "to", "order"}, what)
        if "to" not in data:
            raise ProgramError(
                f"{what}: a move needs 'to'; allowed: {choices(t.value for t in Target)}"
            )
        return MoveStep(
            to=_enum(Target, data["to"], f"{what}.to"),
            count=_count(data.get("count", 1), f"{what}.count"),
            cubes=CubeSet.from_dict(data.get("cubes"), f"{what}.cubes"),
            order=_enum(RefOrder, data.get("order", "any"), f"{what}.order"),
            id=ident,
            bind=bind,
        )
    if op == "stack":
        _keys(data, _COMMON | {"at", "order", "from", "on_top"}, what)
        if "at" not in data or "order" not in data:
            raise ProgramError(
                f"{what}: a stack needs 'at' (a plate) and 'order' (colours bottom -> top)"
            )
        order = _colors(data["order"], f"{what}.order")
        if not order:
            raise ProgramError(f"{what}.order must list at least one colour, bottom -> top")
        sources = _sources(data.get("from", ["surface"]), f"{what}.from")
        return StackStep(
            at=_plate(data["at"], f"{what}.at"),
            order=order,
            sources=sources or (Source.SURFACE,),
            on_top=bool(data.get("on_top", False)),
            id=ident,
            bind=bind,
        )
    if op == "unstack":
        _keys(data, _COMMON | {"from", "count", "to", "colors"}, what)
        raw = data.get("from")
        items = [] if raw is None else [raw] if isinstance(raw, str) else list(raw)
        if not items:
            raise ProgramError(f"{what}: an unstack needs 'from', a list of plates")
        count = _count(data.get("count", 1), f"{what}.count")
        if count == "all":
            raise ProgramError(f"{what}.count must be a positive integer")
        return UnstackStep(
            sources=tuple(_plate(p, f"{what}.from") for p in items),
            count=count,
            to=_enum(Target, data.get("to", "random"), f"{what}.to"),
            colors=_colors(data.get("colors"), f"{what}.colors"),
            id=ident,
            bind=bind,
        )
    _keys(data, _COMMON | {"ref", "to", "order", "colors"}, what)
    ref = _label(data.get("ref"), f"{what}.ref")
    if ref is None:
        raise ProgramError(f"{what}: a return needs 'ref', the label of the cubes to return")
    to = _enum(Target, data.get("to", "matching"), f"{what}.to")
    return ReturnStep(
        ref=ref,
        to=to,
        order=_enum(RefOrder, data.get("order", "any"), f"{what}.order"),
        colors=_colors(data.get("colors"), f"{what}.colors"),
        id=ident,
        bind=bind,
    )


# --- constraints ---------------------------------------------------------------------------


@dataclass(frozen=True)
class OrderConstraint:
    """Each group's transfers all come before any transfer of the next group.

    "finish all green before any blue and all blue before the second red":
    groups ``[{colors: [green]}, {colors: [blue]}, {colors: [red], pick: nth, n: 2}]``.
    Strict: a transfer selected by two consecutive groups breaks the constraint
    ("a right-zone cube before the last placement on each plate" needs two transfers).
    An empty group (nothing matches) makes the constraint trivially true for it.
    """

    groups: tuple[MoveSet, ...]
    """At least two groups, earliest first."""
    kind: Literal["order"] = "order"


@dataclass(frozen=True)
class StartsWithConstraint:
    """The sequence's first transfers match these patterns, one transfer each.

    "the first two placements are red -> red plane and green -> green plane"
    (``ordered``), or "first one cube of each colour" (not ordered).
    """

    moves: tuple[MoveSet, ...]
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
        _keys(data, {"kind", "groups"}, what)
        groups = data.get("groups")
        if not isinstance(groups, list) or len(groups) < 2:
            raise ProgramError(
                f"{what}: an order constraint needs 'groups', a list of at least two move sets"
            )
        return OrderConstraint(
            tuple(MoveSet.from_dict(g, f"{what}.groups[{i}]") for i, g in enumerate(groups))
        )
    within = _label(data.get("within"), f"{what}.within")
    if kind == "starts_with":
        _keys(data, {"kind", "moves", "ordered", "within"}, what)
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
        _keys(data, {"kind", "moves", "position", "within"}, what)
        moves = MoveSet.from_dict(data.get("moves"), f"{what}.moves")
        if moves.pick != Pick.ALL:
            raise ProgramError(f"{what}.moves: a contiguous block uses pick 'all'")
        return ContiguousConstraint(
            moves, _enum(Position, data.get("position", "any"), f"{what}.position"), within
        )
    _keys(data, {"kind", "moves", "strict", "within"}, what)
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
    count: int
    """How many cubes it must hold."""
    colors: tuple[Color, ...] = ()
    """Count only cubes of these colours (empty: every cube)."""

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"at": self.at.value, "count": self.count}
        if self.colors:
            out["colors"] = [c.value for c in self.colors]
        return out

    @classmethod
    def from_dict(cls, data: Any, what: str = "goal") -> CountGoal:
        data = _keys(data, {"at", "count", "colors"}, what)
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
        return cls(at, count, _colors(data.get("colors"), f"{what}.colors"))

    def describe(self) -> str:
        what = "/".join(c.value for c in self.colors) + " " if self.colors else ""
        return f"{self.at.value} ends with {self.count} {what}cube(s)"


# --- human text ----------------------------------------------------------------------------------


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


def describe_step(step: Step) -> str:
    """Human text of a step: 'move 1 red cube from center to storage area'."""
    if isinstance(step, SortStep):
        text = "sort " + (
            "all cubes" if step.cubes == CubeSet() else f"every {step.cubes.describe()}"
        )
    elif isinstance(step, MoveStep):
        text = f"move {step.count} {step.cubes.describe()} to {step.to.value}"
        if step.order != RefOrder.ANY:
            text += f" ({step.order.value.replace('_', ' ')})"
    elif isinstance(step, StackStep):
        text = (
            f"stack {', '.join(c.value for c in step.order)} (bottom -> top) on the {step.at.value}"
        )
        if step.sources != (Source.SURFACE,):
            text += " from " + "/".join(s.value for s in step.sources)
    elif isinstance(step, UnstackStep):
        what = f"{step.count} top cube(s)" if step.count != 1 else "the top cube"
        text = f"take {what} off the " + ", then the ".join(p.value for p in step.sources)
        text += f" to {step.to.value}"
        if step.colors:
            text += f" (expected: {', '.join(c.value for c in step.colors)})"
    elif isinstance(step, ReturnStep):
        which = CubeSet(colors=step.colors, ref=step.ref).describe()
        text = f"return every {which} to {step.to.value}"
    else:
        how = "in this order" if step.ordered else "in any order"
        text = f"{how}: " + "; ".join(describe_step(s) for s in step.steps)
    if step.bind:
        text += f" [bind {step.bind!r}]"
    return text


# --- the program -------------------------------------------------------------------------------


@dataclass(frozen=True)
class TaskProgram:
    """What an instruction asks for: steps in clause order, and ordering constraints."""

    steps: tuple[Step, ...]
    """The steps, executed in this order."""
    constraints: tuple[Constraint, ...] = ()
    """Ordering constraints over all transfers of the program."""
    goals: tuple[CountGoal, ...] = ()
    """Conditions on the final state the plan must meet (checked by the compiler)."""
    text: str | None = None
    """The instruction the program was made from (informational)."""

    def __post_init__(self) -> None:
        check_program(self)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"version": PROGRAM_VERSION}
        if self.text is not None:
            out["text"] = self.text
        out["steps"] = [step_to_dict(s) for s in self.steps]
        if self.constraints:
            out["constraints"] = [constraint_to_dict(c) for c in self.constraints]
        if self.goals:
            out["goals"] = [g.to_dict() for g in self.goals]
        return out

    def describe(self) -> str:
        """What the program asks, one line per step, constraint and goal (for people)."""
        lines = [f"{i}. {describe_step(s)}" for i, s in enumerate(self.steps, start=1)]
        lines += [f"constraint: {describe_constraint(c)}" for c in self.constraints]
        lines += [f"goal: {g.describe()}" for g in self.goals]
        return "\n".join(lines)

    def to_json(self, indent: int | None = None) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_dict(cls, data: Any) -> TaskProgram:
        """Parse the JSON form; raises :class:`ProgramError` with an actionable message."""
        data = _keys(data, {"version", "text", "steps", "constraints", "goals"}, "program")
        version = data.get("version", PROGRAM_VERSION)
        if version != PROGRAM_VERSION:
            raise ProgramError(
                f"program version {version!r} is not supported; use {PROGRAM_VERSION}"
            )
        steps = data.get("steps")
        if not isinstance(steps, list) or not steps:
            raise ProgramError("program: 'steps' must be a non-empty list of steps")
        constraints = data.get("constraints") or []
        if not isinstance(constraints, list):
            raise ProgramError("program: 'constraints' must be a list")
        goals = data.get("goals") or []
        if not isinstance(goals, list):
            raise ProgramError("program: 'goals' must be a list")
        text = data.get("text")
        if text is not None and not isinstance(text, str):
            raise ProgramError("program: 'text' must be a string")
        return cls(
            steps=tuple(step_from_dict(s, f"steps[{i}]") for i, s in enumerate(steps)),
            constraints=tuple(
                constraint_from_dict(c, f"constraints[{i}]") for i, c in enumerate(constraints)
            ),
            goals=tuple(CountGoal.from_dict(g, f"goals[{i}]") for i, g in enumerate(goals)),
            text=text,
        )

    @classmethod
    def from_json(cls, text: str | bytes) -> TaskProgram:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ProgramError(
                f"the task program is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
            ) from None
        return cls.from_dict(data)


def _walk(steps: tuple[Step, ...]) -> Iterator[tuple[int, Step, str]]:
    """(1-based index, step, name) for every step, sub-steps of groups after their group."""
    for i, step in enumerate(steps, start=1):
        if isinstance(step, GroupStep):
            for j, sub in enumerate(step.steps, start=1):
                yield i, sub, f"step {i}.{j} ({sub.op})"
        yield i, step, f"step {i} ({step.op})"


def check_program(program: TaskProgram) -> None:
    """Checks that need the whole program: ids unique, references bound before use.

    Raises :class:`ProgramError`. (World-dependent checks, such as whether enough
    cubes exist, are the compiler's.)
    """
    if not program.steps:
        raise ProgramError("a task program needs at least one step")
    ids: set[str] = set()
    labels: set[str] = set()
    group_labels: set[str] = set()
    group_at = 0
    for i, step, where in _walk(program.steps):
        if i != group_at:
            group_at, group_labels = i, set()
        refs = []
        if isinstance(step, (SortStep, MoveStep)):
            refs.append(step.cubes.ref)
        if isinstance(step, ReturnStep):
            refs.append(step.ref)
        for ref in refs:
            if ref is not None and ref not in labels:
                known = choices(sorted(labels)) if labels else "none yet"
                raise ProgramError(
                    f"{where}: reference {ref!r} is not bound by an earlier step "
                    f'(give that step "bind": {ref!r}); bound labels: {known}'
                )
            if ref is not None and ref in group_labels:
                raise ProgramError(
                    f"{where}: reference {ref!r} is bound inside the same unordered group; "
                    "put the binding step before the group, or make the group ordered"
                )
        if isinstance(step, MoveStep) and step.order != RefOrder.ANY and step.cubes.ref is None:
            raise ProgramError(f"{where}: 'order' {step.order.value!r} needs cubes.ref")
        if step.id is not None:
            if step.id in ids:
                raise ProgramError(f"{where}: duplicate step id {step.id!r}")
            ids.add(step.id)
        if step.bind is not None:
            labels.add(step.bind)
            parent = program.steps[i - 1]
            if isinstance(parent, GroupStep) and not parent.ordered and step is not parent:
                group_labels.add(step.bind)
    for j, c in enumerate(program.constraints, start=1):
        sets: list[MoveSet] = []
        if isinstance(c, OrderConstraint):
            sets.extend(c.groups)
        elif isinstance(c, StartsWithConstraint):
            sets.extend(c.moves)
        else:
            sets.append(c.moves)
        within = None if isinstance(c, OrderConstraint) else c.within
        for name in [m.step for m in sets] + [within]:
            if name is not None and name not in ids:
                raise ProgramError(
                    f"constraint {j} ({c.kind}): no step has id {name!r}; "
                    f"step ids: {choices(sorted(ids)) if ids else 'none (give steps an id)'}"
                )
        for m in sets:
            if m.ref is not None and m.ref not in labels:
                raise ProgramError(
                    f"constraint {j} ({c.kind}): reference {m.ref!r} is not bound by any step"
                )


# --- JSON Schema ---------------------------------------------------------------------------------


def _enum_schema(cls: type[StrEnum], description: str) -> dict[str, Any]:
    return {"type": "string", "enum": [m.value for m in cls], "description": description}


def program_schema() -> dict[str, Any]:
    """The JSON Schema of a task program's JSON form (draft 2020-12), derived from the enums above."""
    color = _enum_schema(Color, "a cube colour")
    colors = {"type": "array", "items": {"$ref": "#/$defs/color"}, "minItems": 1}
    label = {"type": "string", "minLength": 1}
    common = {
        "id": {**label, "description": "step name, used by constraints (moves.step / within)"},
        "bind": {**label, "description": "label bound to the cubes this step moves, in move order"},
    }

    def step(
        op: str, props: dict[str, Any], required: list[str], description: str
    ) -> dict[str, Any]:
        return {
            "type": "object",
            "description": description,
            "properties": {"op": {"const": op}, **props, **common},
            "required": ["op", *required],
            "additionalProperties": False,
        }

    moves_props = {
        "colors": colors,
        "from": {"type": "array", "items": {"$ref": "#/$defs/source"}, "minItems": 1},
        "to": {
            "type": "array",
            "items": {"type": "string", "enum": [p.value for p in Plate] + [z.value for z in Zone]},
            "minItems": 1,
        },
        "step": label,
        "ref": label,
        "pick": _enum_schema(Pick, "which of the matching transfers"),
        "n": {
            "type": "integer",
            "minimum": 1,
            "description": "with pick 'nth': which one (1-based)",
        },
    }
    within = {**label, "description": "id of the step the positions count in"}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "langrobot task program",
        "description": (
            "What an instruction asks for: steps in clause order (sort, move, stack, unstack, "
            "return) and ordering constraints over the cube transfers they produce."
        ),
        "type": "object",
        "properties": {
            "version": {"const": PROGRAM_VERSION},
            "text": {"type": "string", "description": "the instruction (informational)"},
            "steps": {"type": "array", "items": {"$ref": "#/$defs/step"}, "minItems": 1},
            "constraints": {"type": "array", "items": {"$ref": "#/$defs/constraint"}},
            "goals": {"type": "array", "items": {"$ref": "#/$defs/goal"}},
        },
        "required": ["steps"],
        "additionalProperties": False,
        "$defs": {
            "color": color,
            "source": _enum_schema(Source, "where cubes are taken from"),
            "target": _enum_schema(Target, "where cubes are put"),
            "plate": _enum_schema(Plate, "a plate"),
            "count": {"oneOf": [{"type": "integer", "minimum": 1}, {"const": "all"}]},
            "ref_order": _enum_schema(RefOrder, "order of a reference's cubes"),
            "cubes": {
                "type": "object",
                "description": "which cubes; empty fields do not restrict",
                "properties": {
                    "colors": colors,
                    "from": {"type": "array", "items": {"$ref": "#/$defs/source"}, "minItems": 1},
                    "ref": {**label, "description": "label bound by an earlier step"},
                    "unmoved": {
                        "type": "boolean",
                        "description": "only cubes no earlier step moved",
                    },
                },
                "additionalProperties": False,
            },
            "moves": {
                "type": "object",
                "description": "which transfers; empty fields do not restrict",
                "properties": moves_props,
                "additionalProperties": False,
            },
            "goal": {
                "type": "object",
                "description": "after the program, 'at' holds exactly 'count' cubes (of 'colors')",
                "properties": {
                    "at": {
                        "type": "string",
                        "enum": [p.value for p in Plate] + [z.value for z in Zone],
                    },
                    "count": {"type": "integer", "minimum": 0},
                    "colors": colors,
                },
                "required": ["at", "count"],
                "additionalProperties": False,
            },
            "step": {
                "oneOf": [
                    {"$ref": "#/$defs/simple_step"},
                    step(
                        "group",
                        {
                            "steps": {
                                "type": "array",
                                "items": {"$ref": "#/$defs/simple_step"},
                                "minItems": 1,
                            },
                            "ordered": {"type": "boolean"},
                        },
                        ["steps"],
                        "steps whose order is left open (tried in the written order first)",
                    ),
                ]
            },
            "simple_step": {
                "oneOf": [
                    step(
                        "sort",
                        {"cubes": {"$ref": "#/$defs/cubes"}},
                        [],
                        "put every selected cube not on its matching plate onto it",
                    ),
                    step(
                        "move",
                        {
                            "count": {"$ref": "#/$defs/count"},
                            "cubes": {"$ref": "#/$defs/cubes"},
                            "to": {"$ref": "#/$defs/target"},
                            "order": {"$ref": "#/$defs/ref_order"},
                        },
                        ["to"],
                        "move count selected cubes to a destination",
                    ),
                    step(
                        "stack",
                        {
                            "at": {"$ref": "#/$defs/plate"},
                            "order": {**colors, "description": "colours bottom -> top"},
                            "from": {
                                "type": "array",
                                "items": {"$ref": "#/$defs/source"},
                                "minItems": 1,
                            },
                            "on_top": {"type": "boolean"},
                        },
                        ["at", "order"],
                        "build a stack on a plate, one cube per listed colour, bottom -> top",
                    ),
                    step(
                        "unstack",
                        {
                            "from": {
                                "type": "array",
                                "items": {"$ref": "#/$defs/plate"},
                                "minItems": 1,
                            },
                            "count": {"type": "integer", "minimum": 1},
                            "to": {"$ref": "#/$defs/target"},
                            "colors": colors,
                        },
                        ["from"],
                        "take the top cube(s) off the listed plates, in order",
                    ),
                    step(
                        "return",
                        {
                            "ref": label,
                            "to": {"$ref": "#/$defs/target"},
                            "order": {"$ref": "#/$defs/ref_order"},
                            "colors": colors,
                        },
                        ["ref"],
                        "bring a reference's cubes to their matching plate or back where they came from",
                    ),
                ]
            },
            "constraint": {
                "oneOf": [
                    {
                        "type": "object",
                        "description": "each group's transfers all come before any of the next group's",
                        "properties": {
                            "kind": {"const": "order"},
                            "groups": {
                                "type": "array",
                                "items": {"$ref": "#/$defs/moves"},
                                "minItems": 2,
                            },
                        },
                        "required": ["kind", "groups"],
                        "additionalProperties": False,
                    },
                    {
                        "type": "object",
                        "description": "the first transfers match these patterns, one each",
                        "properties": {
                            "kind": {"const": "starts_with"},
                            "moves": {
                                "type": "array",
                                "items": {"$ref": "#/$defs/moves"},
                                "minItems": 1,
                            },
                            "ordered": {"type": "boolean"},
                            "within": within,
                        },
                        "required": ["kind", "moves"],
                        "additionalProperties": False,
                    },
                    {
                        "type": "object",
                        "description": "the matching transfers form one unbroken block",
                        "properties": {
                            "kind": {"const": "contiguous"},
                            "moves": {"$ref": "#/$defs/moves"},
                            "position": _enum_schema(Position, "where the block sits"),
                            "within": within,
                        },
                        "required": ["kind", "moves"],
                        "additionalProperties": False,
                    },
                    {
                        "type": "object",
                        "description": "no two consecutive transfers to the same place",
                        "properties": {
                            "kind": {"const": "alternate"},
                            "moves": {"$ref": "#/$defs/moves"},
                            "strict": {"type": "boolean"},
                            "within": within,
                        },
                        "required": ["kind"],
                        "additionalProperties": False,
                    },
                ]
            },
        },
    }
