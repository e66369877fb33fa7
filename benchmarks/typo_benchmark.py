"""Misspelt words in instructions the offline planner understands: the share read or asked.

For every instruction of the shipped suites that the planner turns into a plan, every word
of the lexicon in it (three letters or more) is given single-edit typos (a letter dropped,
doubled, replaced, or two letters swapped), seeded; a typo that is itself a vocabulary word
is skipped (a real-word error cannot be seen). Each typed instruction is planned again:

- **read**: the same plan as the instruction as written;
- **asked**: refused with a question naming the readings (the word has meanings that fit);
- **refused**: any other refusal (the typo was not read);
- **wrong**: another plan (the typo was read as another word that fits).

    python benchmarks/typo_benchmark.py [--suite corpus] [--per-word 4] [-v]
"""

from __future__ import annotations

import argparse
import random
import sys
from collections import Counter
from collections.abc import Iterator

from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.lexicon import Kind, tokenize
from langrobot.planning.words.typos import single_edits

ASKED = "say which"


def typed_cases(
    suite: str, per_word: int, seed: int = 21
) -> Iterator[tuple[str, str, str, object]]:
    """(task id, typed text, the word, task) for the understood tasks of ``suite``."""
    rng = random.Random(seed)
    for task in load_suite(suite).tasks:
        if task.expect is not None and task.expect.refused:
            continue
        words = {
            t.text
            for t in tokenize(task.text)
            if t.kind not in (Kind.UNKNOWN, Kind.PUNCT) and len(t.text) >= 3 and t.text.isalpha()
        }
        for word in sorted(words):
            if word not in task.text.lower():
                continue  # normalised ("colour" -> "color"): the word as typed differs
            edits = single_edits(word)
            for typo in rng.sample(edits, min(per_word, len(edits))):
                yield task.id, _replace_word(task.text, word, typo), f"{word}->{typo}", task


def _replace_word(text: str, word: str, typo: str) -> str:
    low = text.lower()
    at = low.find(word)
    while at >= 0:
        before = low[at - 1] if at else " "
        after = low[at + len(word)] if at + len(word) < len(low) else " "
        if not before.isalpha() and not after.isalpha():
            return text[:at] + typo + text[at + len(word) :]
        at = low.find(word, at + 1)
    return text


def outcome(task, typed: str, clean_plan) -> str:
    result = RulesPlanner(task.scene).plan(typed, task.scene_map(), list(task.history))
    if "warning" in result.plan:
        return "asked" if ASKED in result.plan["warning"] else "refused"
    return "read" if result.plan == clean_plan else "wrong"


def measure(suite: str, per_word: int, verbose: bool = False) -> Counter[str]:
    counts: Counter[str] = Counter()
    clean: dict[str, object] = {}
    for task_id, typed, change, task in typed_cases(suite, per_word):
        if task_id not in clean:
            result = RulesPlanner(task.scene).plan(task.text, task.scene_map(), list(task.history))
            clean[task_id] = None if "warning" in result.plan else result.plan
        if clean[task_id] is None:
            continue  # the planner does not understand the instruction as written
        kind = outcome(task, typed, clean[task_id])
        counts[kind] += 1
        if verbose and kind in ("refused", "wrong"):
            print(f"{task_id:6} {kind:8} {change:22} {typed}")
    return counts


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="corpus")
    parser.add_argument("--per-word", type=int, default=4)
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args(argv)
    counts = measure(args.suite, args.per_word, args.verbose)
    total = sum(counts.values())
    print(f"{args.suite}: {total} typed instructions")
    for kind in ("read", "asked", "refused", "wrong"):
        print(f"  {kind:8} {counts[kind]:5} ({100 * counts[kind] / max(total, 1):.1f}%)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
