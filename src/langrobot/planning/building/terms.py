"""Shared terms of the offline parser's program building: refusals, bindings, places.

:class:`Binding` is what the builder remembers of a clause so that later words can
point back to it; :func:`source_of`, :func:`target_of` and :func:`place_of` map the
grammar's place phrases onto the program's sources and targets.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from langrobot.errors import NotUnderstoodError, PlanningError
from langrobot.planning.english.frames import (
    Place,
    PlaceKind,
    Transfer,
)
from langrobot.planning.program import (
    CubeSet,
    Source,
    Target,
)
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for

SKILL_SUMMARY = (
    "the cell can only pick cubes up and place them on plates, on other cubes or on free "
    "surface spots (sort, move, stack, unstack, return, stage in storage)"
)
"""Said when an instruction asks for an action outside the registry."""


def refuse(reason: str) -> PlanningError:
    """The error a refusal is raised with (the planner turns it into a ``warning`` plan):
    the words were understood, the task is refused for what it asks."""
    return PlanningError(reason)


class OpenSlot(StrEnum):
    """What the words leave open, when the builder knows (:class:`OpenError`)."""

    WHICH_CUBE = "which_cube"
    """ "the green cube" with several green cubes: which one is taken."""
    DESTINATION = "destination"
    """No destination is said or implied: where the cubes go."""


class OpenError(PlanningError):
    """A refusal for something the words leave open: the planner may ask about it
    (langrobot.planning.asking) instead of refusing outright."""

    def __init__(
        self,
        reason: str,
        slot: OpenSlot | None = None,
        phrase: str = "",
        colors: tuple[Color, ...] = (),
    ) -> None:
        super().__init__(reason)
        self.slot = slot
        """What is open."""
        self.phrase = phrase
        """The cube phrase it is open for, as the builder has it ("the green cube")."""
        self.colors = colors
        """The colours the phrase names."""


class InexpressibleError(PlanningError):
    """A reading of the words the task program cannot say (a cube set is one set of
    colours and places): not a reading the scene rules out, so the planner does not drop
    it silently when it weighs readings (``RulesPlanner._ambiguity``), it names it."""


def not_understood(reason: str, stuck_at: int | None = None) -> NotUnderstoodError:
    """The error for words the offline planner cannot account for (``--planner auto``
    then asks the LLM); ``stuck_at``: the index of the word where it stopped
    understanding, when one word is the place."""
    return NotUnderstoodError(reason, stuck_at)


# --- stage 4: building ----------------------------------------------------------------------


@dataclass
class Binding:
    """Cubes an earlier clause moved, as far as the text says."""

    label: str
    """The program label the clause's step binds."""
    count: int | None
    """How many cubes (None: not known from the text, e.g. a sort)."""
    colors: tuple[Color | None, ...] | None
    """Their colours when the text says (None entries: not said)."""
    built: Plate | None = None
    """For a built stack: its plate."""
    text: str = ""
    """The clause's words, for messages."""
    dest: Place | None = None
    """Where the clause put its cubes (for "onto it")."""
    source: Place | None = None
    """Where the clause took its cube from (for "the cube that was under it")."""
    selection: CubeSet | None = None
    """For a description ("the red plane holds the wrong cubes"): the cubes it names."""

    def count_of(self, color: Color) -> int | None:
        if self.colors is None or None in self.colors:
            return None
        return sum(1 for c in self.colors if c == color)

    def may_hold(self, color: Color) -> bool:
        return self.colors is None or color in self.colors or None in self.colors


_SOURCE_OF_ZONE = {
    Zone.LEFT: Source.LEFT,
    Zone.RIGHT: Source.RIGHT,
    Zone.TOP: Source.TOP,
    Zone.BOTTOM: Source.BOTTOM,
    Zone.CENTER: Source.CENTER,
}
_TARGET_OF_PLATE = {
    Plate.RED: Target.RED_PLANE,
    Plate.GREEN: Target.GREEN_PLANE,
    Plate.BLUE: Target.BLUE_PLANE,
    Plate.STORAGE: Target.STORAGE,
}
_ON_CUBE = {Color.RED: Target.ON_RED, Color.GREEN: Target.ON_GREEN, Color.BLUE: Target.ON_BLUE}


def source_of(place: Place) -> tuple[Source, ...]:
    """The program sources a source phrase stands for."""
    if place.kind == PlaceKind.ELSEWHERE and place.zone is not None:
        others = tuple(_SOURCE_OF_ZONE[z] for z in Zone if z != place.zone)
        return (*others, Source.PLATES)
    if place.kind == PlaceKind.ELSEWHERE and place.plate is not None:
        plates = tuple(Source(p.value) for p in Plate if p != place.plate)
        return (Source.SURFACE, *plates)
    if place.kind == PlaceKind.ZONE and place.zones:
        return tuple(_SOURCE_OF_ZONE[z] for z in place.zones)
    if place.kind == PlaceKind.ZONE and place.zone is not None:
        return (_SOURCE_OF_ZONE[place.zone],)
    if place.kind == PlaceKind.PLATE and place.plate is not None:
        return (Source(place.plate.value),)
    if place.kind in (PlaceKind.SURFACE, PlaceKind.RANDOM):
        return (Source.SURFACE,)
    if place.kind == PlaceKind.STACKS:
        if place.plates and set(place.plates) != set(COLOR_PLATES):
            return tuple(Source(p.value) for p in place.plates)
        return (Source.STACKS,)
    raise refuse(f"{place.describe()!r} cannot be a place to take cubes from")


def target_of(place: Place) -> Target:
    """The program target a destination phrase stands for."""
    if place.kind == PlaceKind.PLATE and place.plate is not None:
        return _TARGET_OF_PLATE[place.plate]
    if place.kind in (PlaceKind.RANDOM, PlaceKind.SURFACE):
        return Target.RANDOM
    if place.kind == PlaceKind.MATCHING:
        return Target.MATCHING
    if place.kind == PlaceKind.ON_CUBE and place.color is not None:
        return _ON_CUBE[place.color]
    if place.kind == PlaceKind.ORIGIN:
        return Target.ORIGIN
    if place.kind == PlaceKind.ZONE and place.zone is not None:
        return Target(place.zone.value)  # a free spot in that zone
    raise refuse(f"{place.describe()!r} is not a place a cube can be put")


def to_own_plate(it: Transfer) -> bool:
    if it.dest is None or it.cubes.ref is not None:
        return False
    if it.dest.kind == PlaceKind.MATCHING:
        return True
    return bool(it.cubes.colors) and all(plate_for(c) == it.dest.plate for c in it.cubes.colors)


def place_of(target: Target) -> Place:
    """The place a program target puts cubes (inverse of :func:`target_of`)."""
    for plate, t in _TARGET_OF_PLATE.items():
        if t == target:
            return Place(PlaceKind.PLATE, plate=plate)
    for color, t in _ON_CUBE.items():
        if t == target:
            return Place(PlaceKind.ON_CUBE, color=color)
    for zone in Zone:
        if zone.value == target.value:
            return Place(PlaceKind.ZONE, zone=zone)
    kinds = {
        Target.MATCHING: PlaceKind.MATCHING,
        Target.RANDOM: PlaceKind.RANDOM,
        Target.ORIGIN: PlaceKind.ORIGIN,
    }
    return Place(kinds[target])
