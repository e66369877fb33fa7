"""The steps of a task program (place_held, sort, move, stack, unstack, return, group) and their
JSON form."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from langrobot.errors import choices
from langrobot.planning.program.goals import Goal, GoalCondition, GoalOrder, Others
from langrobot.planning.program.selections import CubeSet
from langrobot.planning.program.vocabulary import (
    Count,
    ProgramError,
    RefOrder,
    Source,
    Target,
    json_field,
    object_keys,
    parse_colors,
    parse_count,
    parse_enum,
    parse_label,
    parse_plate,
    parse_sources,
)
from langrobot.world.locations import Color, Plate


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
    count: Count = json_field(default=1, minimum=1)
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
    order: tuple[Color, ...] = json_field(min_items=1)
    """Colours bottom -> top; one cube is placed per entry."""
    sources: tuple[Source, ...] = json_field(name="from", default=(Source.SURFACE,), min_items=1)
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

    sources: tuple[Plate, ...] = json_field(name="from", min_items=1)
    """The plates to unstack from, in order (JSON ``from``)."""
    count: int = json_field(default=1, minimum=1)
    """How many top cubes to take from each plate."""
    to: Target = Target.RANDOM
    """Where the removed cubes go (default: random free surface spots)."""
    colors: tuple[Color, ...] = json_field(default=(), min_items=1)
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
    colors: tuple[Color, ...] = json_field(default=(), min_items=1)
    """Return only the reference's cubes of these colours ("return only the green cube")."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the returned cubes, in move order."""
    op: Literal["return"] = "return"


SimpleStep = SortStep | MoveStep | StackStep | UnstackStep | ReturnStep
"""A step that moves cubes itself."""


@dataclass(frozen=True)
class PlaceHeldStep:
    """Put down the cube already on the suction cup ("place the cube you are holding on the
    storage area"). Only as the first step, and only when the tool holds a cube."""

    to: Target
    """Destination: a plate, a zone, ``random``, ``<colour> cube``, ``matching`` (the plate
    of the held cube's colour) or ``origin`` (back where it was picked up)."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the held cube ("it")."""
    op: Literal["place_held"] = "place_held"


@dataclass(frozen=True)
class GroupStep:
    """Several steps whose order the instruction leaves open ("move red to red plane and
    blue to blue plane"): the compiler tries the written order first, then the others.
    The sub-steps are not interleaved."""

    steps: tuple[SimpleStep, ...] = json_field(min_items=1)
    """The sub-steps (no nested groups)."""
    ordered: bool = False
    """True: keep the written order (then the group is only a grouping)."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``): all transfers of the sub-steps."""
    bind: str | None = None
    """Label bound to every cube the group moves, in move order."""
    op: Literal["group"] = "group"


@dataclass(frozen=True)
class GoalStep:
    """Reach an end state: every condition holds afterwards (docs/goals.md). The goal solver
    orders the moves, shortest first; places the conditions do not name are left alone
    unless ``others`` is ``free``."""

    conditions: tuple[GoalCondition, ...] = json_field(min_items=1)
    """What must hold at the end (keep conditions: throughout)."""
    others: Others = Others.KEEP
    """What may happen to places the conditions do not name."""
    order: GoalOrder | None = None
    """An order the user states: ``any``, ``one_at_a_time``, ``top_first`` (omitted: none)."""
    id: str | None = None
    """Name for constraints (``MoveSet.step``)."""
    bind: str | None = None
    """Label bound to the cubes this step moves, in move order."""
    op: Literal["goal"] = "goal"

    @property
    def goal(self) -> Goal:
        return Goal(self.conditions, self.others, self.order)


Step = PlaceHeldStep | SimpleStep | GroupStep | GoalStep
"""One step of a task program (JSON: an object with ``op``)."""

STEP_OPS: tuple[str, ...] = (
    "sort",
    "move",
    "stack",
    "unstack",
    "return",
    "group",
    "place_held",
    "goal",
)


def step_to_dict(step: Step) -> dict[str, Any]:
    """The JSON form of one step."""
    out: dict[str, Any] = {"op": step.op}
    if isinstance(step, PlaceHeldStep):
        out["to"] = step.to.value
    elif isinstance(step, SortStep):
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
    elif isinstance(step, GoalStep):
        out.update(step.goal.to_dict())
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
    ident = parse_label(data.get("id"), f"{what}.id")
    bind = parse_label(data.get("bind"), f"{what}.bind")
    if op == "group":
        object_keys(data, _COMMON | {"steps", "ordered"}, what)
        subs = data.get("steps")
        if not isinstance(subs, list) or not subs:
            raise ProgramError(f"{what}: a group needs 'steps', a non-empty list of steps")
        parsed = []
        for i, sub in enumerate(subs):
            one = step_from_dict(sub, f"{what}.steps[{i}]")
            if isinstance(one, GroupStep):
                raise ProgramError(f"{what}.steps[{i}]: groups do not nest")
            if isinstance(one, PlaceHeldStep):
                raise ProgramError(f"{what}.steps[{i}]: place_held is a program's first step")
            parsed.append(one)
        return GroupStep(tuple(parsed), bool(data.get("ordered", False)), ident, bind)
    if op == "goal":
        object_keys(data, _COMMON | {"conditions", "others", "order"}, what)
        goal = Goal.from_dict({k: v for k, v in data.items() if k not in _COMMON}, what)
        return GoalStep(goal.conditions, goal.others, goal.order, ident, bind)
    if op == "place_held":
        object_keys(data, _COMMON | {"to"}, what)
        if "to" not in data:
            raise ProgramError(
                f"{what}: place_held needs 'to'; allowed: {choices(t.value for t in Target)}"
            )
        return PlaceHeldStep(parse_enum(Target, data["to"], f"{what}.to"), ident, bind)
    if op == "sort":
        object_keys(data, _COMMON | {"cubes"}, what)
        return SortStep(CubeSet.from_dict(data.get("cubes"), f"{what}.cubes"), ident, bind)
    if op == "move":
        object_keys(data, _COMMON | {"count", "cubes", "to", "order"}, what)
        if "to" not in data:
            raise ProgramError(
                f"{what}: a move needs 'to'; allowed: {choices(t.value for t in Target)}"
            )
        return MoveStep(
            to=parse_enum(Target, data["to"], f"{what}.to"),
            count=parse_count(data.get("count", 1), f"{what}.count"),
            cubes=CubeSet.from_dict(data.get("cubes"), f"{what}.cubes"),
            order=parse_enum(RefOrder, data.get("order", "any"), f"{what}.order"),
            id=ident,
            bind=bind,
        )
    if op == "stack":
        object_keys(data, _COMMON | {"at", "order", "from", "on_top"}, what)
        if "at" not in data or "order" not in data:
            raise ProgramError(
                f"{what}: a stack needs 'at' (a plate) and 'order' (colours bottom -> top)"
            )
        order = parse_colors(data["order"], f"{what}.order")
        if not order:
            raise ProgramError(f"{what}.order must list at least one colour, bottom -> top")
        sources = parse_sources(data.get("from", ["surface"]), f"{what}.from")
        return StackStep(
            at=parse_plate(data["at"], f"{what}.at"),
            order=order,
            sources=sources or (Source.SURFACE,),
            on_top=bool(data.get("on_top", False)),
            id=ident,
            bind=bind,
        )
    if op == "unstack":
        object_keys(data, _COMMON | {"from", "count", "to", "colors"}, what)
        raw = data.get("from")
        items = [] if raw is None else [raw] if isinstance(raw, str) else list(raw)
        if not items:
            raise ProgramError(f"{what}: an unstack needs 'from', a list of plates")
        count = parse_count(data.get("count", 1), f"{what}.count")
        if count == "all":
            raise ProgramError(f"{what}.count must be a positive integer")
        return UnstackStep(
            sources=tuple(parse_plate(p, f"{what}.from") for p in items),
            count=count,
            to=parse_enum(Target, data.get("to", "random"), f"{what}.to"),
            colors=parse_colors(data.get("colors"), f"{what}.colors"),
            id=ident,
            bind=bind,
        )
    object_keys(data, _COMMON | {"ref", "to", "order", "colors"}, what)
    ref = parse_label(data.get("ref"), f"{what}.ref")
    if ref is None:
        raise ProgramError(f"{what}: a return needs 'ref', the label of the cubes to return")
    to = parse_enum(Target, data.get("to", "matching"), f"{what}.to")
    return ReturnStep(
        ref=ref,
        to=to,
        order=parse_enum(RefOrder, data.get("order", "any"), f"{what}.order"),
        colors=parse_colors(data.get("colors"), f"{what}.colors"),
        id=ident,
        bind=bind,
    )


def describe_step(step: Step) -> str:
    """Human text of a step: 'move 1 red cube from center to storage area'."""
    if isinstance(step, PlaceHeldStep):
        text = f"put the held cube down at {step.to.value}"
    elif isinstance(step, SortStep):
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
    elif isinstance(step, GoalStep):
        text = "reach: " + step.goal.describe()
        if step.others == Others.KEEP:
            text += " (nothing else is moved unless the goal needs it)"
    else:
        how = "in this order" if step.ordered else "in any order"
        text = f"{how}: " + "; ".join(describe_step(s) for s in step.steps)
    if step.bind:
        text += f" [bind {step.bind!r}]"
    return text
