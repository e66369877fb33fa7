"""Localisation error of the overhead-camera perception against the simulator's ground truth.

Renders seeded scenes (stacks of 0 to 6 on every plate, 0 to 2 cubes in every
zone) in the MuJoCo cell, runs :func:`langrobot.perception.observe` and compares
every visible cube top with the simulator's pose of that cube. Prints a Markdown
table (per location: tops, mean and max error in mm) that docs/perception.md quotes.

    MUJOCO_GL=egl python benchmarks/perception_benchmark.py --scenes 200 [--noise-mm 2]
"""

from __future__ import annotations

import argparse
import math
import os
import random
import statistics
import sys
import time
from collections import defaultdict

os.environ.setdefault("MUJOCO_GL", "egl")

from langrobot.cell.sim import MujocoCell  # noqa: E402
from langrobot.perception import observe  # noqa: E402
from langrobot.world.locations import ALL_LOCATIONS, Color, Plate, Zone  # noqa: E402
from langrobot.world.scene import SceneSpec, scene_from_dict  # noqa: E402


def bench_scene(index: int) -> SceneSpec:
    """Scene ``index``: plate k has a stack of ``(index + 2k) % 7``; 0-2 cubes per zone."""
    rng = random.Random(f"perception-scene:{index}")
    cubes: dict[str, list[str]] = {}
    for k, plate in enumerate(Plate):
        height = (index + 2 * k) % 7
        if height:
            cubes[plate.value] = [rng.choice(list(Color)).value for _ in range(height)]
    for zone in Zone:
        n = rng.randint(0, 2)
        if n:
            cubes[zone.value] = [rng.choice(list(Color)).value for _ in range(n)]
    return scene_from_dict({"seed": index, "cubes": cubes})


def measure(scenes: int, noise_mm: float) -> tuple[dict, dict, list[str], float]:
    """Per-location xy and 3D errors (m), plate-centre errors, failures, seconds per frame."""
    cell = MujocoCell(bench_scene(0))
    xy_err: dict[str, list[float]] = defaultdict(list)
    d3_err: dict[str, list[float]] = defaultdict(list)
    plate_err: dict[str, list[float]] = defaultdict(list)
    failures: list[str] = []
    spent = 0.0
    rng = random.Random(1234)
    for index in range(scenes):
        cell.reset(bench_scene(index))
        t0 = time.perf_counter()
        frame = cell.capture()
        obs = observe(frame, cell.layout, noise_mm=noise_mm, rng=rng)
        spent += time.perf_counter() - t0
        poses, colors = cell.cube_poses(), cell.cube_colors()
        free = list(obs.cubes)
        for loc, ids in cell.cube_locations().items():
            if not isinstance(loc, Zone | Plate) or not ids:
                continue
            tops = [ids[-1]] if isinstance(loc, Plate) else ids
            for cid in tops:
                pos = poses[cid][0]
                if not free:
                    failures.append(f"scene {index}: {cid} not found")
                    continue
                best = min(free, key=lambda c: math.dist(c.position[:2], pos[:2]))
                free.remove(best)
                height = len(ids) if isinstance(loc, Plate) else 1
                if (best.color.value, best.location, best.height) != (colors[cid], loc, height):
                    failures.append(
                        f"scene {index}: {cid} seen as {best.color.value} at "
                        f"{best.location.value} height {best.height}"
                    )
                xy_err[loc.value].append(math.dist(best.position[:2], pos[:2]))
                d3_err[loc.value].append(math.dist(best.position, pos))
        failures += [
            f"scene {index}: extra top {c.color.value} at {c.location.value}" for c in free
        ]
        for p in obs.plates:
            plate_err[p.plate.value].append(
                math.dist(p.position[:2], cell.layout.center_of(p.plate))
            )
    cell.close()
    return {"xy": xy_err, "3d": d3_err}, plate_err, failures, spent / scenes


def table(errors: dict, plate_err: dict) -> str:
    mm = 1000.0
    lines = [
        "| location | tops | mean xy (mm) | max xy (mm) | mean 3D (mm) | max 3D (mm) | plate centre max (mm) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    all_xy: list[float] = []
    all_3d: list[float] = []
    for loc in ALL_LOCATIONS:
        xy, d3 = errors["xy"].get(loc.value, []), errors["3d"].get(loc.value, [])
        if not xy:
            continue
        all_xy += xy
        all_3d += d3
        pl = plate_err.get(loc.value)
        plate = f"{mm * max(pl):.2f}" if pl else "-"
        lines.append(
            f"| {loc.value} | {len(xy)} | {mm * statistics.mean(xy):.2f} | {mm * max(xy):.2f} | "
            f"{mm * statistics.mean(d3):.2f} | {mm * max(d3):.2f} | {plate} |"
        )
    lines.append(
        f"| **all** | {len(all_xy)} | {mm * statistics.mean(all_xy):.2f} | {mm * max(all_xy):.2f} | "
        f"{mm * statistics.mean(all_3d):.2f} | {mm * max(all_3d):.2f} | |"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=200, help="number of seeded scenes (default 200)")
    ap.add_argument("--noise-mm", type=float, default=0.0, help="extra Gaussian x/y noise (mm)")
    args = ap.parse_args(argv)
    errors, plate_err, failures, per_frame = measure(args.scenes, args.noise_mm)
    print(
        f"{args.scenes} scenes, noise {args.noise_mm} mm, {1000 * per_frame:.0f} ms per capture + observe\n"
    )
    print(table(errors, plate_err))
    print(f"\n{len(failures)} detection failures")
    for f in failures[:20]:
        print("  " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
