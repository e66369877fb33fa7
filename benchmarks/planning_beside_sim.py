"""Planning time of the offline planner beside the simulation, in one process.

Plans the first ``--tasks`` jobs of the thesis bench (seed 0) three ways, in one process:
``cold`` (the first plan of each in a fresh process: nothing imported or cached yet),
``alone`` (again, warm, without a simulation) and ``beside`` (through
:func:`langrobot.eval.bench.runner.run_direct`: the cell is reset, each job planned and
then executed in MuJoCo, as a bench worker does). For each it prints the wall-clock
``planning.seconds`` the run records carry and the planning thread's own CPU time, and,
beside the simulation, the garbage collector's pauses inside planning (docs/bench.md
"Planning time inside bench").

    python benchmarks/planning_beside_sim.py [--tasks 20]
"""

from __future__ import annotations

import argparse
import gc
import statistics
import threading
import time
from typing import Any

from langrobot.eval.bench.jobs import BenchJob, make_jobs
from langrobot.eval.bench.runner import make_planner, run_direct
from langrobot.eval.suite import load_suite
from langrobot.pipeline import PlannerKind
from langrobot.planning.rules import RulesPlanner


class _Pauses:
    """Time the collector spends inside planning (gc.callbacks)."""

    def __init__(self) -> None:
        self.total = 0.0
        self._t0 = 0.0

    def __call__(self, phase: str, info: dict[str, Any]) -> None:
        if phase == "start":
            self._t0 = time.perf_counter()
        else:
            self.total += time.perf_counter() - self._t0


class _Timed:
    """A planner that notes each plan's wall time, thread CPU time, gc pauses and threads."""

    def __init__(self, inner: Any, rows: list[tuple[float, float, float, int]], pauses: _Pauses):
        self.inner, self.rows, self.pauses = inner, rows, pauses

    def plan(self, *args: Any) -> Any:
        g0, c0 = self.pauses.total, time.thread_time()
        result = self.inner.plan(*args)
        cpu = time.thread_time() - c0
        seconds = float(result.planning["seconds"])
        self.rows.append((seconds, cpu, self.pauses.total - g0, threading.active_count()))
        return result


def _plan_alone(
    jobs: list[BenchJob], rows: list[tuple[float, float, float, int]], pauses: _Pauses
) -> None:
    for job in jobs:
        planner = _Timed(RulesPlanner(job.scene_spec()), rows, pauses)
        planner.plan(job.text, None, [dict(m) for m in job.history])


def _line(name: str, rows: list[tuple[float, float, float, int]]) -> str:
    wall = [r[0] * 1000 for r in rows]
    cpu = [r[1] * 1000 for r in rows]
    gcs = [r[2] * 1000 for r in rows]
    return (
        f"| {name} | {statistics.median(wall):.1f} | {max(wall):.1f} | "
        f"{statistics.median(cpu):.1f} | {max(cpu):.1f} | {sum(gcs):.1f} | {max(r[3] for r in rows)} |"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", type=int, default=20, help="thesis jobs (seed 0) to run")
    args = parser.parse_args()
    jobs = make_jobs(
        load_suite("thesis"), "beside", seeds=[0], noise_levels=[0.0], planner=PlannerKind.RULES
    )[: args.tasks]
    cold: list[tuple[float, float, float, int]] = []
    alone: list[tuple[float, float, float, int]] = []
    beside: list[tuple[float, float, float, int]] = []
    pauses = _Pauses()
    gc.callbacks.append(pauses)
    _plan_alone(jobs, cold, pauses)
    _plan_alone(jobs, alone, pauses)
    for _ in run_direct(
        jobs, planner_factory=lambda kind, scene: _Timed(make_planner(kind, scene), beside, pauses)
    ):
        pass
    gc.callbacks.remove(pauses)
    print(f"{len(jobs)} thesis jobs, seed 0; ms per plan")
    print(
        "| planning | wall median | wall max | thread CPU median | thread CPU max | gc total | threads |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, rows in (("cold", cold), ("alone", alone), ("beside the simulation", beside)):
        print(_line(name, rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
