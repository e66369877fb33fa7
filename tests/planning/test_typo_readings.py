"""Generated typos (issue 21): single-edit typos of the lexicon's words in corpus
instructions the planner understands are read (the same plan as the instruction as written)
or, where the typo has meanings that fit the sentence differently, asked about. Never
another plan. The sample is seeded; ``benchmarks/typo_benchmark.py`` measures the figure on
every suite (docs/offline-planner.md)."""

from __future__ import annotations

import random
import re

import pytest

from langrobot.eval.suite import load_suite
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.lexicon import Kind, tokenize
from langrobot.planning.words.typos import single_edits

SAMPLE = 40
"""Instructions sampled from the corpus (one word of each, every kind of edit)."""


def _cases():
    rng = random.Random(21)
    tasks = [t for t in load_suite("corpus").tasks if not t.expect.refused and not t.held]
    for task in rng.sample(tasks, SAMPLE):
        words = sorted(
            {
                t.text
                for t in tokenize(task.text)
                if t.kind != Kind.UNKNOWN
                and t.text.isalpha()
                and len(t.text) >= 3
                and re.search(rf"\b{t.text}\b", task.text.lower())
            }
        )
        word = rng.choice(words)
        edits = single_edits(word)
        # one typo of each kind: a letter dropped, swapped, replaced, added
        kinds = [
            [e for e in edits if len(e) < len(word)],
            [e for e in edits if sorted(e) == sorted(word)],
            [e for e in edits if len(e) == len(word) and sorted(e) != sorted(word)],
            [e for e in edits if len(e) > len(word)],
        ]
        for typos in kinds:
            if typos:
                typo = rng.choice(typos)
                typed = re.sub(rf"\b{word}\b", typo, task.text, count=1, flags=re.IGNORECASE)
                yield pytest.param(task, typed, id=f"{task.id}-{word}-{typo}")


CASES = list(_cases())
OUTCOMES: dict[str, str] = {}


@pytest.mark.parametrize(("task", "typed"), CASES)
def test_a_typo_is_read_or_asked_never_planned_otherwise(task, typed):
    planner = RulesPlanner(task.scene)
    clean = planner.plan(task.text, task.scene_map(), list(task.history))
    got = planner.plan(typed, task.scene_map(), list(task.history))
    if "warning" in clean.plan:
        pytest.skip("the corpus task is not understood as written")
    if "warning" not in got.plan:
        OUTCOMES[typed] = "read"
        assert got.plan == clean.plan, f"{typed!r} gave another plan than {task.text!r}"
        assert got.planning["corrections"]
    elif "say which" in got.plan["warning"]:
        OUTCOMES[typed] = "asked"
    else:
        OUTCOMES[typed] = "refused"


def test_the_share_read_or_asked():
    """Runs after the cases above (same module): at least 90% read or asked."""
    if len(OUTCOMES) < len(CASES) // 2:
        pytest.skip("run with the generated cases")
    good = sum(v in ("read", "asked") for v in OUTCOMES.values())
    assert good / len(OUTCOMES) >= 0.9, {k: v for k, v in OUTCOMES.items() if v == "refused"}
