"""Where an execution's wall time goes (docs/execution.md "What execution costs").

Runs executions with a timer around the functions of each kind of work and splits the
executor's wall time into parts, each function's time counted once (a part's time
excludes the timed functions it calls):

- ``physics``: MuJoCo's own stepping and forward passes (``mj_step``, ``mj_forward``,
  ``mj_kinematics``);
- ``control``: the arm operations between physics steps (trajectories, inverse
  kinematics, the cell's tick, the sensor reads);
- ``renders``: the overhead camera's pictures (and the dashboard's views, when watched);
- ``perception``: the pictures -> observed cubes and plates -> the merged memory;
- ``ground truth``: the physical-support ground truth (``GroundTruth``) and the
  executor's use of it (``final``, ``moves``, the hold to the prediction);
- ``validation``: the validator's dry run of the plan before the first tick;
- ``BT ticking``: py_trees and the skills' own logic;
- ``tick snapshots``: every node's status and the blackboard, made after every tick
  for ``hooks.on_tick``;
- ``Redis publishing``: every Redis command and pipeline of the executor's thread;
- ``record writing``: building the run record and checking it against its definition;
- ``other``: the rest of the executor's time (the service's loop, the hooks).

It also reports the cost of the check after every place (inclusive: its motions'
physics and control, its scan), and its simulated seconds.

By default it runs the README's main job through Redis, as ``langrobot run`` does
(planner and executor services in this process, an embedded Redis of its own),
``--repeat`` times on one cell; ``--suite thesis`` runs a suite's jobs directly (one
cell, no Redis), as ``benchmarks/bench_benchmark.py`` does. The timers cost a little
themselves (about a microsecond a call): compare the parts, not the total with an
untimed run.

    python benchmarks/execution_benchmark.py [--repeat 3] [--instruction TEXT]
    python benchmarks/execution_benchmark.py --suite thesis [--limit N]
"""

from __future__ import annotations

import argparse
import functools
import os
import tempfile
import threading
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

import mujoco
import redis.client

import langrobot.bt.executor as bt_executor
import langrobot.bt.ticking as bt_ticking
import langrobot.skills.perceive as skills_perceive
from langrobot.bt.blackboard import RunBlackboard
from langrobot.bt.executor import SimExecutor
from langrobot.cell.camera import OverheadRenderer
from langrobot.cell.operations import CellOperation
from langrobot.cell.sim import MujocoCell
from langrobot.cell.views import CellViews
from langrobot.record import RunRecord
from langrobot.skills.place_cube import PlaceCube
from langrobot.skills.skill import Phase

CHECK_PHASES = {Phase.PROBE, Phase.CHECK_HOME, Phase.REBUILD_PICK, Phase.REBUILD_PLACE}
"""PlaceCube's phases of the check after the release and of a rebuild."""

MAIN_JOB = (
    "Sort all cubes by color. Complete the blue plane first, then the green plane, "
    "and finally the red plane."
)
PARTS = [
    "physics",
    "control",
    "renders",
    "perception",
    "ground truth",
    "validation",
    "BT ticking",
    "tick snapshots",
    "Redis publishing",
    "record writing",
    "other",
]


class Split:
    """Exclusive wall time per part, per thread, counted only inside a root scope."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self.check_seconds = 0.0
        self.check_sim_seconds = 0.0
        self.sim_seconds = 0.0
        self.local = threading.local()

    def _stack(self) -> list[list[Any]]:
        stack = getattr(self.local, "stack", None)
        if stack is None:
            stack = self.local.stack = []
        return stack

    def timed(self, part: str, fn: Callable[..., Any], *, root: bool = False) -> Callable[..., Any]:
        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            stack = self._stack()
            if not stack and not root:
                return fn(*args, **kwargs)
            frame = [part, time.perf_counter(), 0.0]
            stack.append(frame)
            try:
                return fn(*args, **kwargs)
            finally:
                stack.pop()
                elapsed = time.perf_counter() - frame[1]
                self.seconds[part] += elapsed - frame[2]
                self.calls[part] += 1
                if stack:
                    stack[-1][2] += elapsed

        return wrapper

    def patch(self, owner: Any, name: str, part: str, *, root: bool = False) -> None:
        setattr(owner, name, self.timed(part, getattr(owner, name), root=root))

    def patch_check(self) -> None:
        """The check after a place (and a rebuild), inclusive: its wall and simulated seconds."""
        original = PlaceCube.tick_skill

        def tick_skill(skill: Any) -> Any:
            if skill.phase not in CHECK_PHASES:
                return original(skill)
            t0, s0 = time.perf_counter(), skill.ctx.cell.time()
            try:
                return original(skill)
            finally:
                self.check_seconds += time.perf_counter() - t0
                self.check_sim_seconds += skill.ctx.cell.time() - s0

        PlaceCube.tick_skill = tick_skill


def install(split: Split, root: tuple[Any, str]) -> None:
    for name in ("mj_step", "mj_forward", "mj_kinematics"):
        split.patch(mujoco, name, "physics")
    split.patch(CellOperation, "advance", "control")
    for name in ("proximity", "holding", "tool_pose"):
        split.patch(MujocoCell, name, "control")
    split.patch(MujocoCell, "capture", "renders")
    split.patch(OverheadRenderer, "render", "renders")
    split.patch(CellViews, "render", "renders")
    split.patch(skills_perceive, "scan", "perception")
    for name in ("truth", "truth_moves"):
        split.patch(MujocoCell, name, "ground truth")
    for name in ("_fill_ground_truth", "_hold_to_prediction"):
        split.patch(SimExecutor, name, "ground truth")
    split.patch(bt_executor, "validate_plan", "validation")
    split.patch(bt_executor, "tick_until_stop", "BT ticking")
    split.patch(bt_ticking, "node_statuses", "tick snapshots")
    split.patch(RunBlackboard, "snapshot", "tick snapshots")
    split.patch(redis.client.Redis, "execute_command", "Redis publishing")
    split.patch(redis.client.Pipeline, "execute", "Redis publishing")
    split.patch(RunRecord, "new", "record writing")
    split.patch(RunRecord, "to_json", "record writing")
    split.patch(SimExecutor, "_persist", "record writing")
    split.patch(root[0], root[1], "other", root=True)
    split.patch_check()


def run_main_job(split: Split, instruction: str, repeat: int) -> list[float]:
    from langrobot.bus import ExecutorService, run_instruction
    from langrobot.bus.connection import BusConfig, Connection
    from langrobot.pipeline import default_executor, default_planner
    from langrobot.world.scene import DEFAULT_SCENE

    install(split, (ExecutorService, "handle"))
    planner = default_planner(DEFAULT_SCENE)
    walls = []
    with tempfile.TemporaryDirectory() as folder:
        config = BusConfig(url=None, prefix="benchmark:", redis_dir=folder)
        for _ in range(repeat):
            executor = default_executor(DEFAULT_SCENE)
            try:
                with Connection(config, role="benchmark").open() as conn:
                    t0 = time.perf_counter()
                    record = run_instruction(conn, planner, executor, instruction, timeout=600)
                    walls.append(time.perf_counter() - t0)
            finally:
                executor.cell.close()
            assert record["status"] == "succeeded", record["message"]
            split.sim_seconds += record["execution"]["sim_seconds"]
    return walls


def run_suite(split: Split, suite_name: str, limit: int | None) -> list[float]:
    from langrobot.eval.bench.jobs import PlannerKind, make_jobs, parse_noise
    from langrobot.eval.bench.runner import run_direct
    from langrobot.eval.suite import load_suite

    install(split, (SimExecutor, "execute"))
    suite = load_suite(suite_name)
    jobs = make_jobs(suite, "direct", seeds=None, noise_levels=parse_noise("0"),
                     planner=PlannerKind.RULES)  # fmt: skip
    walls = []
    t0 = time.perf_counter()
    for _job, record, _seconds in run_direct(jobs[:limit] if limit else jobs):
        split.sim_seconds += record["execution"].get("sim_seconds") or 0.0
    walls.append(time.perf_counter() - t0)
    return walls


def report(split: Split, walls: list[float], what: str) -> None:
    total = sum(split.seconds.values())
    print(f"{what}: {sum(walls):.2f} s wall in all, {split.sim_seconds:.1f} simulated s; "
          f"the executor's timed wall {total:.2f} s; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    print()
    print("| part | seconds | share | calls |")
    print("|---|---:|---:|---:|")
    for part in PARTS:
        s = split.seconds.get(part, 0.0)
        print(f"| {part} | {s:.2f} | {100 * s / total:.1f} % | {split.calls.get(part, 0)} |")
    print()
    print(f"the check after every place (inclusive): {split.check_seconds:.2f} s wall "
          f"({100 * split.check_seconds / total:.1f} %), {split.check_sim_seconds:.1f} of the "
          f"{split.sim_seconds:.1f} simulated s")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instruction", default=MAIN_JOB)
    ap.add_argument("--repeat", type=int, default=3, help="runs of the instruction")
    ap.add_argument("--suite", default=None, help="run this suite directly instead")
    ap.add_argument("--limit", type=int, default=None, help="only the suite's first N jobs")
    args = ap.parse_args(argv)
    split = Split()
    if args.suite:
        walls = run_suite(split, args.suite, args.limit)
        report(split, walls, f"suite {args.suite} direct ({args.limit or 'all'} jobs)")
    else:
        walls = run_main_job(split, args.instruction, args.repeat)
        report(split, walls, f"{len(walls)} runs through Redis of {args.instruction!r}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
