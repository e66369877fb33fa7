"""Helpers for the eval tests: compact hand-written plans and records."""

from __future__ import annotations

from typing import Any

from langrobot.world.locations import ALL_LOCATIONS


def move_plan(*moves: tuple[str, str, str]) -> dict[str, Any]:
    """A thesis-style plan from ``(colour, search zone, target_loc)`` triples."""
    children: list[dict[str, Any]] = [{"behaviour": "ScanSearchArea"}]
    for color, zone, target in moves:
        children += [
            {"behaviour": "TargetedSearch", "target_color": color, "zone": zone},
            {"behaviour": "PickUpCube"},
            {"behaviour": "PlaceCube", "target_loc": target},
        ]
    return {"children": children}


def record(final: dict[str, list[str]], moves: list[tuple[str, str, str]]) -> dict[str, Any]:
    """A hand-built record: ``final`` for the named locations (the rest empty), moves as
    ``(cube id, from, to)``."""
    return {
        "final": {loc.value: list(final.get(loc.value, [])) for loc in ALL_LOCATIONS},
        "moves": [
            {"cube": cube, "color": cube.split("-")[0], "from": src, "to": dst}
            for cube, src, dst in moves
        ],
    }
