"""Planning time of the offline planner (RulesPlanner) over a task suite.

Plans every task of a suite (default: the thesis's 88 tasks) several times with
:class:`langrobot.planning.rules.RulesPlanner` and reports, per task class and
overall, the median and the 95th percentile of the time per instruction (parse +
compile + validate, as ``PlanResult.planning["seconds"]`` measures it), and the
slowest tasks. Prints a Markdown table that docs/offline-planner.md quotes.

It also times the grammar alone: reading and checking the grammar files once, with
their parse from the grammar cache (warm) and without it (parsed), and
parsing each task's tokens with every reading (``readings_of_tokens``; the best of the
repeats; tasks the screen refuses before any grammar runs are left out).

    python benchmarks/planning_benchmark.py [--suite thesis] [--repeat 5]
"""

from __future__ import annotations

import argparse
import contextlib
import platform
import statistics
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from langrobot.errors import PlanningError
from langrobot.eval.suite import load_suite
from langrobot.planning.english.grammar import ENGLISH, FILES, PHRASES, _actions, english_grammar
from langrobot.planning.peg.engine import load_grammar
from langrobot.planning.peg.syntax_cache import SyntaxCache
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.understand import read_tokens, readings_of_tokens


def percentile(values: list[float], q: float) -> float:
    """The ``q``-quantile (0..1) by linear interpolation between closest ranks."""
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    pos = (len(ordered) - 1) * q
    lo = int(pos)
    hi = min(lo + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (pos - lo)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="thesis", help="suite name or YAML path")
    parser.add_argument("--repeat", type=int, default=5, help="plans per task (the median is kept)")
    args = parser.parse_args(argv)

    suite = load_suite(args.suite)
    load_s = {}
    for label, cache in (("parsed", None), ("from the cache", "env")):
        with tempfile.TemporaryDirectory() as folder:
            cache = SyntaxCache(Path(folder), b"benchmark") if cache else None
            if cache is not None:  # warm it first
                load_grammar(ENGLISH, FILES, _actions(), PHRASES, cache=cache)
            t0 = time.perf_counter()
            load_grammar(ENGLISH, FILES, _actions(), PHRASES, cache=cache)
            load_s[label] = time.perf_counter() - t0
    english_grammar()
    parse: list[float] = []
    for task in suite.tasks:
        try:
            tokens = read_tokens(task.text)[0]
        except PlanningError:
            continue
        best = float("inf")
        for _ in range(max(1, args.repeat)):
            t0 = time.perf_counter()
            with contextlib.suppress(PlanningError):
                readings_of_tokens(tokens)
            best = min(best, time.perf_counter() - t0)
        parse.append(best)
    per_task: dict[str, float] = {}
    classes: dict[str, list[float]] = defaultdict(list)
    refused: list[str] = []
    started = time.perf_counter()
    for task in suite.tasks:
        planner = RulesPlanner(task.scene)
        times = []
        for _ in range(max(1, args.repeat)):
            result = planner.plan(task.text, task.scene_map(), list(task.history))
            times.append(float(result.planning["seconds"]))
        if result.refused:
            refused.append(task.id)
        seconds = statistics.median(times)
        per_task[task.id] = seconds
        classes[task.task_class or "-"].append(seconds)
    wall = time.perf_counter() - started

    def row(name: str, values: list[float]) -> str:
        return (
            f"| {name} | {len(values)} | {statistics.median(values) * 1000:.1f} | "
            f"{percentile(values, 0.95) * 1000:.1f} | {max(values) * 1000:.1f} |"
        )

    print(f"Suite `{args.suite}`: {len(per_task)} tasks, median of {args.repeat} runs per task")
    print(f"(Python {platform.python_version()}, {platform.machine()}; total {wall:.1f} s)\n")
    print("| class | tasks | median ms | p95 ms | max ms |")
    print("|---|---|---|---|---|")
    for name in sorted(classes):
        print(row(name, classes[name]))
    print(row("all", list(per_task.values())))
    slowest = sorted(per_task.items(), key=lambda kv: -kv[1])[:5]
    print("\nSlowest: " + ", ".join(f"{tid} {s * 1000:.1f} ms" for tid, s in slowest))
    print(f"Refused: {', '.join(refused) if refused else 'none'}")
    print(
        f"\nGrammar files read and checked in {load_s['parsed'] * 1000:.0f} ms, "
        f"{load_s['from the cache'] * 1000:.0f} ms with their parse from the cache "
        "(once per process)."
    )
    if parse:
        print(
            f"Parsing alone ({len(parse)} tasks): median {statistics.median(parse) * 1000:.2f} ms, "
            f"p95 {percentile(parse, 0.95) * 1000:.2f} ms, max {max(parse) * 1000:.2f} ms"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
