"""An exception that says where its cubes are, in the task program's terms.

"The cubes except the green cube in the right zone", read as every cube but the green ones
of the right zone (``Cubes.exclude_at``), is no field of a program's cube set, which is one
set of colours and one set of places. On a given scene it may still be one:

- every cube of those colours is at that place: it is "except the green cubes";
- every cube at that place is of those colours (and the phrase names no place of its own):
  it is "except the cubes in the right zone";
- no cube of those colours is there: the words name cubes the scene does not have, and the
  reading is refused (as a landing on a cube that is not there is).

Otherwise the reading is refused with :class:`InexpressibleError` (once the rest of it
builds: a reading refused for something else is refused for that), which the planner
names in its question instead of dropping the reading.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass, replace
from typing import Any

from langrobot.planning.building.terms import refuse
from langrobot.planning.english.frames import (
    Cubes,
    MoveClause,
    Place,
    PlaceKind,
    SortClause,
    Transfer,
)
from langrobot.world.locations import Color, Location
from langrobot.world.state import WorldState

__all__ = ["Said", "has_place_exceptions", "say_exceptions"]


@dataclass(frozen=True)
class Said:
    """What :func:`say_exceptions` did."""

    unsaid: tuple[str, ...]
    """Why each phrase the program cannot say cannot be said."""
    split: bool
    """Whether a sort or a move item was made two."""


def has_place_exceptions(value: Any) -> bool:
    """Whether a cube phrase of ``value`` (clauses) has an exception that says where its
    cubes are."""
    if isinstance(value, Cubes):
        return value.exclude_at is not None
    if isinstance(value, list | tuple):
        return any(has_place_exceptions(item) for item in value)
    if is_dataclass(value) and not isinstance(value, type):
        if value.__dataclass_params__.frozen:  # type: ignore[attr-defined]
            return False
        return any(has_place_exceptions(getattr(value, f.name)) for f in fields(value))
    return False


def say_exceptions(clauses: list[Any], state: WorldState, *, split: bool = True) -> Said:
    """Replace, in place, every cube phrase of ``clauses`` whose exception says where its
    cubes are by what the program can say on ``state``; raises :class:`PlanningError`
    when the scene has no such cubes there. A sort or a move item that needs two cube sets
    (every cube but green-2: the non-green cubes, and the green cubes elsewhere) becomes
    two, one after the other. One the program cannot say at all is replaced by the
    exception of the colours wherever they are, so that the rest of the reading can still
    be built (and refused for its own reasons): what could not be said is returned, and
    the caller refuses the reading with :class:`InexpressibleError` once it builds.
    ``split=False``: nothing is made two (the caller's second try, when the instruction
    does not build with the parts made two: a later clause that points back at the one
    sort, say)."""
    unsaid: list[str] = []
    made_two = False
    out: list[Any] = []
    for clause in clauses:
        if isinstance(clause, SortClause) and clause.cubes.exclude_at is not None:
            parts = _parts(clause.cubes, state)
            if parts is not None and (len(parts) == 1 or (split and _one_sort(clause))):
                out.extend(replace(clause, cubes=cubes) for cubes in parts)
                made_two = made_two or len(parts) > 1
                continue
        elif isinstance(clause, MoveClause) and clause.order is None:
            items: list[Transfer] = []
            for it in clause.items:
                parts = _parts(it.cubes, state) if it.cubes.exclude_at is not None else None
                if parts is not None and (len(parts) == 1 or (split and _one_item(it))):
                    items.extend(replace(it, cubes=cubes) for cubes in parts)
                    made_two = made_two or len(parts) > 1
                else:
                    items.append(it)
            clause.items = items
        out.append(_said(clause, state, unsaid))
    clauses[:] = out
    return Said(tuple(unsaid), made_two)


def _one_sort(clause: SortClause) -> bool:
    """A sort whose cubes may be sorted in two steps: nothing said about its order or its
    parts."""
    return not (
        clause.plan
        or clause.recap
        or clause.last
        or clause.plate_order
        or clause.first
        or clause.elliptic
        or clause.dest is not None
    )


def _one_item(item: Transfer) -> bool:
    """A move item whose cubes may be moved as two items: all that match, no rank, no
    count."""
    cubes = item.cubes
    return (
        item.rank is None
        and item.over is None
        and cubes.count is None
        and not (cubes.exact or cubes.top or cubes.per_color or cubes.split or cubes.remaining)
    )


def _said(value: Any, state: WorldState, unsaid: list[str]) -> Any:
    if isinstance(value, Cubes):
        if value.exclude_at is None:
            return value
        parts = _parts(value, state)
        if parts is None or len(parts) > 1:
            unsaid.append(_unsaid(value))
            return _everywhere(value)
        return parts[0]
    if isinstance(value, list):
        for k, item in enumerate(value):
            value[k] = _said(item, state, unsaid)
        return value
    if isinstance(value, tuple):
        items = tuple(_said(item, state, unsaid) for item in value)
        return items if any(a is not b for a, b in zip(items, value, strict=True)) else value
    if is_dataclass(value) and not isinstance(value, type):
        if value.__dataclass_params__.frozen:  # type: ignore[attr-defined]
            return value  # places, references: no cube phrase inside
        for f in fields(value):
            old = getattr(value, f.name)
            new = _said(old, state, unsaid)
            if new is not old:
                setattr(value, f.name, new)
    return value


def _location(where: Place) -> Location:
    if where.kind == PlaceKind.ZONE and where.zone is not None:
        return where.zone
    if where.kind == PlaceKind.PLATE and where.plate is not None:
        return where.plate
    raise AssertionError(f"an exception's place is a zone or a plate, not {where!r}")


def _parts(cubes: Cubes, state: WorldState) -> tuple[Cubes, ...] | None:
    """The cube phrase as one cube set, or as two (the second: the cubes of the excepted
    colours that are elsewhere); None: not as such sets."""
    assert cubes.exclude_at is not None
    at = cubes.exclude_at.where
    place = at.describe()
    excluded = set(cubes.exclude_at.colors)
    named = " or ".join(c.value for c in cubes.exclude_at.colors)
    there = set(state.stack(_location(at)))
    of_colors = {cid for cid, cube in state.cubes.items() if cube.color in excluded}
    if not of_colors & there:
        raise refuse(f"'{cubes.exclude_at.text}': there is no {named} cube in the {place}")
    # the exception of those colours wherever they are: what the words say when every such
    # cube is there
    everywhere = _everywhere(cubes)
    # the excepted colours among the phrase's own
    others = set(cubes.exclude) - excluded
    own = tuple(c for c in Color if c in excluded and c not in others)
    if cubes.colors:
        own = tuple(c for c in own if c in cubes.colors)
    if of_colors <= there or not own:
        return (everywhere,)  # every such cube is there, or the phrase names none
    elsewhere = (
        Place(PlaceKind.ELSEWHERE, zone=at.zone)
        if at.kind == PlaceKind.ZONE
        else Place(PlaceKind.ELSEWHERE, plate=at.plate)
    )
    kept = tuple(c for c in cubes.exclude if c not in excluded)
    if cubes.source is None and there <= of_colors:
        # the place holds only such cubes: "except the cubes in the right zone"
        return (cubes.with_(exclude=kept, source=elsewhere, exclude_at=None),)
    if cubes.source is not None:
        return None  # its own place and the exception's: no two sets say it
    rest = cubes.with_(
        text=f"{cubes.text} (the {named} ones not in the {place})",
        colors=own,
        exclude=(),
        source=elsewhere,
        exclude_at=None,
    )
    return (everywhere, rest)


def _everywhere(cubes: Cubes) -> Cubes:
    """The exception of the colours wherever they are ("except the green cubes")."""
    assert cubes.exclude_at is not None
    excluded = cubes.exclude_at.colors
    colors = tuple(c for c in cubes.colors if c not in excluded)
    if cubes.colors and not colors:
        raise refuse(f"'{cubes.text}': no cube is left")
    return cubes.with_(colors=colors, exclude_at=None)


def _unsaid(cubes: Cubes) -> str:
    assert cubes.exclude_at is not None
    named = " or ".join(c.value for c in cubes.exclude_at.colors)
    place = cubes.exclude_at.where.describe()
    return (
        f"'{cubes.text}' read so cannot be said in a task program on this scene: a step's "
        f"cubes are one set of colours and places, and here not every {named} cube is in "
        f"the {place}, nor is every cube in the {place} {named}"
    )
