"""Overhead of the Redis path (docs/redis.md "Measures").

For each Redis (the embedded server, and the one at ``--redis-url`` /
``$LANGROBOT_TEST_REDIS_URL`` when given) it measures, with a planner and an
executor that take no time themselves, so only the bus is timed:

- submit -> first tick: from just before ``submit()`` to the executor's first
  ``on_tick`` (instruction stream, planner wake-up, plan publication, executor
  wake-up, "running" marker);
- submit -> record: until ``wait_record()`` returns (adds the record transaction);
- per event: one ``on_event`` (XADD to the events stream) and one ``on_tick``
  (blackboard mirror + tree status, one transaction), as the executor sees them.

Planner and executor run as threads of this process (``InProcessBus``), which
goes through the same streams as separate processes do.

    python benchmarks/bus_benchmark.py [--runs 200] [--events 20] [--redis-url URL] [--json OUT]
        [--real N]   # also N runs with the real planner and MuJoCo executor

    python benchmarks/bus_benchmark.py --thesis [--limit N] [--redis-url URL]

``--thesis`` runs the thesis suite's 88 tasks with the real rules planner and the
MuJoCo executor (one cell, reset to each task's scene), each task twice in turn:
directly (``plan()`` then ``execute()``) and through Redis (``run_instruction``,
a new in-process bus per task, as ``langrobot run`` does), and reports both totals.
Running them interleaved keeps the machine's load the same for both.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
import uuid

from langrobot.bus.connection import BusConfig, Connection
from langrobot.bus.inprocess import InProcessBus
from langrobot.runtime import ExecutionHooks, PlanResult

PLAN = {"children": [{"behaviour": "ScanSearchArea"}]}
WARMUP = 50
"""Instructions run before measuring (the first ones in a process are slower)."""


class InstantPlanner:
    def plan(self, instruction, scene_map, history=None):
        return PlanResult(
            plan=PLAN,
            planner={"name": "instant", "model": None},
            planning={"attempts": 1, "seconds": 0.0, "prompt_tokens": 0, "completion_tokens": 0},
        )


class ProbeExecutor:
    """Ticks ``events`` times, each tick with one event and a small blackboard."""

    def __init__(self, events: int) -> None:
        self.events = events
        self.first_tick: float | None = None
        self.event_s: list[float] = []
        self.tick_s: list[float] = []

    def scene_map(self):
        return {"cubes": []}

    def execute(self, plan, *, instruction=None, planning=None, hooks=None):
        hooks = hooks or ExecutionHooks()
        for i in range(self.events):
            t = time.perf_counter()
            hooks.on_tick(
                {
                    "tick": i,
                    "nodes": [{"name": "ScanSearchArea", "status": "RUNNING"}],
                    "blackboard": {"tick": i, "target": None, "held": None},
                }
            )
            t1 = time.perf_counter()
            if self.first_tick is None:
                self.first_tick = t
            self.tick_s.append(t1 - t)
            hooks.on_event({"type": "tick", "tick": i, "nodes": [{"status": "RUNNING"}]})
            self.event_s.append(time.perf_counter() - t1)
            if hooks.should_stop():
                break
        return {
            "instruction": instruction,
            "status": "succeeded",
            "message": "",
            "plan": plan,
            "execution": {"bt_steps": 1, "failure_reason": None},
            "moves": [],
            "final": {},
        }


def pct(values: list[float], q: float) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, round(q * (len(values) - 1)))]


def summary(values: list[float]) -> dict:
    ms = [v * 1000 for v in values]
    return {"n": len(ms), "median_ms": statistics.median(ms), "p95_ms": pct(ms, 0.95)}


def measure(config: BusConfig, runs: int, events: int) -> dict:
    conn = Connection(config, role="bench").open()
    executor = ProbeExecutor(events)
    first, done = [], []
    try:
        with InProcessBus(conn, InstantPlanner(), executor, block_ms=1000) as bus:
            for i in range(runs + WARMUP):
                executor.first_tick = None
                t0 = time.perf_counter()
                job = bus.submit("benchmark")
                bus.wait(job, timeout=30)
                t1 = time.perf_counter()
                if i >= WARMUP:
                    first.append(executor.first_tick - t0)
                    done.append(t1 - t0)
    finally:
        keys = list(conn.client.scan_iter(f"{config.prefix}*", count=1000))
        for i in range(0, len(keys), 500):
            conn.client.delete(*keys[i : i + 500])
        conn.close()
    return {
        "submit_to_first_tick": summary(first),
        "submit_to_record": summary(done),
        "on_event": summary(executor.event_s[WARMUP * events :]),
        "on_tick": summary(executor.tick_s[WARMUP * events :]),
    }


def measure_real(config: BusConfig, runs: int, instruction: str) -> dict:
    """The real planner and MuJoCo executor (``langrobot.pipeline``), the cell reset
    before each run: submit -> first tick through the bus, and the same without it
    (``plan()`` then ``execute()`` called directly)."""
    from langrobot.pipeline import default_executor, default_planner

    planner, executor = default_planner(None), default_executor(None, viewer=False)
    state: dict[str, float | None] = {"first": None}

    def on_tick(_tick) -> None:
        if state["first"] is None:
            state["first"] = time.perf_counter()

    hooks = ExecutionHooks(on_tick=on_tick)
    direct, bus_first, bus_done = [], [], []
    for i in range(runs + 2):
        executor.reset()
        state["first"] = None
        scene = executor.scene_map()  # the bus path has it in Redis already
        t0 = time.perf_counter()
        result = planner.plan(instruction, scene)
        executor.execute(result.plan, instruction=instruction, planning=result, hooks=hooks)
        if i >= 2:
            direct.append(state["first"] - t0)
    conn = Connection(config, role="bench").open()
    try:
        with InProcessBus(
            conn, planner, executor, hooks=hooks, block_ms=1000, executor_thread=False
        ) as bus:
            for i in range(runs + 2):
                executor.reset()
                conn.client.set(conn.keys.scene, json.dumps(executor.scene_map()))
                state["first"] = None
                t0 = time.perf_counter()
                record = bus.run(instruction, timeout=120)
                t1 = time.perf_counter()
                assert record["status"] == "succeeded", record["message"]
                if i >= 2:
                    bus_first.append(state["first"] - t0)
                    bus_done.append(t1 - t0)
    finally:
        keys = list(conn.client.scan_iter(f"{config.prefix}*", count=1000))
        for i in range(0, len(keys), 500):
            conn.client.delete(*keys[i : i + 500])
        conn.close()
    return {
        "real_direct_to_first_tick": summary(direct),
        "real_submit_to_first_tick": summary(bus_first),
        "real_submit_to_record": summary(bus_done),
    }


def measure_thesis(config: BusConfig, limit: int | None = None) -> dict:
    """Totals of the thesis suite, direct and through the bus (see the module docstring)."""
    from langrobot.bus.inprocess import run_instruction
    from langrobot.eval.suite import load_suite
    from langrobot.pipeline import default_executor, default_planner

    tasks = list(load_suite("thesis").tasks)[:limit]
    executor = default_executor(None, viewer=False)
    conn = Connection(config, role="bench").open()
    direct_s, bus_s, same = [], [], 0
    try:
        for task in tasks:
            executor.reset(task.scene)
            planner = default_planner(task.scene)
            t0 = time.perf_counter()
            result = planner.plan(task.text, executor.scene_map(), [])
            direct = executor.execute(result.plan, instruction=task.text, planning=result)
            direct_s.append(time.perf_counter() - t0)

            executor.reset(task.scene)
            planner = default_planner(task.scene)
            t0 = time.perf_counter()
            record = run_instruction(conn, planner, executor, task.text, timeout=600)
            bus_s.append(time.perf_counter() - t0)
            same += record["status"] == direct["status"] and record["final"] == direct["final"]
    finally:
        keys = list(conn.client.scan_iter(f"{config.prefix}*", count=1000))
        for i in range(0, len(keys), 500):
            conn.client.delete(*keys[i : i + 500])
        conn.close()
        executor.cell.close()
    total_direct, total_bus = sum(direct_s), sum(bus_s)
    return {
        "tasks": len(tasks),
        "same_outcome": same,
        "direct_total_s": round(total_direct, 2),
        "redis_total_s": round(total_bus, 2),
        "overhead_pct": round(100 * (total_bus / total_direct - 1), 1),
        "per_task_overhead_ms": summary([b - d for b, d in zip(bus_s, direct_s, strict=True)]),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--runs", type=int, default=200, help="instructions per Redis")
    p.add_argument("--events", type=int, default=20, help="ticks (and events) per plan")
    p.add_argument("--redis-url", default=os.environ.get("LANGROBOT_TEST_REDIS_URL"))
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.add_argument(
        "--real",
        type=int,
        default=0,
        metavar="N",
        help="also time N runs with the real planner and MuJoCo executor",
    )
    p.add_argument(
        "--instruction",
        default="Pick up green cube and place it on red plane",
        help="instruction of the --real runs",
    )
    p.add_argument(
        "--thesis", action="store_true", help="time the thesis suite, direct vs through Redis"
    )
    p.add_argument("--limit", type=int, help="with --thesis: only the first N tasks")
    args = p.parse_args(argv)
    prefix = f"lrbench:{uuid.uuid4().hex[:8]}:"
    targets = {"embedded": BusConfig(redis_dir=tempfile.mkdtemp(prefix="lrbench-"), prefix=prefix)}
    if args.redis_url:
        targets["external"] = BusConfig(url=args.redis_url, prefix=prefix)
    if args.thesis:
        print(f"thesis suite, rules planner, MuJoCo executor; python {sys.version.split()[0]}")
        print("| Redis | tasks | same outcome | direct (s) | through Redis (s) | overhead |")
        print("|---|---|---|---|---|---|")
        thesis = {}
        for name, cfg in targets.items():
            r = thesis[name] = measure_thesis(cfg, args.limit)
            print(
                f"| {name} | {r['tasks']} | {r['same_outcome']} | {r['direct_total_s']:.1f} | "
                f"{r['redis_total_s']:.1f} | {r['overhead_pct']:+.1f}% (median "
                f"{r['per_task_overhead_ms']['median_ms']:.0f} ms per task) |",
                flush=True,
            )
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(thesis, fh, indent=2)
        return 0
    results = {name: measure(cfg, args.runs, args.events) for name, cfg in targets.items()}
    if args.real:
        for name, cfg in targets.items():
            results[name].update(measure_real(cfg, args.real, args.instruction))
    print(
        f"{args.runs} instructions, {args.events} ticks + events each; python {sys.version.split()[0]}"
    )
    print("| Redis | measure | median (ms) | p95 (ms) |\n|---|---|---|---|")
    for name, res in results.items():
        where = "embedded (unix socket)" if name == "embedded" else f"external ({args.redis_url})"
        for measure_name, s in res.items():
            print(f"| {where} | {measure_name} | {s['median_ms']:.3f} | {s['p95_ms']:.3f} |")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
