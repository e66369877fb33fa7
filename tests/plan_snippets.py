"""Plan snippets shared by the skill and execution tests."""

from __future__ import annotations

SCAN = {"behaviour": "ScanSearchArea"}


def move(color: str | None, zone: str | None, dest: str | None) -> list[dict]:
    search: dict = {"behaviour": "TargetedSearch"}
    if color is not None:
        search["target_color"] = color
    if zone is not None:
        search["zone"] = zone
    place: dict = {"behaviour": "PlaceCube"}
    if dest is not None:
        place["target_loc"] = dest
    return [search, {"behaviour": "PickUpCube"}, place]


def plan(*steps) -> dict:
    out = []
    for s in steps:
        out.extend(s if isinstance(s, list) else [s])
    return {"children": out}
