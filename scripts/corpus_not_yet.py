"""Rewrite tests/planning/<suite>_not_yet.yaml from the offline planner's current outcomes.

The corpus by default; ``--suite generalisation_a|b|c`` for the generalisation sets
(tests/planning/test_suite_generalisation.py).

Tasks that now pass leave the list; tasks that do not pass keep their reason (a reason
written by hand stays), new ones get the planner's refusal or the checker's failures, and
wrong executions are marked WRONG. Prints the figure (correct / refused / wrong).

    python scripts/corpus_not_yet.py [--suite corpus] [--check]
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

import yaml

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner

TESTS = Path(__file__).resolve().parents[1] / "tests" / "planning"
HEADER = """\
# {what} tasks the offline planner does not pass yet ({test}
# runs them as strict xfails). Remove a line when the task passes (scripts/corpus_not_yet.py
# rewrites the list). WRONG marks a wrong execution (a plan the checker rejects): the worst
# outcome, to be fixed first.
"""


def header(suite: str) -> str:
    """The list file's opening comment for ``suite``."""
    if suite == "corpus":
        return HEADER.format(what="Corpus", test="tests/planning/test_suite_corpus.py")
    return HEADER.format(
        what=f"Suite {suite!r}", test="tests/planning/test_suite_generalisation.py"
    )


def outcome(task) -> tuple[str, str]:
    result = RulesPlanner(task.scene).plan(task.text, task.scene_map(), list(task.history))
    verdict = check(task.expect, record_from_plan_result(result, task.scene))
    if verdict.ok:
        return "correct", ""
    if "warning" in result.plan:
        why = result.plan["warning"].removeprefix("instruction unclear or invalid: ")
        return "refused", "refused: " + why[:150]
    why = (
        "planned where a refusal was expected"
        if task.expect.refused
        else "; ".join(verdict.failures)
    )
    return "wrong", "WRONG: " + why[:150]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="corpus", help="a shipped suite's name")
    parser.add_argument("--check", action="store_true", help="only report; exit 1 if stale")
    args = parser.parse_args(argv)
    list_file = TESTS / f"{args.suite}_not_yet.yaml"
    old: dict[str, str] = yaml.safe_load(list_file.read_text()) or {} if list_file.exists() else {}
    suite = load_suite(args.suite)
    counts: Counter[str] = Counter()
    new: dict[str, str] = {}
    for task in suite.tasks:
        kind, why = outcome(task)
        counts[kind] += 1
        if kind == "correct":
            continue
        kept = old.get(task.id)
        same_kind = kept is not None and kept.startswith("WRONG") == (kind == "wrong")
        new[task.id] = kept if same_kind else why
    print(
        f"{args.suite}: {counts['correct']} correct, {counts['refused']} refused, {counts['wrong']} wrong "
        f"of {len(suite)}"
    )
    if args.check:
        return 0 if new == old else 1
    lines = [header(args.suite).rstrip("\n")]
    lines += [
        f"{k}: {yaml.safe_dump(v, width=10_000).strip().removesuffix('...').strip()}"
        for k, v in new.items()
    ]
    list_file.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
