"""Helpers for the world-model tests: states built from scene dicts, and hand-made piles."""

from __future__ import annotations

from langrobot.world.layout import DEFAULT_LAYOUT
from langrobot.world.locations import parse_color, parse_location
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import Cube, Pile, WorldState


def state_of(cubes: dict, seed: int = 0) -> WorldState:
    """The world state a scene with these cubes (location -> colours) starts in."""
    return WorldState.from_scene(scene_from_dict({"seed": seed, "cubes": cubes}), DEFAULT_LAYOUT)


def hand_state(piles: list[tuple[str, tuple[float, float], list[str]]]) -> WorldState:
    """A state with piles given by hand: (location name, xy, cube ids bottom -> top)."""
    cubes = {cid: Cube(cid, parse_color(cid.split("-")[0])) for _, _, ids in piles for cid in ids}
    return WorldState(
        cubes=cubes,
        piles=[Pile(parse_location(loc), xy, list(ids)) for loc, xy, ids in piles],
        layout=DEFAULT_LAYOUT,
    )


def snapshot(state: WorldState) -> dict:
    """Everything a failed effect must leave as it was."""
    return {
        **state.to_dict(),
        "selected": state.selected,
        "order": state.color_order,
        "index": state.stack_index,
        "moves": list(state.moves),
    }
