"""Wall time of a suite: run directly, and through Redis with 1 and with 2 workers (docs/bench.md).

- ``direct``: the same jobs in this process, one cell, no Redis
  (``langrobot.eval.bench.runner.run_direct``): planning and execution only;
- ``1 worker`` / ``2 workers``: ``run_bench`` as ``langrobot bench --workers N`` runs
  it: the jobs queued in Redis, N ``langrobot worker`` processes started (their
  start-up included), every record judged and written as it arrives. Measured from
  queueing the jobs to the last record (the summary's ``wall_seconds``); the report
  and plots come after and are not counted.

The machine's load average is printed with each variant: on a shared machine the
figures follow the load more than the code.

    python benchmarks/bench_benchmark.py [--suite thesis] [--seeds S] [--noise-mm MM]
        [--variants direct,1,2] [--redis-url URL] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from langrobot.bus.connection import BusConfig, Connection
from langrobot.eval.bench.coordinator import BenchOptions, run_bench
from langrobot.eval.bench.jobs import PlannerKind, make_jobs, parse_noise, parse_seeds
from langrobot.eval.bench.judge import Outcome, judge
from langrobot.eval.bench.runner import run_direct
from langrobot.eval.suite import load_suite


def _load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def direct(suite, seeds, levels) -> dict:
    jobs = make_jobs(suite, "direct", seeds=seeds, noise_levels=levels, planner=PlannerKind.RULES)
    load0 = _load()
    t0 = time.perf_counter()
    correct = 0
    for job, record, _seconds in run_direct(jobs):
        correct += judge(suite.task(job.task_id).expect, record).outcome is Outcome.CORRECT
    wall = time.perf_counter() - t0
    return {"variant": "direct", "runs": len(jobs), "correct": correct, "wall_seconds": wall,
            "load_before": load0, "load_after": _load()}  # fmt: skip


def through_redis(conn, suite, seeds, levels, workers: int) -> dict:
    load0 = _load()
    with tempfile.TemporaryDirectory() as out:
        options = BenchOptions(
            suite=suite, out=Path(out), seeds=seeds, noise_levels=levels, workers=workers,
            progress=False,
        )  # fmt: skip
        s = run_bench(conn, options).summary
    return {"variant": f"{workers} worker" + ("s" if workers > 1 else ""),
            "runs": s["totals"]["runs"], "correct": s["totals"]["correct"],
            "wall_seconds": s["wall_seconds"], "load_before": load0, "load_after": _load()}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="thesis")
    ap.add_argument("--seeds", default=None)
    ap.add_argument("--noise-mm", default="0")
    ap.add_argument("--variants", default="direct,1,2", help="direct and/or worker counts")
    ap.add_argument("--redis-url", default=None, help="default: an embedded server of its own")
    ap.add_argument("--json", default=None, help="write the rows to this file")
    args = ap.parse_args()
    suite = load_suite(args.suite)
    seeds = parse_seeds(args.seeds) if args.seeds else None
    levels = parse_noise(args.noise_mm)
    rows = []
    with tempfile.TemporaryDirectory() as redis_dir:
        config = BusConfig(url=args.redis_url, prefix="benchmark:", redis_dir=redis_dir)
        with Connection(config, role="benchmark").open() as conn:
            for variant in args.variants.split(","):
                if variant == "direct":
                    row = direct(suite, seeds, levels)
                else:
                    row = through_redis(conn, suite, seeds, levels, int(variant))
                rows.append(row)
                print(
                    f"{row['variant']:>9}: {row['runs']} runs, {row['correct']} correct, "
                    f"{row['wall_seconds']:.1f} s (load {row['load_before']} -> "
                    f"{row['load_after']})",
                    flush=True,
                )
    base = {r["variant"]: r["wall_seconds"] for r in rows}
    print()
    print(
        "| variant | runs | correct | wall time (s) | vs direct | vs 1 worker | load (1/5/15 min) before -> after |"
    )
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        vs_direct = f"{r['wall_seconds'] / base['direct']:.2f}x" if "direct" in base else "-"
        vs_one = (
            f"{base['1 worker'] / r['wall_seconds']:.2f}x faster" if "1 worker" in base else "-"
        )
        print(f"| {r['variant']} | {r['runs']} | {r['correct']} | {r['wall_seconds']:.1f} | "
              f"{vs_direct} | {vs_one} | {r['load_before']} -> {r['load_after']} |")  # fmt: skip
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
