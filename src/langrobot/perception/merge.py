"""The persistent scene map: merge what the camera sees with what the memory knows.

The camera sees only the top of each pile. The memory (the previous scene map,
or the scene file's content before the first scan) knows what lies underneath.
Rules, in order:

1. Each visible top is matched to a remembered pile: on a plate, the plate's
   pile (the top whose height is nearest the pile's first, so a cube fallen
   beside a stack does not take its place); on the surface, the nearest
   remembered pile within :data:`MATCH_RADIUS` (greedy, closest pairs first).
   A lower top on a plate whose pile is matched, of the colour the memory has
   at that level, is the uncovered part of that cube (the one above sits off
   centre): it is noted and adds nothing.
2. Remembered cubes under a visible top keep their place and their ids; the
   pile's position becomes the perceived one.
3. What can be seen wins: the pile's height is the measured one and its top has
   the seen colour. A remembered top of the same colour at that level keeps its
   id; otherwise the disagreement is reported, remembered cubes above the seen
   height are taken to be gone, and the seen top gets an id (rule 5).
4. Remembered piles with no visible top are gone, unless something hides the
   spot from the camera (the arm above it): then they are kept as remembered.
   Both cases are reported.
5. A seen top that needs an id takes the id of a cube of its colour the memory
   knows but that is not in any pile any more (lowest id first), else a new id
   ``<colour>-<n>`` after the highest number of that colour. With no memory,
   ids are handed out in observation order: locations in ``ALL_LOCATIONS``
   order (plates first), then nearest to the robot base.
6. A pile seen taller than the memory can explain (more than one unknown cube
   under the top, or any cube under a top the memory has no pile for) is refused
   with :class:`PerceptionError`: perception never invents the colour of a cube
   it cannot see. Seed the memory from the scene file (``WorldState.from_scene``).

The tool's state (``held``) and the sequence bookkeeping are the memory's: the
camera does not see the suction cup.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from langrobot.errors import PerceptionError
from langrobot.perception.observe import Observation, SeenCube
from langrobot.world.layout import CellLayout
from langrobot.world.locations import Color, Plate
from langrobot.world.state import Cube, Pile, WorldState

MATCH_RADIUS = 0.05
"""Largest distance (m) between a remembered surface pile and a seen top for them to match."""


@dataclass
class _Draft:
    """A pile being rebuilt: the seen top, the remembered cubes kept under it, its top's id."""

    seen: SeenCube
    below: list[str]
    top: str | None


def _id_number(cube_id: str) -> int:
    tail = cube_id.rsplit("-", 1)[-1]
    return int(tail) if tail.isdigit() else 0


def _id_key(cube_id: str) -> tuple[str, int, str]:
    return (cube_id.rsplit("-", 1)[0], _id_number(cube_id), cube_id)


def _fmt_xy(xy: tuple[float, float]) -> str:
    return f"({xy[0]:.3f}, {xy[1]:.3f})"


def _match(seen: list[SeenCube], piles: list[Pile], layout: CellLayout) -> dict[int, Pile]:
    """Seen-top index -> remembered pile, closest pairs first.

    On a plate (which holds one pile) the seen top whose height is nearest the
    remembered pile's goes first, then the nearest: a cube fallen beside a stack
    must not take the stack's place in the memory.
    """
    pairs: list[tuple[tuple[int, float], int, int]] = []
    for i, top in enumerate(seen):
        for j, pile in enumerate(piles):
            dist = math.hypot(top.position[0] - pile.xy[0], top.position[1] - pile.xy[1])
            same_plate = isinstance(pile.location, Plate) and pile.location == top.location
            radius = layout.plate_size / 2 if same_plate else MATCH_RADIUS
            gap = abs(top.height - len(pile.cubes)) if same_plate else 0
            if dist <= radius:
                pairs.append(((gap, dist), i, j))
    pairs.sort()
    out: dict[int, Pile] = {}
    used: set[int] = set()
    for _, i, j in pairs:
        if i in out or j in used:
            continue
        out[i] = piles[j]
        used.add(j)
    return out


def _lower_face_of_matched(
    top: SeenCube,
    index: int,
    matches: dict[int, Pile],
    seen: list[SeenCube],
    cubes: dict[str, Cube],
) -> bool:
    """Whether an unmatched top on a plate is the uncovered part of a lower cube of the plate's
    matched pile (a cube put down off-centre leaves part of the one below in view)."""
    if not isinstance(top.location, Plate):
        return False
    for j, pile in matches.items():
        if j == index or pile.location != top.location:
            continue
        upper = seen[j]
        if top.height < upper.height and top.height <= len(pile.cubes):
            return cubes[pile.cubes[top.height - 1]].color == top.color
    return False


def merge(
    observation: Observation, memory: WorldState | None, layout: CellLayout
) -> tuple[WorldState, list[str]]:
    """The merged world state and the list of disagreements with the memory."""
    mem = memory if memory is not None else WorldState(cubes={}, piles=[], layout=layout)
    cubes: dict[str, Cube] = dict(mem.cubes)
    notes: list[str] = []
    remembered = [p for p in mem.piles if p.cubes]
    matches = _match(observation.cubes, remembered, layout)
    matched_piles = {id(p) for p in matches.values()}
    gone: list[str] = []

    drafts: list[_Draft] = []
    for i, top in enumerate(observation.cubes):
        where = top.location.value
        pile = matches.get(i)
        if pile is None and _lower_face_of_matched(top, i, matches, observation.cubes, cubes):
            notes.append(
                f"{where}: the {top.color.value} top of a stack of {top.height} at "
                f"{_fmt_xy(top.position[:2])} is the partly covered cube under the stack's top"
            )
            continue
        if pile is None:
            if top.height > 1:
                raise PerceptionError(
                    f"{where}: saw a {top.color.value} cube on top of a stack of {top.height} "
                    f"at {_fmt_xy(top.position[:2])}, but the memory has no pile there, so the "
                    f"{top.height - 1} cube(s) under it are unknown; start from a memory seeded "
                    "with the scene file's stacks"
                )
            drafts.append(_Draft(top, [], None))
            continue
        known = list(pile.cubes)
        n = top.height
        if n > len(known) + 1:
            raise PerceptionError(
                f"{where}: saw a stack of {n} but the memory knows only {len(known)} cube(s) "
                f"there ({', '.join(known)}); the {n - 1 - len(known)} cube(s) between are unknown"
            )
        below = known[: n - 1]
        candidate = known[n - 1] if n <= len(known) else None
        if candidate is not None and cubes[candidate].color == top.color:
            drafts.append(_Draft(top, below, candidate))
            lost = known[n:]
        else:
            drafts.append(_Draft(top, below, None))
            lost = known[n - 1 :]
            if candidate is not None:
                notes.append(
                    f"{where}: remembered top {candidate} ({cubes[candidate].color.value}) "
                    f"but saw a {top.color.value} cube on top of a stack of {n}"
                )
            else:
                notes.append(
                    f"{where}: remembered a stack of {len(known)} but saw a "
                    f"{top.color.value} cube on top of a stack of {n}"
                )
        if len(known) > n:
            notes.append(
                f"{where}: remembered a stack of {len(known)} ({', '.join(known)}), saw a "
                f"stack of {n}: {', '.join(known[n:])} not seen"
            )
        gone.extend(lost)

    kept: list[Pile] = []
    for pile in remembered:
        if id(pile) in matched_piles:
            continue
        top_z = layout.support_z(pile.location) + len(pile.cubes) * layout.cube_size
        if observation.hidden((pile.xy[0], pile.xy[1], top_z), layout.cube_size / 2):
            notes.append(
                f"{pile.location.value}: {', '.join(pile.cubes)} at {_fmt_xy(pile.xy)} "
                "hidden from the camera; kept as remembered"
            )
            kept.append(Pile(pile.location, pile.xy, list(pile.cubes)))
        else:
            notes.append(
                f"{pile.location.value}: remembered {', '.join(pile.cubes)} at "
                f"{_fmt_xy(pile.xy)}, not seen"
            )
            gone.extend(pile.cubes)

    # rule 5: ids for the tops that need one
    placed = {c for d in drafts for c in [*d.below, d.top] if c is not None}
    placed.update(c for p in kept for c in p.cubes)
    pool = sorted(
        (
            c
            for c in cubes
            if c not in placed and c != mem.held and (c in gone or mem.pile_of(c) is None)
        ),
        key=_id_key,
    )
    next_number = {col: 0 for col in Color}
    for cid, cube in cubes.items():
        next_number[cube.color] = max(next_number[cube.color], _id_number(cid))
    for d in drafts:
        if d.top is not None:
            continue
        col = d.seen.color
        reuse = next((c for c in pool if cubes[c].color == col), None)
        where = d.seen.location.value
        if reuse is not None:
            pool.remove(reuse)
            d.top = reuse
            if memory is not None:
                notes.append(f"{where}: the {col.value} cube seen on top is taken to be {reuse}")
        else:
            next_number[col] += 1
            d.top = f"{col.value}-{next_number[col]}"
            cubes[d.top] = Cube(d.top, col)
            if memory is not None:
                notes.append(
                    f"{where}: saw a {col.value} cube at {_fmt_xy(d.seen.position[:2])} "
                    f"the memory did not have; named {d.top}"
                )

    piles: list[Pile] = []
    for d in drafts:
        assert d.top is not None
        piles.append(
            Pile(d.seen.location, (d.seen.position[0], d.seen.position[1]), [*d.below, d.top])
        )
    piles.extend(kept)
    for seen_plate in observation.plates:
        if not any(p.location == seen_plate.plate for p in piles):
            piles.append(Pile(seen_plate.plate, seen_plate.position[:2], []))

    state = mem.copy()
    state.cubes = cubes
    state.piles = piles
    state.layout = layout
    state.selected = None
    return state, notes
