"""Write ``planning/words/understood.yaml``: the shipped suites' instructions that the
offline planner plans correctly, the pool "did you mean?" suggests from (docs/asking.md).

Every task of the suites named in :data:`SOURCES` that expects a plan, needs no move
history and no held cube, and whose predicted record the checker accepts on the task's
own scene, gives its text (each text once). Set C (``generalisation_c``) is the held-out
test set: its texts are read only to leave out any that another suite repeats word for
word, so that no suggestion is a set C sentence. The refusal suites are not read.

    python scripts/understood_wordings.py            # rewrite the file
    python scripts/understood_wordings.py --check    # exit 1 when the file is out of date
"""

from __future__ import annotations

import argparse
import sys

import yaml

from langrobot.eval.checker import check, record_from_plan_result
from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.closest import UNDERSTOOD_FILE
from langrobot.planning.words.lexicon import normalize

SOURCES = ("thesis", "paraphrases", "corpus", "generalisation_a", "generalisation_b")
"""The suites read; never ``generalisation_c`` (held out) nor ``refusals``."""
HELD_OUT = "generalisation_c"
"""The held-out suite: its texts never enter the pool."""

HEADER = """\
# Instructions the offline planner plans correctly, from the shipped suites {sources}
# (a task that expects a plan, with no history and no held cube, whose predicted record
# the checker accepts on its own scene). "Did you mean?" suggests from these and from
# english/wordings.yaml (langrobot.planning.words.closest). No set C sentence is among them.
# Written by scripts/understood_wordings.py; do not edit by hand.
"""


def understood() -> list[str]:
    out: list[str] = []
    seen: set[str] = {normalize(t.text) for t in load_suite(HELD_OUT).tasks}
    for name in SOURCES:
        for task in load_suite(name).tasks:
            expect = task.expect
            if expect is None or expect.refused or task.history or task.held:
                continue
            key = normalize(task.text)
            if key in seen:
                continue
            result = RulesPlanner(task.scene).plan(task.text, task.scene_map())
            record = record_from_plan_result(result, task.scene, instruction=task.text)
            if not result.refused and check(expect, record).ok:
                seen.add(key)
                out.append(task.text)
    return out


def render(texts: list[str]) -> str:
    body = yaml.safe_dump({"understood": texts}, allow_unicode=True, width=1000, sort_keys=False)
    return HEADER.format(sources=", ".join(SOURCES)) + body


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--check", action="store_true", help="only check the file is up to date")
    args = p.parse_args(argv)
    text = render(understood())
    if args.check:
        current = UNDERSTOOD_FILE.read_text(encoding="utf-8") if UNDERSTOOD_FILE.exists() else ""
        if current != text:
            print(f"{UNDERSTOOD_FILE} is out of date: run scripts/understood_wordings.py")
            return 1
        print(f"{UNDERSTOOD_FILE} is up to date")
        return 0
    UNDERSTOOD_FILE.write_text(text, encoding="utf-8")
    print(f"{text.count(chr(10) + '- ')} instructions written to {UNDERSTOOD_FILE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
