"""Did you mean? How often the offline planner's suggestions include the intended meaning.

Plans every task of a suite that expects a plan on its own scene (with its history) with
the offline planner, and keeps those it refuses. For each refusal that carries a question
(a "did you mean?" for words not understood; "which reading?" or "what is missing?" for
the others), every choice is re-planned through the validator and its predicted record is
judged by the suite's checker: the refusal is **hit** when the checker accepts one of its
choices, as the bench's ``asked`` outcome does (docs/bench.md).

    python benchmarks/suggest_benchmark.py [--suite generalisation_c] [-v]

Prints a Markdown table that docs/asking.md quotes; ``-v`` lists each refusal with its
choices. The suite is only measured: no rule and no wording is taken from it.
"""

from __future__ import annotations

import argparse
import sys
import time

# a sibling script (the benchmarks run from their folder): the commit the figures are of
from generalisation_benchmark import checkout_commit

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import SuiteTask, load_suite
from langrobot.planning.choosing import plan_choice
from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import QuestionKind, RefusalKind


def measure(task: SuiteTask) -> tuple[str, str, list[tuple[str, bool]]] | None:
    """For a task the planner refuses: (refusal kind, question kind or "none", [(choice,
    whether the checker accepts it)]); None when the planner does not refuse it."""
    planner = RulesPlanner(task.scene)
    history = list(task.history)
    result = planner.plan(task.text, task.scene_map(), history)
    if not result.refused:
        return None
    kind = (result.refusal_kind or RefusalKind.IMPOSSIBLE).value
    question = result.question
    if question is None:
        return kind, "none", []
    judged = []
    for n, choice in enumerate(question.choices, start=1):
        chosen = plan_choice(planner, task.scene, question, n, task.scene_map(), history)
        record = record_from_plan_result(chosen, task.scene, instruction=task.text)
        assert task.expect is not None
        judged.append((choice.label, check(task.expect, record).ok))
    return kind, question.kind.value, judged


def _share(hit: int, n: int) -> str:
    return f"{hit}/{n} ({100 * hit / n:.0f}%)" if n else "0/0"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="generalisation_c", help="suite name or YAML path")
    parser.add_argument("-v", "--verbose", action="store_true", help="each refusal's choices")
    args = parser.parse_args(argv)

    suite = load_suite(args.suite)
    started = time.perf_counter()
    rows: list[tuple[SuiteTask, str, str, list[tuple[str, bool]]]] = []
    planned = 0
    for task in suite.tasks:
        if task.expect is None or task.expect.refused:
            continue
        planned += 1
        got = measure(task)
        if got is not None:
            rows.append((task, *got))
    seconds = time.perf_counter() - started
    if args.verbose:
        for task, kind, qkind, judged in rows:
            hit = any(ok for _, ok in judged)
            print(f"{task.id:8} {kind:15} {qkind:14} {'HIT ' if hit else 'miss'} {task.text}")
            for label, ok in judged:
                print(f"           {'+' if ok else '-'} {label}")
        print()

    not_understood = [r for r in rows if r[1] == RefusalKind.NOT_UNDERSTOOD.value]
    dym = [r for r in not_understood if r[2] == QuestionKind.DID_YOU_MEAN.value]
    others = [r for r in rows if r[1] != RefusalKind.NOT_UNDERSTOOD.value]

    def hits(group: list) -> int:
        return sum(any(ok for _, ok in r[3]) for r in group)

    print(
        f"Suite `{suite.name}` at commit {checkout_commit()}: {planned} tasks expect a plan, "
        f"{len(rows)} are refused ({len(not_understood)} not understood); "
        f"{seconds:.1f} s\n"
    )
    print("| refusals | with a question | a choice is the intended meaning |")
    print("|---|---|---|")
    print(
        f"| not understood ({len(not_understood)}): did you mean? | "
        f"{len(dym)} | **{_share(hits(not_understood), len(not_understood))}** |"
    )
    print(
        f"| understood, refused ({len(others)}): which reading? / what is missing? | "
        f"{sum(r[2] != 'none' for r in others)} | {_share(hits(others), len(others))} |"
    )
    print(
        f"| all refused ({len(rows)}) | {sum(r[2] != 'none' for r in rows)} | "
        f"{_share(hits(rows), len(rows))} |"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
