"""Ground truth by physical support: which cube rests on which, on which plate.

A pure function of the cube poses and the table geometry (no MuJoCo), so the
rules can be read and tested on their own. A cube *rests* on something when it
is flat (tilted at most :data:`TILT_LIMIT_DEG`), its bottom face is at that
surface's height (within :data:`HEIGHT_TOLERANCE`) and, on a cube, its centre
lies over that cube's top face. Then:

- a plate holds one stack: the tallest chain of cubes that starts on the plate
  inside its footprint (ties: the one nearest the plate centre); any other
  cube on the plate is loose ("on the red plane beside its stack");
- a zone holds every chain that starts on the table inside its grid cell;
- every other cube is loose, with the reason: tilted, on the floor, off the
  grid, on the table beside a plate, leaning or bridged, on a loose cube.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np

from langrobot.cell.interface import CellTruth, CubeTruth, LooseCube
from langrobot.world.layout import CellLayout
from langrobot.world.locations import ALL_LOCATIONS, Plate

TILT_LIMIT_DEG = 10.0
"""A cube tilted more than this does not rest flat (and is loose)."""
HEIGHT_TOLERANCE = 0.005
"""Bottom face to supporting surface, at most (m)."""
OVER_FRACTION = 0.5
"""A cube rests on another when its centre is within this many cube sizes of the
other's centre along x and along y (its centre of mass over the top face)."""

OFF_TABLE = "off_table"
"""``LooseCube.where`` of a cube whose centre is not over the grid."""

Pose = tuple[np.ndarray, np.ndarray]


def tilt_deg(quat: np.ndarray) -> float:
    """Angle (deg) between the world's vertical and the nearest axis of a body (w, x, y, z quaternion)."""
    w, x, y, z = (float(v) for v in quat)
    n = math.sqrt(w * w + x * x + y * y + z * z) or 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    # third row of the rotation matrix: the world z component of each body axis
    row = (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
    c = min(1.0, max(abs(v) for v in row))
    return math.degrees(math.acos(c))


def support_truth(
    poses: Mapping[str, Pose],
    colors: Mapping[str, str],
    held: str | None,
    layout: CellLayout,
) -> CellTruth:
    """The :class:`CellTruth` of cubes at ``poses`` (id -> (position, quaternion)).

    ``held`` is the cube on the suction cup (excluded from every pile). The
    order of ``poses`` is the order of :attr:`CellTruth.cubes`. The steps, each
    a function of its own: what every cube rests on (:func:`rests`), the
    chains of cubes on cubes (:class:`Chains`, :func:`piles`), the piles that
    make each location's stack (:func:`stacks`), and the records
    (:func:`cell_truth`).
    """
    pos = {cid: np.asarray(p, dtype=float) for cid, (p, _q) in poses.items()}
    tilt = {cid: tilt_deg(q) for cid, (_p, q) in poses.items()}
    ids = [cid for cid in poses if cid != held]
    rest = rests(ids, pos, tilt, layout)
    chains = Chains(rest.base, rest.below)
    chain_piles, unplaced = piles(ids, rest, chains)
    by_location, beside = stacks(chain_piles, rest.base, pos, list(poses), layout)
    loose_reason = {**rest.loose, **unplaced, **beside}
    return cell_truth(poses, pos, tilt, colors, held, layout, by_location, chains, loose_reason)


@dataclass(frozen=True)
class Rests:
    """What every cube (but the held one) rests on directly, or why it rests on nothing."""

    base: dict[str, str]
    """Cube -> the location (plate or zone name) it stands on."""
    below: dict[str, str]
    """Cube -> the cube it stands on."""
    loose: dict[str, str]
    """Cube -> why it rests flat on neither."""


def rests(
    ids: list[str],
    pos: Mapping[str, np.ndarray],
    tilt: Mapping[str, float],
    layout: CellLayout,
) -> Rests:
    """:func:`rest_of` for each of ``ids``, gathered."""
    found = Rests(base={}, below={}, loose={})
    for cid in ids:
        kind, value = rest_of(cid, ids, pos, tilt, layout)
        if kind == "location":
            found.base[cid] = value
        elif kind == "cube":
            found.below[cid] = value
        else:
            found.loose[cid] = value
    return found


def rest_of(
    cid: str,
    ids: list[str],
    pos: Mapping[str, np.ndarray],
    tilt: Mapping[str, float],
    layout: CellLayout,
) -> tuple[Literal["location", "cube", "loose"], str]:
    """What cube ``cid`` rests on: ``("location", name)``, ``("cube", id)`` or ``("loose", why)``."""
    size = layout.cube_size
    x, y, z = pos[cid]
    bottom = z - size / 2
    cell = layout.location_at(x, y)
    if z < layout.table_top_z:
        return "loose", "on the floor"
    if tilt[cid] > TILT_LIMIT_DEG:
        return "loose", f"tilted {tilt[cid]:.0f} deg"
    plate = cell if isinstance(cell, Plate) else None
    plate_z = layout.table_top_z + layout.plate_thickness
    on_plate = plate is not None and _in_footprint(x, y, plate, layout)
    if on_plate and abs(bottom - plate_z) <= HEIGHT_TOLERANCE:
        return "location", plate.value
    if abs(bottom - layout.table_top_z) <= HEIGHT_TOLERANCE:
        if cell is None:
            return "loose", "on the table off the grid"
        if plate is not None:
            return "loose", f"on the table beside the {plate.value}"
        return "location", cell.value
    support = _cube_below(cid, ids, pos, tilt, size)
    if support is not None:
        return "cube", support
    where = cell.value if cell is not None else "the grid"
    return "loose", (
        f"not resting flat on a plate, the table or a cube over {where} (leaning or bridged)"
    )


class Chains:
    """Chains of cubes on cubes: where a chain's bottom rests, and each cube's level in it."""

    def __init__(self, base: Mapping[str, str], below: Mapping[str, str]) -> None:
        self.base = base
        self.below = below
        self._root: dict[str, str | None] = {}
        self._level: dict[str, int] = {}

    def root(self, cid: str, seen: frozenset[str] = frozenset()) -> str | None:
        """The bottom cube of ``cid``'s chain, when that rests on a location (None: it does not)."""
        if cid in self._root:
            return self._root[cid]
        if cid in self.base:
            r: str | None = cid
        elif cid in self.below and self.below[cid] not in seen:
            r = self.root(self.below[cid], seen | {cid})
        else:
            r = None
        self._root[cid] = r
        return r

    def level(self, cid: str) -> int:
        """How many cubes are below ``cid`` in its chain (0: it stands on a location)."""
        if cid not in self._level:
            self._level[cid] = 0 if cid in self.base else self.level(self.below[cid]) + 1
        return self._level[cid]


def piles(
    ids: list[str], rest: Rests, chains: Chains
) -> tuple[dict[str, list[str]], dict[str, str]]:
    """Each chain's bottom cube -> its pile bottom -> top, and the cubes on no pile (with why).

    A cube whose chain ends on a loose cube is on no pile; so is a cube beside
    the pile where two cubes rest on one (:func:`one_pile`).
    """
    chain_of: dict[str, list[str]] = {}
    loose: dict[str, str] = {}
    for cid in ids:
        if cid in rest.loose:
            continue
        r = chains.root(cid)
        if r is None:
            loose[cid] = f"rests on {_loose_root(cid, rest.below)}, which is not placed"
            continue
        chain_of.setdefault(r, []).append(cid)
    kept: dict[str, list[str]] = {}
    for r, chain in chain_of.items():
        kept[r], beside = one_pile(r, chain, chains)
        loose.update(beside)
    return kept, loose


def one_pile(r: str, chain: list[str], chains: Chains) -> tuple[list[str], dict[str, str]]:
    """The pile of the chain on bottom cube ``r``: one cube per level, and the ones beside it.

    Where two cubes rest on one, the first is kept and the other is loose.
    """
    ordered = sorted(chain, key=chains.level)
    kept = [ordered[0]]
    loose: dict[str, str] = {}
    for cid in ordered[1:]:
        if chains.below.get(cid) == kept[-1] and chains.level(cid) == len(kept):
            kept.append(cid)
        else:
            loose[cid] = f"beside the stack on {chains.below.get(cid, r)}"
    return kept, loose


def stacks(
    chain_piles: Mapping[str, list[str]],
    base: Mapping[str, str],
    pos: Mapping[str, np.ndarray],
    order: list[str],
    layout: CellLayout,
) -> tuple[dict[str, list[str]], dict[str, str]]:
    """Every location's cubes bottom -> top, and the cubes beside a plate's stack (with why).

    A zone holds all its piles, in ``order`` of their bottom cubes; a plate
    holds one (:func:`plate_stack`).
    """
    by_location: dict[str, list[str]] = {loc.value: [] for loc in ALL_LOCATIONS}
    roots_at: dict[str, list[str]] = {}
    for r in chain_piles:
        roots_at.setdefault(base[r], []).append(r)
    loose: dict[str, str] = {}
    for loc_name, roots in roots_at.items():
        loc = next(loc for loc in ALL_LOCATIONS if loc.value == loc_name)
        if isinstance(loc, Plate):
            by_location[loc_name], beside = plate_stack(loc, roots, chain_piles, pos, layout)
            loose.update(beside)
        else:
            for r in sorted(roots, key=order.index):
                by_location[loc_name].extend(chain_piles[r])
    return by_location, loose


def plate_stack(
    plate: Plate,
    roots: list[str],
    chain_piles: Mapping[str, list[str]],
    pos: Mapping[str, np.ndarray],
    layout: CellLayout,
) -> tuple[list[str], dict[str, str]]:
    """A plate's stack: its tallest pile (ties: nearest the plate's centre); the rest are loose."""
    cx, cy = layout.center_of(plate)
    ranked = sorted(
        roots, key=lambda r: (-len(chain_piles[r]), math.hypot(pos[r][0] - cx, pos[r][1] - cy))
    )
    loose = {
        cid: f"on the {plate.value} beside its stack" for r in ranked[1:] for cid in chain_piles[r]
    }
    return list(chain_piles[ranked[0]]), loose


def cell_truth(
    poses: Mapping[str, Pose],
    pos: Mapping[str, np.ndarray],
    tilt: Mapping[str, float],
    colors: Mapping[str, str],
    held: str | None,
    layout: CellLayout,
    by_location: Mapping[str, list[str]],
    chains: Chains,
    loose_reason: Mapping[str, str],
) -> CellTruth:
    """The records: every cube (in ``poses`` order), the stacks, the held cube, the loose cubes."""
    in_stack = {cid: loc for loc, cids in by_location.items() for cid in cids}
    cubes = []
    loose = []
    for cid in poses:
        p = tuple(round(float(v), 5) for v in pos[cid])
        loc = in_stack.get(cid)
        cubes.append(
            CubeTruth(
                id=cid,
                color=colors[cid],
                position=p,  # type: ignore[arg-type]
                tilt_deg=round(tilt[cid], 2),
                location=loc,
                level=chains.level(cid) if loc is not None else 0,
                on=chains.below.get(cid) if loc is not None else None,
            )
        )
        if cid != held and loc is None:
            cell = layout.location_at(float(p[0]), float(p[1]))
            loose.append(
                LooseCube(
                    id=cid,
                    color=colors[cid],
                    where=cell.value if cell is not None else OFF_TABLE,
                    position=p,  # type: ignore[arg-type]
                    reason=loose_reason.get(cid, "not placed"),
                )
            )
    return CellTruth(
        cubes=tuple(cubes),
        stacks={k: tuple(v) for k, v in by_location.items()},
        held=held,
        loose=tuple(loose),
    )


def _in_footprint(x: float, y: float, plate: Plate, layout: CellLayout) -> bool:
    cx, cy = layout.center_of(plate)
    half = layout.plate_size / 2
    return abs(x - cx) <= half and abs(y - cy) <= half


def _cube_below(
    cid: str,
    ids: list[str],
    pos: Mapping[str, np.ndarray],
    tilt: Mapping[str, float],
    size: float,
) -> str | None:
    """The flat cube whose top face ``cid`` rests on, if any."""
    x, y, z = pos[cid]
    best: tuple[float, str] | None = None
    for other in ids:
        if other == cid or tilt[other] > TILT_LIMIT_DEG:
            continue
        ox, oy, oz = pos[other]
        if abs((z - oz) - size) > HEIGHT_TOLERANCE:
            continue
        dx, dy = abs(x - ox), abs(y - oy)
        if max(dx, dy) > OVER_FRACTION * size:
            continue
        d = math.hypot(dx, dy)
        if best is None or d < best[0]:
            best = (d, other)
    return best[1] if best else None


def _loose_root(cid: str, below: Mapping[str, str]) -> str:
    seen = {cid}
    cur = cid
    while cur in below and below[cur] not in seen:
        cur = below[cur]
        seen.add(cur)
    return cur if cur != cid else "nothing"


__all__ = ["support_truth", "tilt_deg", "TILT_LIMIT_DEG", "HEIGHT_TOLERANCE", "OFF_TABLE"]
