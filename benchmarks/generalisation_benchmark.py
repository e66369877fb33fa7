"""Outcomes of the offline planner (RulesPlanner) on a suite: the honest measure.

Plans every task of a suite once on its own scene and judges the predicted record
(the validator's dry run) with the project's checker:

- **correct**: the checker accepts it (for a task that expects a refusal: refused
  with one of the expected keywords);
- **refused**: a plan was expected, the planner refused;
- **wrong**: a plan was made but the checker rejects it, or a plan was made where
  a refusal was expected (the worst outcome: it would move the robot wrongly).

A refusal whose reason misses the expected keywords counts as correct-but-noted
(``refused (other reason)``), since nothing moves.

    python benchmarks/generalisation_benchmark.py --suite generalisation_a [-v]

Prints a Markdown summary that docs/offline-planner.md quotes, and with ``-v`` one
line per task.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections import Counter
from pathlib import Path

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import SuiteTask, load_suite
from langrobot.planning.rules import RulesPlanner

OUTCOMES = ("correct", "refused", "wrong")


def judge(task: SuiteTask) -> tuple[str, str]:
    """The outcome of one task and a short explanation."""
    result = RulesPlanner(task.scene).plan(task.text, task.scene_map(), list(task.history))
    record = record_from_plan_result(result, task.scene, instruction=task.text)
    verdict = check(task.expect, record)
    refused = "warning" in result.plan
    if verdict.ok:
        return "correct", ""
    if task.expect is not None and task.expect.refused:
        if refused:  # refused, but for another reason than the expected one
            return "correct", "other reason: " + result.plan["warning"]
        return "wrong", "planned where a refusal was expected"
    if refused:
        return "refused", result.plan["warning"]
    return "wrong", "; ".join(verdict.failures)


def checkout_commit() -> str:
    """The short hash of the checkout's HEAD (``unknown`` outside a git checkout)."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
            cwd=Path(__file__).parent,
        )
        return out.stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", required=True, help="suite name or YAML path")
    parser.add_argument("-v", "--verbose", action="store_true", help="one line per task")
    args = parser.parse_args(argv)

    suite = load_suite(args.suite)
    counts: Counter[str] = Counter()
    expect_refusal = 0
    lines = []
    for task in suite.tasks:
        if task.expect is None:
            continue
        outcome, why = judge(task)
        counts[outcome] += 1
        expect_refusal += bool(task.expect.refused)
        lines.append(
            f"{task.id:8} {outcome:8} {task.text}" + (f"\n         -> {why}" if why else "")
        )
    total = sum(counts.values())
    if args.verbose:
        print("\n".join(lines) + "\n")
    print(
        f"Suite `{suite.name}` at commit {checkout_commit()}: {total} tasks "
        f"({total - expect_refusal} expect a plan, {expect_refusal} a refusal)\n"
    )
    print("| outcome | tasks | share |")
    print("|---|---|---|")
    for outcome in OUTCOMES:
        print(f"| {outcome} | {counts[outcome]} | {100 * counts[outcome] / max(total, 1):.1f}% |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
