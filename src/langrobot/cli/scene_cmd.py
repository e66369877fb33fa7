"""``langrobot scene``: print the seeded placement of a scene (the thesis's randomizer)."""

from __future__ import annotations

import argparse
import json

from langrobot.world.layout import DEFAULT_LAYOUT
from langrobot.world.placement import initial_positions
from langrobot.world.scene import DEFAULT_SCENE, load_scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scene", help="print where each cube of a scene starts, for a seed")
    p.add_argument(
        "--scene", metavar="FILE", help="scene file (YAML or JSON); default: the thesis's scene"
    )
    p.add_argument("--seed", type=int, help="override the scene's seed")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    scene = load_scene(args.scene) if args.scene else DEFAULT_SCENE
    if args.seed is not None:
        scene = scene.with_seed(args.seed)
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
    print(json.dumps({"scene": scene.to_dict(), "cubes": cubes}, indent=2))
    return 0
