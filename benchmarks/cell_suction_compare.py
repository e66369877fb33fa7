"""Weld vs adhesion actuator as the vacuum model: success, placement error, slip, speed.

Run: ``python benchmarks/cell_suction_compare.py [--moves 20]``

The same seeded random pick-and-place moves (zones and plates, stacks) with the
same sensor-driven operations, once per suction model. Slip is the largest
change of the held cube's position in the cup frame between lift and release.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

from langrobot.cell.interface import OpStatus
from langrobot.cell.mjcf import DEFAULT_PARAMS, Suction
from langrobot.cell.scripted import random_moves
from langrobot.cell.sim import MujocoCell
from langrobot.world.scene import scene_from_dict

SCENE = scene_from_dict(
    {
        "seed": 5,
        "cubes": {
            "center": ["red", "green", "blue"],
            "left": ["blue", "red"],
            "red plane": ["green", "green"],
        },
    }
)


def run(suction: Suction, moves: int, seed: int, gain: float) -> dict:
    """Run the moves with one suction model and summarise them."""
    params = replace(DEFAULT_PARAMS, suction=suction, adhesion_gain=gain)
    cell = MujocoCell(SCENE, params=params)
    t0 = time.perf_counter()
    out = random_moves(cell, moves, seed)
    wall = time.perf_counter() - t0
    ok = [o for o in out if o.place is not None and o.place.status is OpStatus.SUCCEEDED]
    res = {
        "suction": suction.value,
        "moves": len(out),
        "succeeded": len(ok),
        "failures": sorted(
            {(o.place or o.pick).reason or "" for o in out if o not in ok}  # type: ignore[union-attr]
        ),
        "max_error_mm": round(1000 * max((o.error for o in ok), default=float("nan")), 2),
        "within_5mm": sum(o.error < 0.005 for o in ok),
        "max_slip_mm": round(1000 * max((o.slip for o in ok), default=float("nan")), 2),
        "rtf": round(cell.time() / wall, 1),
    }
    cell.close()
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=20)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--gain", type=float, default=DEFAULT_PARAMS.adhesion_gain)
    args = ap.parse_args()
    for s in Suction:
        print(json.dumps(run(s, args.moves, args.seed, args.gain)))


if __name__ == "__main__":
    main()
