"""Helpers for the perception tests: seeded scenes, ground-truth tops, final-state comparison."""

from __future__ import annotations

import math
import random

from langrobot.world.locations import Color, Plate, Zone
from langrobot.world.scene import SceneSpec, scene_from_dict


def stacked_scene(index: int) -> SceneSpec:
    """Scene ``index`` of the 50-scene suite: every plate gets every stack height 0..6 across
    the suite, and 0 to 2 single cubes lie in each surface zone; colours are seeded."""
    rng = random.Random(f"perception-scene:{index}")
    colors = list(Color)
    cubes: dict[str, list[str]] = {}
    for k, plate in enumerate(Plate):
        height = (index + 2 * k) % 7
        if height:
            cubes[plate.value] = [rng.choice(colors).value for _ in range(height)]
    for zone in Zone:
        n = rng.randint(0, 2)
        if n:
            cubes[zone.value] = [rng.choice(colors).value for _ in range(n)]
    return scene_from_dict({"seed": index, "cubes": cubes})


def ground_truth_tops(cell) -> list[tuple[str, str, str, int, tuple[float, float, float]]]:
    """(cube id, colour, location, pile height, centre position) of every visible top.

    Piles are grouped by x/y: cubes closer than half a cube's edge stand on each other.
    """
    poses = cell.cube_poses()
    colors = cell.cube_colors()
    size = cell.layout.cube_size
    out = []
    for loc, ids in cell.cube_locations().items():
        if not isinstance(loc, Zone | Plate):
            continue
        piles: list[list[str]] = []
        for cid in ids:  # bottom -> top
            xy = poses[cid][0][:2]
            for pile in piles:
                if math.dist(poses[pile[-1]][0][:2], xy) < size / 2:
                    pile.append(cid)
                    break
            else:
                piles.append([cid])
        for pile in piles:
            top = pile[-1]
            out.append(
                (top, colors[top], loc.value, len(pile), tuple(float(v) for v in poses[top][0]))
            )
    return out


def same_final(model: dict[str, list[str]], truth: dict[str, list[str]]) -> bool:
    """Run-record ``final`` equality: plates bottom -> top, zones as multisets."""
    plates = {p.value for p in Plate}
    for loc in set(model) | set(truth):
        a, b = model.get(loc, []), truth.get(loc, [])
        if loc in plates:
            if a != b:
                return False
        elif sorted(a) != sorted(b):
            return False
    return True
