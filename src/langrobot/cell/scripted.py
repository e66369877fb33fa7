"""Scripted pick-and-place moves chosen from ground truth, for tests and benchmarks.

Only *choosing* where to pick and where to put uses the simulator's ground
truth here; the pick and place operations themselves decide from sensors.
Skills never use this module.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import numpy as np

from langrobot.cell.interface import OpResult, OpStatus
from langrobot.cell.sim import MujocoCell, location_key
from langrobot.world.locations import ALL_LOCATIONS, Location, Plate, Zone, parse_location
from langrobot.world.placement import random_free_spot
from langrobot.world.scene import MAX_STACK_HEIGHT


@dataclass(frozen=True)
class MoveOutcome:
    """What happened in one scripted move."""

    cube: str
    source: str
    dest: str
    target: np.ndarray
    """Intended centre of the cube after the move (x, y, z)."""
    pick: OpResult
    place: OpResult | None
    error: float
    """Distance of the cube's centre from ``target`` after the move (m)."""
    slip: float
    """Change of the cube's position in the cup frame between lift and release (m)."""


def top_cubes(cell: MujocoCell) -> dict[str, str]:
    """Ground truth: cube id -> location name, for every pickable cube (top of its stack)."""
    out: dict[str, str] = {}
    for loc, ids in cell.cube_locations().items():
        if not ids or location_key(loc) not in {x.value for x in ALL_LOCATIONS}:
            continue
        if isinstance(parse_location(location_key(loc)), Plate):
            out[ids[-1]] = location_key(loc)
        else:
            for cid in ids:
                out[cid] = location_key(loc)
    return out


def _cube_in_cup(cell: MujocoCell, cid: str) -> np.ndarray:
    pos, _ = cell.cube_poses()[cid]
    tp, tr = cell.tool_site_pose()
    return tr.T @ (pos - tp)


def move_cube(
    cell: MujocoCell, cid: str, dest: Location, xy: tuple[float, float] | None = None
) -> MoveOutcome:
    """Pick ``cid`` where ground truth says it is and put it on ``dest`` (plate top or ``xy``)."""
    lay = cell.layout
    pos, _ = cell.cube_poses()[cid]
    source = cell.cube_levels()[cid][0]
    if isinstance(dest, Plate):
        level = len(cell.cube_locations()[dest])
        x, y = lay.center_of(dest)
    else:
        assert xy is not None, "a zone destination needs a spot"
        level = 0
        x, y = xy
    target = np.array([x, y, lay.cube_center_z(dest, level)])
    pick = cell.pick(float(pos[0]), float(pos[1])).run()
    if pick.status is not OpStatus.SUCCEEDED:
        p, _ = cell.cube_poses()[cid]
        return MoveOutcome(cid, source, dest.value, target, pick, None, 1e9, 0.0)
    in_cup0 = _cube_in_cup(cell, cid)
    op = cell.place(x, y, lay.support_z(dest) + level * lay.cube_size)
    slip = 0.0
    while True:
        res = op.advance(0.05)
        if cell.vacuum():
            slip = max(slip, float(np.linalg.norm(_cube_in_cup(cell, cid) - in_cup0)))
        if res.done:
            break
    cell.idle(0.1)
    p, _ = cell.cube_poses()[cid]
    return MoveOutcome(
        cid, source, dest.value, target, pick, res, float(np.linalg.norm(p - target)), slip
    )


def random_moves(cell: MujocoCell, n: int, seed: int) -> list[MoveOutcome]:
    """``n`` seeded moves of random top cubes to random plates or free zone spots."""
    rng = random.Random(seed)
    out: list[MoveOutcome] = []
    lay = cell.layout
    for _ in range(n):
        tops = top_cubes(cell)
        cid = rng.choice(sorted(tops))
        src = tops[cid]
        plates = [
            p for p in Plate if p.value != src and len(cell.cube_locations()[p]) < MAX_STACK_HEIGHT
        ]
        if rng.random() < 0.5 and plates:
            out.append(move_cube(cell, cid, rng.choice(plates)))
            continue
        occupied = [
            (float(p[0]), float(p[1]))
            for k, (p, _) in cell.cube_poses().items()
            if k != cid and lay.location_at(float(p[0]), float(p[1])) in set(Zone)
        ]
        zone, xy = random_free_spot(rng, occupied, lay, tuple(z for z in Zone if z.value != src))
        out.append(move_cube(cell, cid, zone, xy))
    return out
