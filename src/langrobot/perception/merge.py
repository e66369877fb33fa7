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
from collections.abc import Mapping
from dataclasses import dataclass

from langrobot.errors import PerceptionError
from langrobot.perception.observe import Observation, SeenCube
from langrobot.world.layout import CellLayout
from langrobot.world.locations import Color, Plate
from langrobot.world.state import Cube, Pile, WorldState

MATCH_RADIUS = 0.05
"""Largest distance (m) between a remembered surface pile and a seen top for them to match."""


@dataclass
class DraftPile:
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
    cubes: Mapping[str, Cube],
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
    """The merged world state and the list of disagreements with the memory.

    The rules above, as steps: the tops are matched to remembered piles
    (:func:`_match`, rule 1), a pile is drafted under each top
    (:func:`draft_piles`, rules 1 to 3 and 6), remembered piles not seen are
    dropped or kept (:func:`unseen_piles`, rule 4), the tops that need an id
    get one (:func:`name_tops`, rule 5), and the piles are assembled
    (:func:`assemble_piles`). The notes keep that order.
    """
    mem = memory if memory is not None else WorldState(cubes={}, piles=[], layout=layout)
    cubes: dict[str, Cube] = dict(mem.cubes)
    remembered = [p for p in mem.piles if p.cubes]
    matches = _match(observation.cubes, remembered, layout)
    drafts, gone, notes = draft_piles(observation.cubes, matches, cubes)
    kept, unseen, unseen_notes = unseen_piles(observation, remembered, matches, layout)
    gone += unseen
    notes += unseen_notes
    notes += name_tops(drafts, kept, gone, cubes, mem, report=memory is not None)
    state = mem.copy()
    state.cubes = cubes
    state.piles = assemble_piles(drafts, kept, observation)
    state.layout = layout
    state.selected = None
    return state, notes


def draft_piles(
    seen: list[SeenCube], matches: dict[int, Pile], cubes: Mapping[str, Cube]
) -> tuple[list[DraftPile], list[str], list[str]]:
    """A draft pile under each seen top (rules 1 to 3 and 6), the remembered cubes gone, the notes.

    Raises :class:`PerceptionError` for a pile taller than the memory can explain.
    """
    drafts: list[DraftPile] = []
    gone: list[str] = []
    notes: list[str] = []
    for i, top in enumerate(seen):
        pile = matches.get(i)
        if pile is None:
            if _lower_face_of_matched(top, i, matches, seen, cubes):
                notes.append(
                    f"{top.location.value}: the {top.color.value} top of a stack of {top.height} "
                    f"at {_fmt_xy(top.position[:2])} is the partly covered cube under the "
                    "stack's top"
                )
            else:
                drafts.append(_new_pile(top))
            continue
        draft, lost, top_notes = _matched_pile(top, pile, cubes)
        drafts.append(draft)
        gone.extend(lost)
        notes.extend(top_notes)
    return drafts, gone, notes


def _new_pile(top: SeenCube) -> DraftPile:
    """The draft of a top no remembered pile matches: a single cube (rule 6 refuses more)."""
    if top.height > 1:
        raise PerceptionError(
            f"{top.location.value}: saw a {top.color.value} cube on top of a stack of "
            f"{top.height} at {_fmt_xy(top.position[:2])}, but the memory has no pile there, "
            f"so the {top.height - 1} cube(s) under it are unknown; start from a memory "
            "seeded with the scene file's stacks"
        )
    return DraftPile(top, [], None)


def _matched_pile(
    top: SeenCube, pile: Pile, cubes: Mapping[str, Cube]
) -> tuple[DraftPile, list[str], list[str]]:
    """The draft of a top matched to ``pile`` (rules 2 and 3), the cubes it lost, the notes."""
    where = top.location.value
    known = list(pile.cubes)
    n = top.height
    if n > len(known) + 1:
        raise PerceptionError(
            f"{where}: saw a stack of {n} but the memory knows only {len(known)} cube(s) "
            f"there ({', '.join(known)}); the {n - 1 - len(known)} cube(s) between are unknown"
        )
    below = known[: n - 1]
    candidate = known[n - 1] if n <= len(known) else None
    notes: list[str] = []
    if candidate is not None and cubes[candidate].color == top.color:
        draft = DraftPile(top, below, candidate)
        lost = known[n:]
    else:
        draft = DraftPile(top, below, None)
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
    return draft, lost, notes


def unseen_piles(
    observation: Observation,
    remembered: list[Pile],
    matches: dict[int, Pile],
    layout: CellLayout,
) -> tuple[list[Pile], list[str], list[str]]:
    """Rule 4: the remembered piles no top matched that are kept (hidden), the cubes gone, the notes."""
    matched = {id(p) for p in matches.values()}
    kept: list[Pile] = []
    gone: list[str] = []
    notes: list[str] = []
    for pile in remembered:
        if id(pile) in matched:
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
    return kept, gone, notes


def name_tops(
    drafts: list[DraftPile],
    kept: list[Pile],
    gone: list[str],
    cubes: dict[str, Cube],
    mem: WorldState,
    *,
    report: bool,
) -> list[str]:
    """Rule 5: give each draft without a top id one (a new cube goes into ``cubes``); the notes.

    ``report`` False (no memory to disagree with) names the cubes without notes.
    """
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
    notes: list[str] = []
    for d in drafts:
        if d.top is not None:
            continue
        col = d.seen.color
        reuse = next((c for c in pool if cubes[c].color == col), None)
        where = d.seen.location.value
        if reuse is not None:
            pool.remove(reuse)
            d.top = reuse
            note = f"{where}: the {col.value} cube seen on top is taken to be {reuse}"
        else:
            next_number[col] += 1
            d.top = f"{col.value}-{next_number[col]}"
            cubes[d.top] = Cube(d.top, col)
            note = (
                f"{where}: saw a {col.value} cube at {_fmt_xy(d.seen.position[:2])} "
                f"the memory did not have; named {d.top}"
            )
        if report:
            notes.append(note)
    return notes


def assemble_piles(
    drafts: list[DraftPile], kept: list[Pile], observation: Observation
) -> list[Pile]:
    """The merged piles: the drafted ones, the hidden ones kept, and an empty pile per bare plate."""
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
    return piles
