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

from dataclasses import fields, is_dataclass
from typing import Any

from langrobot.planning.building.terms import refuse
from langrobot.planning.english.frames import Cubes, Place, PlaceKind
from langrobot.world.locations import Location
from langrobot.world.state import WorldState

__all__ = ["say_exceptions"]


def say_exceptions(clauses: list[Any], state: WorldState) -> list[str]:
    """Replace, in place, every cube phrase of ``clauses`` whose exception says where its
    cubes are by one the program can say on ``state``; raises :class:`PlanningError` when
    the scene has no such cubes there. One the program cannot say is replaced by the
    exception of the colours wherever they are, so that the rest of the reading can still
    be built (and refused for its own reasons): what could not be said is returned, and
    the caller refuses the reading with :class:`InexpressibleError` once it builds."""
    unsaid: list[str] = []
    for k, clause in enumerate(clauses):
        clauses[k] = _said(clause, state, unsaid)
    return unsaid


def _said(value: Any, state: WorldState, unsaid: list[str]) -> Any:
    if isinstance(value, Cubes):
        return _cubes(value, state, unsaid) if value.exclude_at is not None else value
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


def _cubes(cubes: Cubes, state: WorldState, unsaid: list[str]) -> Cubes:
    assert cubes.exclude_at is not None
    at = cubes.exclude_at.where
    where = _location(at)
    place = at.describe()
    excluded = set(cubes.exclude_at.colors)
    named = " or ".join(c.value for c in cubes.exclude_at.colors)
    there = set(state.stack(where))
    of_colors = {cid for cid, cube in state.cubes.items() if cube.color in excluded}
    if not of_colors & there:
        raise refuse(f"'{cubes.text}': there is no {named} cube in the {place}")
    # the exception of those colours wherever they are: what the words say when every such
    # cube is there, and the stand-in otherwise
    colors = tuple(c for c in cubes.colors if c not in excluded)
    if cubes.colors and not colors:
        raise refuse(f"'{cubes.text}': no cube is left")
    everywhere = cubes.with_(colors=colors, exclude_at=None)
    if of_colors <= there:
        return everywhere  # every such cube is there: "except the green cubes"
    if cubes.source is None and there <= of_colors:
        # the place holds only such cubes: "except the cubes in the right zone"
        elsewhere = (
            Place(PlaceKind.ELSEWHERE, zone=at.zone)
            if at.kind == PlaceKind.ZONE
            else Place(PlaceKind.ELSEWHERE, plate=at.plate)
        )
        kept = tuple(c for c in cubes.exclude if c not in excluded)
        return cubes.with_(exclude=kept, source=elsewhere, exclude_at=None)
    unsaid.append(
        f"'{cubes.text}' read so cannot be said in a task program on this scene: a step's "
        f"cubes are one set of colours and places, and here not every {named} cube is in "
        f"the {place}, nor is every cube in the {place} {named}"
    )
    return everywhere
