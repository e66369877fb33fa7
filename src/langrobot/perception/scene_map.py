"""The scene map's JSON form (the thesis's ``scene_map``, ``plane_pos``, ``color_pos_dict``) and its file.

``scene_map`` lists every cube in a pile, bottom -> top per pile::

    {"id": "red-1", "color": "red", "position": [x, y, z], "location": "center",
     "source": "surface"}
    {"id": "blue-2", "color": "blue", "position": [x, y, z], "location": "storage area",
     "source": "stack", "stack_plane": "storage area", "stack_index": 1, "exposed": true}

``source`` is ``stack`` for cubes on a plate or on another cube; ``stack_index`` is
the level (0 = bottom). ``plane_pos`` maps plate colours (``red``, ``green``,
``blue``, ``yellow``; ``storage area`` names the yellow plate too) to the centre of the
plate's top surface. ``color_pos_dict`` maps each cube colour to the positions
of its exposed (pickable) cubes.

The file (:func:`save_scene_map`) holds that form plus ``state``, the world
state in :meth:`WorldState.to_dict` form, from which :func:`load_scene_map`
restores the memory for the next command.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from langrobot.errors import LangrobotError, PerceptionError
from langrobot.perception.observe import SeenPlate
from langrobot.world.layout import CellLayout
from langrobot.world.locations import Color, Plate
from langrobot.world.state import WorldState

if TYPE_CHECKING:
    from langrobot.perception.scan import ScanResult

SCENE_MAP_VERSION = 1
"""Version of the file format written by :func:`save_scene_map`."""


def _plate_key(plate: Plate) -> str:
    return "yellow" if plate is Plate.STORAGE else plate.value.split()[0]


def _r(values: Iterable[float]) -> list[float]:
    return [round(float(v), 4) for v in values]


def scene_map_dict(
    state: WorldState, plates: Iterable[SeenPlate], layout: CellLayout
) -> dict[str, Any]:
    """The thesis's JSON form of a world state; plates seen by the camera give ``plane_pos``."""
    entries: list[dict[str, Any]] = []
    exposed: dict[str, list[list[float]]] = {c.value: [] for c in Color}
    for pile in state.piles:
        for level, cid in enumerate(pile.cubes):
            color = state.color_of(cid)
            pos = _r((pile.xy[0], pile.xy[1], layout.cube_center_z(pile.location, level)))
            entry: dict[str, Any] = {
                "id": cid,
                "color": color.value,
                "position": pos,
                "location": pile.location.value,
            }
            on_stack = isinstance(pile.location, Plate) or level > 0
            entry["source"] = "stack" if on_stack else "surface"
            if on_stack:
                entry["stack_plane"] = pile.location.value
                entry["stack_index"] = level
            entry["exposed"] = level == len(pile.cubes) - 1
            if entry["exposed"]:
                exposed[color.value].append(pos)
            entries.append(entry)
    plane_pos: dict[str, list[float]] = {}
    for seen in plates:
        plane_pos[_plate_key(seen.plate)] = _r(seen.position)
        if seen.plate is Plate.STORAGE:
            plane_pos[Plate.STORAGE.value] = _r(seen.position)
    return {"scene_map": entries, "plane_pos": plane_pos, "color_pos_dict": exposed}


def save_scene_map(path: str | Path, result: ScanResult) -> None:
    """Write a scan's scene map and state to a JSON file (parents created, written atomically)."""
    p = Path(path)
    data = dict(result.scene_map)
    data["version"] = SCENE_MAP_VERSION
    data["discrepancies"] = list(result.discrepancies)
    data["state"] = result.state.to_dict()
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(p)


def load_scene_map(path: str | Path, layout: CellLayout | None = None) -> WorldState:
    """The memory saved by :func:`save_scene_map`, as a world state."""
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except OSError as exc:
        raise PerceptionError(f"cannot read scene map {str(p)!r}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise PerceptionError(f"scene map {str(p)!r} is not valid JSON: {exc}") from None
    if not isinstance(data, dict) or "state" not in data:
        raise PerceptionError(
            f"scene map {str(p)!r} has no 'state' entry; it must be written by save_scene_map"
        )
    try:
        if layout is None:
            return WorldState.from_dict(data["state"])
        return WorldState.from_dict(data["state"], layout)
    except (KeyError, TypeError, ValueError, LangrobotError) as exc:
        raise PerceptionError(f"scene map {str(p)!r} has a malformed 'state': {exc}") from None
