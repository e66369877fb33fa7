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
    order of ``poses`` is the order of :attr:`CellTruth.cubes`.
    """
    size = layout.cube_size
    plate_z = layout.table_top_z + layout.plate_thickness
    pos = {cid: np.asarray(p, dtype=float) for cid, (p, _q) in poses.items()}
    tilt = {cid: tilt_deg(q) for cid, (_p, q) in poses.items()}
    ids = [cid for cid in poses if cid != held]

    base: dict[str, str] = {}  # cube -> location name it rests on directly
    below: dict[str, str] = {}  # cube -> cube it rests on
    loose_reason: dict[str, str] = {}
    for cid in ids:
        x, y, z = pos[cid]
        bottom = z - size / 2
        cell = layout.location_at(x, y)
        if z < layout.table_top_z:
            loose_reason[cid] = "on the floor"
            continue
        if tilt[cid] > TILT_LIMIT_DEG:
            loose_reason[cid] = f"tilted {tilt[cid]:.0f} deg"
            continue
        plate = cell if isinstance(cell, Plate) else None
        on_plate = plate is not None and _in_footprint(x, y, plate, layout)
        if on_plate and abs(bottom - plate_z) <= HEIGHT_TOLERANCE:
            base[cid] = plate.value
            continue
        if abs(bottom - layout.table_top_z) <= HEIGHT_TOLERANCE:
            if cell is None:
                loose_reason[cid] = "on the table off the grid"
            elif plate is not None:
                loose_reason[cid] = f"on the table beside the {plate.value}"
            else:
                base[cid] = cell.value
            continue
        support = _cube_below(cid, ids, pos, tilt, size)
        if support is not None:
            below[cid] = support
            continue
        where = cell.value if cell is not None else "the grid"
        loose_reason[cid] = (
            f"not resting flat on a plate, the table or a cube over {where} (leaning or bridged)"
        )

    # chains: a cube on a cube belongs where the bottom of its chain rests
    root: dict[str, str | None] = {}

    def chain_root(cid: str, seen: frozenset[str] = frozenset()) -> str | None:
        if cid in root:
            return root[cid]
        if cid in base:
            r: str | None = cid
        elif cid in below and below[cid] not in seen:
            r = chain_root(below[cid], seen | {cid})
        else:
            r = None
        root[cid] = r
        return r

    level: dict[str, int] = {}

    def level_of(cid: str) -> int:
        if cid not in level:
            level[cid] = 0 if cid in base else level_of(below[cid]) + 1
        return level[cid]

    piles: dict[str, list[str]] = {}  # bottom cube -> chain bottom -> top
    for cid in ids:
        if cid in loose_reason:
            continue
        r = chain_root(cid)
        if r is None:
            loose_reason[cid] = f"rests on {_loose_root(cid, below)}, which is not placed"
            continue
        piles.setdefault(r, []).append(cid)
    for r, chain in piles.items():
        chain.sort(key=level_of)
        # a cube with two cubes resting on it: keep the first, the other is loose
        kept = [chain[0]]
        for cid in chain[1:]:
            if below.get(cid) == kept[-1] and level_of(cid) == len(kept):
                kept.append(cid)
            else:
                loose_reason[cid] = f"beside the stack on {below.get(cid, r)}"
        piles[r] = kept

    stacks: dict[str, list[str]] = {loc.value: [] for loc in ALL_LOCATIONS}
    by_loc: dict[str, list[str]] = {}
    for r in piles:
        by_loc.setdefault(base[r], []).append(r)
    for loc_name, roots in by_loc.items():
        loc = next(loc for loc in ALL_LOCATIONS if loc.value == loc_name)
        if isinstance(loc, Plate):
            cx, cy = layout.center_of(loc)
            roots.sort(key=lambda r: (-len(piles[r]), math.hypot(pos[r][0] - cx, pos[r][1] - cy)))
            stacks[loc_name] = list(piles[roots[0]])
            for r in roots[1:]:
                for cid in piles[r]:
                    loose_reason[cid] = f"on the {loc_name} beside its stack"
        else:
            for r in sorted(roots, key=lambda r: list(poses).index(r)):
                stacks[loc_name].extend(piles[r])

    in_stack = {cid: loc for loc, cids in stacks.items() for cid in cids}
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
                level=level_of(cid) if loc is not None else 0,
                on=below.get(cid) if loc is not None else None,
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
        stacks={k: tuple(v) for k, v in stacks.items()},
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
