"""Seeded positions inside zones: where each cube of a scene starts, and free spots.

Pure functions of (scene, layout, seed): the same seed gives the same positions,
which is what the cell builds and what the world model predicts.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence

from langrobot.errors import SceneError
from langrobot.world.layout import CellLayout
from langrobot.world.locations import Location, Plate, Zone
from langrobot.world.scene import SceneSpec

MIN_CLEARANCE = 0.09
"""Minimum distance between the centres of two cubes on the surface (m)."""
_TRIES = 2000


def sample_in_zone(
    rng: random.Random,
    zone: Zone,
    taken: Sequence[tuple[float, float]],
    layout: CellLayout,
) -> tuple[float, float] | None:
    """A uniformly drawn (x, y) inside ``zone`` keeping ``MIN_CLEARANCE`` from ``taken``."""
    xmin, xmax, ymin, ymax = layout.bounds_of(zone)
    m = layout.surface_margin()
    for _ in range(_TRIES):
        x = rng.uniform(xmin + m, xmax - m)
        y = rng.uniform(ymin + m, ymax - m)
        if all((x - tx) ** 2 + (y - ty) ** 2 >= MIN_CLEARANCE**2 for tx, ty in taken):
            return (round(x, 4), round(y, 4))
    return None


def initial_positions(scene: SceneSpec, layout: CellLayout) -> dict[str, tuple[float, float]]:
    """World (x, y) of every cube of a scene, keyed by cube id.

    Surface cubes are drawn inside their zone from ``random.Random(scene.seed)``;
    plate cubes stand at the plate's centre.
    """
    rng = random.Random(scene.seed)
    out: dict[str, tuple[float, float]] = {}
    taken: list[tuple[float, float]] = []
    for cube in scene.cube_specs():
        if isinstance(cube.location, Plate):
            out[cube.id] = layout.center_of(cube.location)
            continue
        pos = sample_in_zone(rng, cube.location, taken, layout)
        if pos is None:
            raise SceneError(f"no room for cube {cube.id} in zone {cube.location.value!r}")
        taken.append(pos)
        out[cube.id] = pos
    return out


def random_free_spot(
    rng: random.Random,
    occupied: Iterable[tuple[float, float]],
    layout: CellLayout,
    zones: Sequence[Zone] = tuple(Zone),
) -> tuple[Location, tuple[float, float]]:
    """The ``random`` destination: a seeded zone and a spot in it clear of ``occupied``.

    Plates are never chosen (they are not zones). Raises :class:`SceneError` when
    every zone is full.
    """
    taken = list(occupied)
    order = list(zones)
    rng.shuffle(order)
    for zone in order:
        pos = sample_in_zone(rng, zone, taken, layout)
        if pos is not None:
            return zone, pos
    raise SceneError("no free spot is left on the surface for a 'random' placement")
