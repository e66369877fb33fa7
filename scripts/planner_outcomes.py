"""The offline planner's outcome for every instruction of the shipped suites, for
comparing two versions of the grammar (a rule moved from code into a grammar file must
give the same programs and refusals).

Every suite task is planned on its scene with its history, and so is every reordering
of the sentences of a task that has two to four sentences (notes before and after the
clauses they limit). Each outcome is one JSON line: id, text, program and plan (a
refusal's plan carries its reason).

    python scripts/planner_outcomes.py OUT.jsonl                # with the installed code
    python scripts/planner_outcomes.py --compare OLD.jsonl NEW.jsonl
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from pathlib import Path

from langrobot.eval.suite import BUILTIN_SUITES, load_suite
from langrobot.planning.rules import RulesPlanner

MAX_REORDERINGS = 3000


def instructions() -> list[tuple[str, str, object]]:
    """(id, text, task) for every task and every sentence order of short multi-sentence
    tasks."""
    out = []
    for name in BUILTIN_SUITES:
        for task in load_suite(name).tasks:
            out.append((f"{name}:{task.id}", task.text, task))
    reordered = []
    for key, text, task in out:
        parts = [p.strip() for p in text.split(". ") if p.strip()]
        if 1 < len(parts) <= 4:
            for k, perm in enumerate(itertools.permutations(parts)):
                reordered.append((f"{key}:order{k}", ". ".join(perm), task))
    return out + reordered[:MAX_REORDERINGS]


def dump(path: Path) -> int:
    with path.open("w") as fh:
        rows = instructions()
        for key, text, task in rows:
            result = RulesPlanner(task.scene).plan(text, task.scene_map(), list(task.history))
            row = {"id": key, "text": text, "program": result.program, "plan": result.plan}
            fh.write(json.dumps(row, sort_keys=True, default=str) + "\n")
    print(f"{len(rows)} outcomes written to {path}")
    return 0


def compare(old: Path, new: Path, show: int = 20) -> int:
    a = [json.loads(line) for line in old.read_text().splitlines()]
    b = [json.loads(line) for line in new.read_text().splitlines()]
    if [r["id"] for r in a] != [r["id"] for r in b]:
        print("the two files do not list the same instructions (different suites?)")
        return 2
    differ = [(x, y) for x, y in zip(a, b, strict=True) if x != y]
    plans = sum(x["plan"] != y["plan"] for x, y in differ)
    print(f"{len(a)} instructions: {len(differ)} differ ({plans} in the plan or refusal)")
    for x, y in differ[:show]:
        print(f"{x['id']}: {x['text'][:160]}")
        print(f"  old: {json.dumps(x['plan'])[:240]}")
        print(f"  new: {json.dumps(y['plan'])[:240]}")
        if x["plan"] == y["plan"]:
            print("  (same plan; the programs differ)")
    return 1 if differ else 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out", nargs="?", type=Path, help="write the outcomes here")
    p.add_argument("--compare", nargs=2, type=Path, metavar=("OLD", "NEW"))
    args = p.parse_args(argv)
    if args.compare:
        return compare(*args.compare)
    if args.out is None:
        p.error("give OUT.jsonl, or --compare OLD NEW")
    return dump(args.out)


if __name__ == "__main__":
    sys.exit(main())
