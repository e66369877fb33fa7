"""What each skill does to the world state, and when it fails (registry semantics).

These functions are the single definition of the skills' meaning: the validator
dry-runs plans with them, the compiler plans with them, and the executor's skills
call :func:`select_target` and :func:`resolve_destination` to decide where the arm
goes. Each effect either changes the state and returns, or raises
:class:`SkillFailure` and leaves the state as it was.

Selection rule (documented in docs/world.md): among the exposed cubes that match
the colour and zone, take the one in the first location of
:data:`SEARCH_ORDER`; within a location, the one nearest to the robot base
(ties: lowest cube id).
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass
from enum import StrEnum

from langrobot.errors import SceneError, WorldError, choices
from langrobot.world.locations import (
    COLOR_PLATES,
    Color,
    Location,
    Plate,
    Zone,
    parse_color,
    parse_location,
    plate_for,
)
from langrobot.world.placement import random_free_spot
from langrobot.world.scene import MAX_STACK_HEIGHT
from langrobot.world.state import Move, Pile, WorldState


class FailureReason(StrEnum):
    """Why a step (or a run) failed: the run record's ``execution.failure_reason``."""

    TARGET_NOT_FOUND = "target_not_found"
    """TargetedSearch found no pickable cube of that colour in that zone."""
    PICK_FAILED = "pick_failed"
    """PickUpCube had no target, already held a cube, or the cube did not attach."""
    PLACE_INVALID = "place_invalid"
    """PlaceCube held nothing, or its destination is unknown, full or missing."""
    SEQUENCE_INVALID = "sequence_invalid"
    """StackingInit got no valid order, or StackingAdvance ran without one."""
    NOTHING_DETECTED = "nothing_detected"
    """ScanSearchArea saw no cube and no plate before its time limit."""
    DROPPED = "dropped"
    """The cube fell off the cup in transport and could not be recovered."""
    TIMEOUT = "timeout"
    """A skill exceeded its time limit."""
    STOPPED = "stopped"
    """A stop request halted the tree."""
    INTERRUPTED = "interrupted"
    """The executor died while the plan ran; the robot's state was not guessed."""
    INVALID_PLAN = "invalid_plan"
    """The plan failed validation; nothing moved."""
    PLACE_UNCONFIRMED = "place_unconfirmed"
    """After a PlaceCube the camera and the proximity sensor did not find the cube
    where the world model puts it, and the recovery could not put it right."""
    RESULT_MISMATCH = "result_mismatch"
    """Every step succeeded, but the cubes (ground truth) did not end where the
    validator predicted: the run is not a success."""


class SkillFailure(WorldError):
    """A skill cannot be applied to the state; ``reason`` is a :class:`FailureReason`."""

    def __init__(self, reason: FailureReason, message: str) -> None:
        super().__init__(message)
        self.reason = reason


class SearchZone(StrEnum):
    """Where a TargetedSearch looks (registry parameter ``zone``)."""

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
    ANY = "any"
    """Any surface zone (plates excluded)."""
    STACK = "stack"
    """The top of the red, green or blue plate stacks."""
    STORAGE = "storage"
    """The top of the storage (yellow plate) stack."""
    RED_PLANE = "red plane"
    """The top of the red plate's stack (langrobot's addition to the thesis)."""
    GREEN_PLANE = "green plane"
    """The top of the green plate's stack (langrobot's addition to the thesis)."""
    BLUE_PLANE = "blue plane"
    """The top of the blue plate's stack (langrobot's addition to the thesis)."""
    STORAGE_AREA = "storage area"
    """The top of the storage plate's stack, like ``storage`` (langrobot's addition)."""


SEARCH_ORDER: tuple[Location, ...] = (
    Zone.CENTER,
    Zone.LEFT,
    Zone.RIGHT,
    Zone.TOP,
    Zone.BOTTOM,
    Plate.RED,
    Plate.GREEN,
    Plate.BLUE,
    Plate.STORAGE,
)
"""The order in which locations are preferred when several hold a matching cube."""

_COLOR_CUBE = re.compile(r"^(\w+) cube$")
_PLATE_NAMES = frozenset(p.value for p in Plate)
_ZONE_NAMES = frozenset(z.value for z in Zone)


def search_locations(zone: SearchZone | None) -> tuple[Location, ...]:
    """The locations a search zone covers (``None`` means ``any``)."""
    if zone is None or zone == SearchZone.ANY:
        return tuple(Zone)
    if zone == SearchZone.STACK:
        return COLOR_PLATES
    if zone == SearchZone.STORAGE:
        return (Plate.STORAGE,)
    if zone.value in _PLATE_NAMES:
        return (Plate(zone.value),)
    return (Zone(zone.value),)


def parse_search_zone(value: str | None) -> SearchZone | None:
    if value is None:
        return None
    key = " ".join(str(value).strip().lower().split())
    if key == "centre":
        key = "center"
    try:
        return SearchZone(key)
    except ValueError:
        raise SkillFailure(
            FailureReason.TARGET_NOT_FOUND,
            f"unknown search zone {value!r}; allowed: {choices(z.value for z in SearchZone)}",
        ) from None


def _ranked(state: WorldState, candidates: list[tuple[str, Pile]]) -> list[tuple[str, Pile]]:
    rank = {loc: i for i, loc in enumerate(SEARCH_ORDER)}
    return sorted(
        candidates,
        key=lambda cp: (rank[cp[1].location], round(cp[1].xy[0] ** 2 + cp[1].xy[1] ** 2, 6), cp[0]),
    )


def describe_exposed(state: WorldState, color: Color | None) -> str:
    """Where the exposed cubes of a colour are, for error messages."""
    spots = []
    for cube, pile in _ranked(state, state.exposed()):
        if color is not None and state.color_of(cube) != color:
            continue
        where = pile.location.value
        if isinstance(pile.location, Plate):
            where = f"top of {where}"
        label = where if color is not None else f"{state.color_of(cube).value} at {where}"
        if label not in spots:
            spots.append(label)
    return ", ".join(spots) if spots else "none"


def sequence_color(state: WorldState) -> Color | None:
    """The colour the active StackingInit sequence asks for next, if a sequence is active."""
    if state.color_order is None:
        return None
    if state.stack_index >= len(state.color_order):
        raise SkillFailure(
            FailureReason.SEQUENCE_INVALID,
            f"the stacking sequence {[c.value for c in state.color_order]} is exhausted "
            f"(stack_index {state.stack_index})",
        )
    return state.color_order[state.stack_index]


def select_target(
    state: WorldState, color: Color | str | None, zone: SearchZone | str | None
) -> str:
    """Which cube a TargetedSearch selects, by the documented rule; raises when none."""
    try:
        col = parse_color(color) if isinstance(color, str) else color
    except SceneError as exc:
        raise SkillFailure(FailureReason.TARGET_NOT_FOUND, str(exc)) from None
    if col is None:
        col = sequence_color(state)
    zn = parse_search_zone(zone) if isinstance(zone, str) else zone
    locations = search_locations(zn)
    candidates = [
        (cube, pile)
        for cube, pile in state.exposed()
        if pile.location in locations and (col is None or state.color_of(cube) == col)
    ]
    if not candidates:
        what = f"{col.value} cube" if col else "cube"
        where = (zn or SearchZone.ANY).value
        hint = describe_exposed(state, col)
        covered = [
            c
            for pile in state.piles
            if pile.location in locations
            for c in pile.cubes[:-1]
            if col is None or state.color_of(c) == col
        ]
        extra = f" ({len(covered)} covered by other cubes)" if covered else ""
        raise SkillFailure(
            FailureReason.TARGET_NOT_FOUND,
            f"no {what} is exposed in {where}{extra}; exposed {what}s: {hint}",
        )
    return _ranked(state, candidates)[0][0]


def targeted_search(
    state: WorldState, color: Color | str | None, zone: SearchZone | str | None
) -> str:
    """TargetedSearch: select a cube (``current_color_pos``); the state remembers it."""
    cube = select_target(state, color, zone)
    state.selected = cube
    return cube


def scan(state: WorldState) -> None:
    """ScanSearchArea: refreshes the map; clears the transient target."""
    state.selected = None


def stacking_init(
    state: WorldState, order: list[Color | str] | str, target_loc: str | None = None
) -> None:
    """StackingInit: start a colour sequence (``color_order``, ``stack_index = 0``)."""
    items = [order] if isinstance(order, str) else list(order)
    if not items:
        raise SkillFailure(FailureReason.SEQUENCE_INVALID, "stack_color_order is empty")
    try:
        colors = [parse_color(c) if isinstance(c, str) else c for c in items]
    except (WorldError, SceneError) as exc:
        raise SkillFailure(FailureReason.SEQUENCE_INVALID, str(exc)) from None
    if target_loc is not None:
        resolve_destination_name(target_loc)  # validates the name
    state.color_order = colors
    state.stack_index = 0
    state.stack_target_loc = target_loc
    state.selected = None


def stacking_advance(state: WorldState) -> None:
    """StackingAdvance: move the sequence pointer to the next colour."""
    if state.color_order is None:
        raise SkillFailure(
            FailureReason.SEQUENCE_INVALID, "StackingAdvance needs a StackingInit first"
        )
    state.stack_index += 1


def pick(state: WorldState) -> str:
    """PickUpCube: lift the selected cube; it must be exposed and the tool empty."""
    if state.held is not None:
        raise SkillFailure(
            FailureReason.PICK_FAILED, f"the tool already holds {state.held}; place it first"
        )
    if state.selected is None:
        raise SkillFailure(
            FailureReason.PICK_FAILED, "no cube is selected: a TargetedSearch must come first"
        )
    pile = state.pile_of(state.selected)
    if pile is None or pile.top != state.selected:
        raise SkillFailure(
            FailureReason.PICK_FAILED, f"{state.selected} is covered and cannot be picked"
        )
    pile.cubes.pop()
    if not pile.cubes and not isinstance(pile.location, Plate):
        state.piles.remove(pile)
    state.held, state.held_from = state.selected, pile.location
    state.selected = None
    return state.held


@dataclass(frozen=True)
class Destination:
    """Where a PlaceCube will put the held cube."""

    location: Location
    xy: tuple[float, float]
    level: int
    """Stack level the cube will have (0 = on the plate or the table)."""
    on_cube: str | None = None
    """The cube it is put on, for ``<colour> cube``."""


_FIXED_TARGETS = ("random", "sort_planes")


def resolve_destination_name(target_loc: str) -> str:
    """Normalise a ``target_loc`` value; raises listing what is allowed."""
    key = " ".join(str(target_loc).strip().lower().split())
    if key in _FIXED_TARGETS:
        return key
    m = _COLOR_CUBE.match(key)
    if m and m.group(1) in {c.value for c in Color}:
        return key
    try:
        loc = parse_location(key)
    except (WorldError, SceneError):
        loc = None
    if isinstance(loc, Plate | Zone):
        return loc.value
    allowed = (
        [p.value for p in Plate]
        + [z.value for z in Zone]
        + [f"{c.value} cube" for c in Color]
        + list(_FIXED_TARGETS)
    )
    raise SkillFailure(
        FailureReason.PLACE_INVALID,
        f"unknown target_loc {target_loc!r}; allowed: {choices(allowed)}",
    )


def resolve_destination(state: WorldState, target_loc: str | None) -> Destination:
    """Where PlaceCube(target_loc) would put the held cube; raises when it cannot."""
    if state.held is None:
        raise SkillFailure(
            FailureReason.PLACE_INVALID, "nothing is held: a PickUpCube must come first"
        )
    if target_loc is None:
        if state.stack_target_loc is None:
            raise SkillFailure(
                FailureReason.PLACE_INVALID,
                "PlaceCube has no target_loc and no StackingInit target_loc is active",
            )
        target_loc = state.stack_target_loc
    key = resolve_destination_name(target_loc)
    if key == "sort_planes":
        key = plate_for(state.color_of(state.held)).value
    if key == "random" or key in _ZONE_NAMES:
        # a zone name is a free spot in that zone, drawn like 'random' (same counter)
        rng = random.Random(f"{state.seed}:random:{state.random_placements}")
        zones = tuple(Zone) if key == "random" else (Zone(key),)
        try:
            zone, xy = random_free_spot(rng, state.occupied_xy(), state.layout, zones)
        except (WorldError, SceneError) as exc:
            message = str(exc) if key == "random" else f"no free spot is left in the {key} zone"
            raise SkillFailure(FailureReason.PLACE_INVALID, message) from None
        return Destination(zone, xy, 0)
    m = _COLOR_CUBE.match(key)
    if m:
        color = Color(m.group(1))
        candidates = [(c, p) for c, p in state.exposed() if state.color_of(c) == color]
        if not candidates:
            raise SkillFailure(
                FailureReason.PLACE_INVALID,
                f"target_loc {key!r}: no {color.value} cube is exposed to put the held cube on",
            )
        cube, pile = _ranked(state, candidates)[0]
        if len(pile.cubes) >= MAX_STACK_HEIGHT:
            raise SkillFailure(
                FailureReason.PLACE_INVALID,
                f"the stack under {cube} is full ({MAX_STACK_HEIGHT} cubes)",
            )
        return Destination(pile.location, pile.xy, len(pile.cubes), on_cube=cube)
    plate = Plate(key)
    pile = state.plate_pile(plate)
    height = len(pile.cubes) if pile else 0
    if height >= MAX_STACK_HEIGHT:
        raise SkillFailure(
            FailureReason.PLACE_INVALID,
            f"the {plate.value} stack is full ({MAX_STACK_HEIGHT} cubes)",
        )
    return Destination(plate, pile.xy if pile else state.layout.center_of(plate), height)


def place(state: WorldState, target_loc: str | None) -> Destination:
    """PlaceCube: put the held cube at its destination and record the move."""
    dest = resolve_destination(state, target_loc)
    cube = state.held
    assert cube is not None
    if dest.on_cube is not None:
        pile = state.pile_of(dest.on_cube)
    elif isinstance(dest.location, Plate):
        pile = state.plate_pile(dest.location)
        if pile is None:
            pile = Pile(dest.location, dest.xy)
            state.piles.append(pile)
    else:
        pile = Pile(dest.location, dest.xy)
        state.piles.append(pile)
        state.random_placements += 1
    assert pile is not None
    pile.cubes.append(cube)
    if state.held_from != dest.location:
        state.moves.append(Move(cube, state.color_of(cube), state.held_from, dest.location))
    state.held, state.held_from, state.selected = None, None, None
    return dest


def apply_step(state: WorldState, step: dict) -> str | Destination | None:
    """Apply one plan step (``{"behaviour": name, ...params}``) to the state.

    Parameters are assumed structurally valid (the registry schema is checked
    first); semantic problems raise :class:`SkillFailure`.
    """
    name = step.get("behaviour")
    if name == "ScanSearchArea":
        scan(state)
        return None
    if name == "StackingInit":
        stacking_init(state, step.get("stack_color_order"), step.get("target_loc"))
        return None
    if name == "StackingAdvance":
        stacking_advance(state)
        return None
    if name == "TargetedSearch":
        return targeted_search(state, step.get("target_color"), step.get("zone"))
    if name == "PickUpCube":
        return pick(state)
    if name == "PlaceCube":
        return place(state, step.get("target_loc"))
    raise SkillFailure(FailureReason.INVALID_PLAN, f"unknown behaviour {name!r}")
