"""What the check after a place decides with: which piles it looks at, what fell, what it says.

Pure functions of the memory world state (no cell, no blackboard), so each can
be read and tested on its own; :mod:`langrobot.skills.place_cube` calls them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from langrobot.skills.context import RecoveryPolicy
from langrobot.world.locations import Color, Location, Plate, is_plate
from langrobot.world.state import Pile, WorldState

PROBE_CLEARANCE = 0.05
"""The sensor check holds the cup this far (m) above where the placed cube's top must be."""
PROBE_TOLERANCE = 0.02
"""The sensor must read the probe clearance within this (m); a missing cube reads 5 cm more."""
CHECK_RADIUS = 0.06
"""A surface pile counts as the destination when perceived this close (m) to the place point."""
FALL_RADIUS = 0.30
"""A rebuild looks for fallen cubes this close (m) to the place point."""


@dataclass
class PlaceCheck:
    """What the check after one place looks for, and what the probe read."""

    cube: str
    """The cube that was placed."""
    location: Location
    """Where it was placed."""
    xy: tuple[float, float]
    """The place point (after a rebuild: where the fallen cube was put back)."""
    expected: list[str]
    """The destination pile's colours by the world model, bottom -> top."""
    sensor: float | None = None
    """The proximity sensor's reading at the probe (None: no reading)."""
    pick_failed: str | None = None
    """Why a rebuild's pick failed, when the check runs again after one (no probe then)."""


@dataclass(frozen=True)
class Sight:
    """What the check saw at the destination, by the sensor and by the fresh scan."""

    main: Pile | None
    """The perceived pile that best matches the expected one."""
    others: list[Pile]
    """Other piles on the destination plate (a plate holds one)."""
    actual: list[str]
    """The colours of ``main``, bottom -> top."""
    sensor_ok: bool
    camera_ok: bool

    @property
    def ok(self) -> bool:
        """Both the sensor and the camera agree with the world model."""
        return self.sensor_ok and self.camera_ok


def sight(state: WorldState, check: PlaceCheck, *, after_failed_pick: bool) -> Sight:
    """Compare the sensor reading and the scanned piles with what ``check`` expects.

    After a rebuild's failed pick there is no probe: the camera alone decides.
    """
    expected = check.expected
    main, others = destination_piles(state, check.location, check.xy, expected)
    actual = [state.color_of(c).value for c in main.cubes] if main else []
    reading = check.sensor
    sensor_ok = reading is not None and abs(reading - PROBE_CLEARANCE) <= PROBE_TOLERANCE
    camera_ok = actual == expected and not others
    if after_failed_pick and camera_ok:
        sensor_ok = True
    return Sight(main, others, actual, sensor_ok, camera_ok)


def rebuild_refusal(
    what: str, seen: Sight, expected: list[str], rebuilds: int, policy: RecoveryPolicy
) -> str | None:
    """Why a failed check cannot be mended by putting fallen cubes back (None: it can).

    ``what`` is :func:`describe_check`'s sentence; a refusal starts with it.
    """
    actual = seen.actual
    if not policy.enabled:
        return what
    if actual != expected[: len(actual)]:
        return f"{what}; a wrong cube is in the pile"
    if not expected[len(actual) :]:
        return what
    if rebuilds >= policy.place_rebuilds:
        return f"{what}; {rebuilds} cube(s) were put back already"
    return None


def destination_piles(
    state: WorldState, loc: Location, xy: tuple[float, float], expected: list[str]
) -> tuple[Pile | None, list[Pile]]:
    """The pile a place built (the best match to ``expected``) and, on a plate, the others there.

    On a plate every non-empty pile counts; on the surface only those perceived
    within :data:`CHECK_RADIUS` of the place point.
    """
    plate = isinstance(loc, Plate)
    piles = [
        p
        for p in state.piles
        if p.location == loc
        and p.cubes
        and (plate or math.dist(p.xy, xy) <= CHECK_RADIUS + state.layout.cube_size)
    ]
    if not piles:
        return None, []

    def score(p: Pile) -> tuple[int, int, float]:
        colors = [state.color_of(c).value for c in p.cubes]
        prefix = 0
        while prefix < min(len(colors), len(expected)) and colors[prefix] == expected[prefix]:
            prefix += 1
        return (prefix, len(colors), -math.dist(p.xy, xy))

    main = max(piles, key=score)
    return main, ([p for p in piles if p is not main] if plate else [])


def describe_check(
    loc: Location,
    expected: list[str],
    actual: list[str],
    others: list[Pile],
    state: WorldState,
    reading: float | None,
    sensor_ok: bool,
) -> str:
    """One sentence: what the check after a place expected and what it saw."""

    def pile(colors: list[str]) -> str:
        return "[" + ", ".join(colors) + "]" if colors else "nothing"

    parts = [f"after the place the camera sees {pile(actual)} at {loc.value}"]
    parts[0] += f" where the world model has {pile(expected)}"
    for p in others:
        parts.append(f"{pile([state.color_of(c).value for c in p.cubes])} beside it")
    if not sensor_ok:
        seen = "nothing" if reading is None else f"{reading * 1000:.0f} mm"
        parts.append(
            f"the proximity sensor read {seen} where the top should be "
            f"{PROBE_CLEARANCE * 1000:.0f} mm away"
        )
    return "; ".join(parts)


def find_fallen(
    state: WorldState,
    color: Color,
    before: list[tuple[tuple[float, float], str | None, int]],
    known: set[str],
    exclude: Pile | None,
    near: tuple[float, float],
) -> tuple[str, Pile] | None:
    """An exposed cube of ``color`` that fell near ``near`` since the place started.

    Never one the plan did not touch: it must be new to the memory, lie on a
    second pile of the destination's plate (a plate holds one pile), or lie on a
    pile that was not there (or had another top or height) before, within
    :data:`FALL_RADIUS` of the place point; the nearest such cube is taken.
    """
    tol = state.layout.cube_size * 0.8
    dest_plate = exclude.location if exclude is not None and is_plate(exclude.location) else None
    candidates = []
    for cube, pile in state.exposed():
        if pile is exclude or state.color_of(cube) != color:
            continue
        if math.dist(pile.xy, near) > FALL_RADIUS:
            continue
        same = [
            top
            for xy, top, height in before
            if math.dist(xy, pile.xy) < tol and height == len(pile.cubes)
        ]
        beside = dest_plate is not None and pile.location == dest_plate
        if beside or cube not in known or cube not in same:
            candidates.append((cube, pile))
    if not candidates:
        return None
    candidates.sort(key=lambda cp: (cp[0] in known, math.dist(cp[1].xy, near), cp[0]))
    return candidates[0]


def find_dropped(
    state: WorldState,
    held: str,
    color: Color,
    before: list[tuple[tuple[float, float], str | None]],
    known: set[str],
) -> tuple[str, Pile] | None:
    """The exposed cube of ``color`` that appeared since the drop (not one the plan did not ask for).

    A candidate is the held cube itself (if perception identified it), or a cube
    of the same colour that is new to the memory or lies on a pile that was not
    there (or had another top) before the drop.
    """
    tol = state.layout.cube_size * 0.8
    candidates = []
    for cube, pile in state.exposed():
        if state.color_of(cube) != color:
            continue
        if cube == held or cube not in known:
            candidates.append((cube, pile))
            continue
        same = [top for xy, top in before if math.dist(xy, pile.xy) < tol]
        if not same or cube not in same:
            candidates.append((cube, pile))
    if not candidates:
        return None
    candidates.sort(key=lambda cp: (cp[0] != held, cp[0] in known, cp[0]))
    return candidates[0]


def adopt_dropped(state: WorldState, held: str, cube: str, pile: Pile) -> None:
    """Make the memory say the dropped cube ``held`` rests on ``pile`` and is selected."""
    if cube != held:
        pile.cubes[pile.cubes.index(cube)] = held
        if cube not in {c for p in state.piles for c in p.cubes}:
            state.cubes = {k: v for k, v in state.cubes.items() if k != cube}  # a new map
    state.held = None
    state.selected = held
