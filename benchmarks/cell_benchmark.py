"""Benchmark of the simulated cell: real-time factor and motion time of a six-move sort.

Run: ``python benchmarks/cell_benchmark.py [--json] [--timestep 0.004] [--condim 3]``

The task: the default scene, every cube picked from where it lies and placed on
its colour's plate (stacked), then the arm goes home. Targets are chosen from
ground truth (this is a benchmark); the operations themselves only use sensors.

Three runs of the same task, each from a fresh reset:

* ``physics``: no camera at all.
* ``capture_per_move``: one overhead capture before every pick (what a scan
  before each move costs).
* ``capture_10hz``: operations advanced in 0.1 s BT ticks with a capture after
  every tick.

Reported per mode (best and median of ``--repeat`` runs, because the machine
is shared): simulated seconds, wall seconds, real-time factor. Per
pick-and-place (from the physics run): simulated seconds split into free-space
travel, fast vertical approach/retreat, guarded descent/lift and vacuum dwell,
and the ratio of the free-space travel time to its lower bound (per joint move
the slowest joint's minimum time with a trapezoidal velocity profile at the
speed and acceleration limits, summed over moves).
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from dataclasses import replace

import numpy as np

from langrobot.cell.interface import OpStatus
from langrobot.cell.mjcf import DEFAULT_PARAMS
from langrobot.cell.operations import CellOperation
from langrobot.cell.sim import DEFAULT_MOTION, MujocoCell
from langrobot.cell.trajectory import joint_move_lower_bound
from langrobot.world.locations import Color, plate_for
from langrobot.world.scene import DEFAULT_SCENE

log = logging.getLogger("cell_benchmark")


def _run_op(cell: MujocoCell, op: CellOperation, capture_mode: str) -> None:
    if capture_mode == "10hz":
        while True:
            res = op.advance(0.1)
            cell.capture()
            if res.done:
                break
    else:
        res = op.run()
    if res.status is not OpStatus.SUCCEEDED:
        raise SystemExit(f"{type(op).__name__} failed: {res.reason}")


def sort_run(cell: MujocoCell, capture_mode: str) -> dict:
    """Reset and sort every cube onto its colour's plate; return timings and errors."""
    cell.reset(DEFAULT_SCENE)
    lay = cell.layout
    colors = cell.cube_colors()
    levels: dict[str, int] = {}
    moves = []
    errors = []
    wall0 = time.perf_counter()
    sim0 = cell.time()
    for cid in list(colors):
        if capture_mode == "per_move":
            cell.capture()
        pos, _ = cell.cube_poses()[cid]
        plate = plate_for(Color(colors[cid]))
        level = levels.get(plate.value, 0)
        levels[plate.value] = level + 1
        tx, ty = lay.center_of(plate)
        pick = cell.pick(float(pos[0]), float(pos[1]))
        _run_op(cell, pick, capture_mode)
        place = cell.place(tx, ty, lay.support_z(plate) + level * lay.cube_size)
        _run_op(cell, place, capture_mode)
        moves.append((pick.stats, place.stats))
        cell.idle(0.2)
        p, _ = cell.cube_poses()[cid]
        target = np.array([tx, ty, lay.cube_center_z(plate, level)])
        errors.append(float(np.linalg.norm(p - target)))
    home = cell.go_home()
    _run_op(cell, home, capture_mode)
    wall = time.perf_counter() - wall0
    sim = cell.time() - sim0
    return {"sim_s": sim, "wall_s": wall, "rtf": sim / wall, "moves": moves, "errors": errors}


def summarize(moves: list) -> dict:
    """Per pick-and-place phase times and the free-space ratio to the lower bound."""
    per = []
    travel = bound = 0.0
    for pick, place in moves:
        phases = {
            k: getattr(pick, k) + getattr(place, k)
            for k in ("travel", "vertical", "guarded", "dwell")
        }
        phases["total"] = sum(phases.values())
        per.append(phases)
        for q0, q1, dur in pick.joint_moves + place.joint_moves:
            travel += dur
            bound += joint_move_lower_bound(q0, q1)
    mean = {k: float(np.mean([p[k] for p in per])) for k in per[0]}
    return {
        "per_move_mean_s": mean,
        "travel_s": travel,
        "travel_lower_bound_s": bound,
        "travel_ratio": travel / bound,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--timestep", type=float, default=DEFAULT_PARAMS.timestep)
    ap.add_argument("--condim", type=int, default=DEFAULT_PARAMS.condim)
    ap.add_argument("--control-steps", type=int, default=None)
    ap.add_argument("--size", type=int, default=480, help="render width = height (px)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per mode (best and median)")
    args = ap.parse_args()
    params = replace(DEFAULT_PARAMS, timestep=args.timestep, condim=args.condim)
    motion = DEFAULT_MOTION
    if args.control_steps is not None:
        motion = replace(motion, control_steps=args.control_steps)
    cell = MujocoCell(
        DEFAULT_SCENE, params=params, motion=motion, render_size=(args.size, args.size)
    )
    cell.capture()  # create the renderer outside the timed runs
    out: dict = {
        "timestep": params.timestep,
        "control_dt": cell.control_dt,
        "condim": params.condim,
        "render": f"{args.size}x{args.size}",
    }
    runs = {}
    for mode in ("none", "per_move", "10hz"):
        tries = [sort_run(cell, mode) for _ in range(args.repeat)]
        rtfs = sorted(r["rtf"] for r in tries)
        runs[mode] = tries[0]
        out[f"rtf_{mode}"] = round(rtfs[-1], 1)  # best of the repeats
        out[f"rtf_{mode}_median"] = round(float(np.median(rtfs)), 1)
        out[f"wall_s_{mode}"] = round(min(r["wall_s"] for r in tries), 3)
    out["sim_s"] = round(runs["none"]["sim_s"], 3)
    out["max_place_error_mm"] = round(1000 * max(runs["none"]["errors"]), 2)
    s = summarize(runs["none"]["moves"])
    out["per_pick_and_place_s"] = {k: round(v, 3) for k, v in s["per_move_mean_s"].items()}
    out["travel_s"] = round(s["travel_s"], 3)
    out["travel_lower_bound_s"] = round(s["travel_lower_bound_s"], 3)
    out["travel_ratio"] = round(s["travel_ratio"], 3)
    t0 = time.perf_counter()
    for _ in range(20):
        cell.capture()
    out["capture_ms"] = round((time.perf_counter() - t0) / 20 * 1000, 1)
    cell.close()
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:>24}: {v}")


if __name__ == "__main__":
    main()
