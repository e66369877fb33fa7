"""``langrobot scene``: print the seeded placement of a scene (the thesis's randomizer)."""

from __future__ import annotations

import argparse

from langrobot.cli.common import ExitCode, Output, add_parser, add_scene_arguments, scene_from_args
from langrobot.world.layout import DEFAULT_LAYOUT
from langrobot.world.placement import initial_positions


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(sub, "scene", help="print where each cube of a scene starts, for a seed (JSON)")
    add_scene_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    scene = scene_from_args(args)
    positions = initial_positions(scene, DEFAULT_LAYOUT)
    cubes = [
        {
            "id": c.id,
            "color": c.color.value,
            "location": c.location.value,
            "level": c.level,
            "x": positions[c.id][0],
            "y": positions[c.id][1],
        }
        for c in scene.cube_specs()
    ]
    Output("scene", json_mode=True).result({"scene": scene.to_dict(), "cubes": cubes})
    return ExitCode.OK
