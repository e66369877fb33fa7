"""Every accepted instruction's program accounts for its content words.

A rule that consumes a word must carry its meaning into the program. The test checks this
from the outside, so that it holds for any grammar: for every instruction the planner
accepts, each negation, exception, limit, number, colour, zone and order word is changed
(a negation or exception word deleted, a number, colour, zone or order word replaced by
another of its class) and the instruction planned again. The result must differ: another
program, or a refusal. If it does not, the word's meaning was dropped somewhere.

"only" is not mutated: in every accepted wording it is emphasis over a phrase that already
limits ("move only the top red cube", "use one cube per colour only", "only then"); the
limits it could carry are the phrase's own (count, colour, place), which are mutated.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator

import pytest

from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import PlanResult

SUITES = ("thesis", "paraphrases", "generalisation_a", "corpus")
"""The suites whose accepted instructions are checked (add new corpus files here)."""

DELETE = {
    "negation": ["not", "never", "no", "don't", "dont", "without", "nothing", "non"],
    "exception": ["except", "excluding", "other than", "apart from", "but not", "unless"],
    "limit": ["at least", "at most", "exactly"],
}
"""Words whose deletion must change the program (don't -> do)."""

REPLACE = {
    "number": {"one": "two", "two": "three", "three": "two", "four": "two", "single": "two"},
    "digit": {"1": "2", "2": "3", "3": "2"},
    "colour": {"red": "green", "green": "blue", "blue": "red"},
    "plural colour": {"reds": "greens", "greens": "blues", "blues": "reds"},
    "zone": {
        "left": "right",
        "right": "left",
        "center": "left",
        "centre": "left",
        "middle": "left",
    },
    "position": {"top": "bottom", "bottom": "top"},
    "order": {"first": "last", "last": "first", "before": "after", "after": "before"},
}
"""Words whose replacement by another of their class must change the program."""


def mutations(text: str) -> Iterator[tuple[str, str, str]]:
    """(class, word, mutated text) for every content word of the classes above."""
    for cls, words in DELETE.items():
        for word in words:
            for m in re.finditer(r"(?i)\b" + re.escape(word) + r"\b", text):
                rep = "do" if word in ("don't", "dont") else ""
                yield cls, word, text[: m.start()] + rep + text[m.end() :]
    for cls, table in REPLACE.items():
        for word, rep in table.items():
            for m in re.finditer(r"(?i)\b" + re.escape(word) + r"\b", text):
                yield cls, word, text[: m.start()] + rep + text[m.end() :]


def outcome(result: PlanResult) -> str:
    if result.refused or result.program is None:
        return "refused"
    return json.dumps({k: v for k, v in result.program.items() if k != "text"}, sort_keys=True)


def accepted() -> list[tuple[str, str, RulesPlanner]]:
    out = []
    for name in SUITES:
        for task in load_suite(name).tasks:
            planner = RulesPlanner(task.scene) if task.scene is not None else RulesPlanner()
            if not planner.plan(task.text, None).refused:
                out.append((f"{name}:{task.id}", task.text, planner))
    return out


ACCEPTED = accepted()


def test_the_check_has_instructions_to_check():
    assert len(ACCEPTED) >= 150


@pytest.mark.parametrize(("task", "text", "planner"), ACCEPTED, ids=[a[0] for a in ACCEPTED])
def test_every_negation_exception_limit_and_value_is_accounted_for(task, text, planner):
    base = outcome(planner.plan(text, None))
    dropped = []
    for cls, word, mutated in mutations(text):
        if outcome(planner.plan(mutated, None)) == base:
            dropped.append(f"{cls} {word!r}: {mutated!r} gives the same program")
    assert not dropped, f"{task}: " + "; ".join(dropped)


@pytest.mark.parametrize(
    ("text", "mutated"),
    [
        # the wordings that dropped a meaning before this test existed
        (
            "Build one mixed stack on red plane in order red, green, blue.",
            "Build two mixed stack on red plane in order red, green, blue.",
        ),
        (
            "Sort all cubes. Then move one top cube from red plane stack to green plane.",
            "Sort all cubes. Then move one bottom cube from red plane stack to green plane.",
        ),
        (
            "Sort all cubes by color. Complete the blue plane first, then the green plane.",
            "Sort all cubes by color. Complete the blue plane last, then the green plane.",
        ),
        (
            "Complete color sorting first. Then unstack one cube from each color stack and place "
            "all three removed cubes on random surface positions in order red, green, blue.",
            "Complete color sorting last. Then unstack one cube from each color stack and place "
            "all two removed cubes on random surface positions in order red, green, blue.",
        ),
    ],
)
def test_fixed_drops_are_refused(text: str, mutated: str):
    planner = RulesPlanner()
    assert not planner.plan(text, None).refused
    assert planner.plan(mutated, None).refused
