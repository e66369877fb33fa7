"""Refusal reasons are written for people (issue 23, "Text a person reads"): no Python
list, tuple or dict reprs, no enum reprs, no program field names or labels, no ``None``.

Every task of the shipped suites is planned on its scene with its history, and so is
every reordering of the sentences of a task with two to four sentences (as
scripts/planner_outcomes.py does); held-out set C is left out. The helpers that put
program values in words are tested on their own too.
"""

from __future__ import annotations

import itertools
import re

import pytest

from langrobot.eval.suite import BUILTIN_SUITES, load_suite
from langrobot.planning.program import CubeSet, Source, Target
from langrobot.planning.program.phrasing import (
    at_places_in_words,
    cubes_in_words,
    in_words,
    place_in_words,
)
from langrobot.planning.program.vocabulary import HistoryLabel
from langrobot.planning.rules import RulesPlanner
from langrobot.world.locations import Color

HELD_OUT = "generalisation_c"

INTERNAL = re.compile(
    r"""\[\s*['"]      # a list repr: ['green', 'blue']
    | \(\s*['"][^'"]*['"],   # a tuple repr: ('green', 'blue') (not a quote in brackets)
    | \{\s*['"][^'"]*['"]:   # a dict repr: {'zone': ...}
    | \b[A-Z][a-z]+\.[A-Z_]{2,}\b   # an enum repr: Color.RED, Target.MATCHING
    | <[A-Za-z_.]+[:\s>]   # an object repr: <Color.RED: 'red'>
    | \bNone\b
    | \b[a-z]+_[a-z_]+\b   # a field name: on_top, target_loc, last_instruction
    | 'c\d+'          # a builder label: 'c1'
    | \b[a-z_]+=       # a keyword argument: zone=...
    """,
    re.VERBOSE,
)


def _instructions():
    """(id, text, task): every task of the shipped suites but the held-out one, and every
    sentence order of its short multi-sentence tasks."""
    out = []
    for name in BUILTIN_SUITES:
        if name == HELD_OUT:
            continue
        for task in load_suite(name).tasks:
            out.append((f"{name}:{task.id}", task.text, task))
            parts = [p.strip() for p in task.text.split(". ") if p.strip()]
            if 1 < len(parts) <= 4:
                for k, perm in enumerate(itertools.permutations(parts)):
                    out.append((f"{name}:{task.id}:order{k}", ". ".join(perm), task))
    return out


def test_no_refusal_of_the_suites_shows_internal_text():
    refusals = 0
    shown = []
    for key, text, task in _instructions():
        result = RulesPlanner(task.scene).plan(text, task.scene_map(), list(task.history))
        warning = result.plan.get("warning")
        if warning is None:
            continue
        refusals += 1
        if INTERNAL.search(warning):
            shown.append(f"{key}: {warning}")
    assert refusals > 100, "the suites should give many refusals to read"
    assert not shown, "refusals with internal text:\n" + "\n".join(shown)


@pytest.mark.parametrize(
    "text",
    [
        "step 2 (stack on storage area): the order ['green', 'blue'] needs 1 blue cube(s)",
        "needs at least one cube from storage area of 'c1' not already there",
        "the colour is Color.RED",
        "the colour is <Color.RED: 'red'>",
        "set on_top: true",
        "zone=center",
        "expected None",
        "the colours ('green', 'blue')",
        "the step {'op': 'move'}",
    ],
)
def test_the_scan_catches_internal_text(text):
    assert INTERNAL.search(text)


@pytest.mark.parametrize(
    "text",
    [
        "step 2 (stack on the storage area): stacking green, then blue needs 1 blue cube(s)",
        "'the green cube': there is no green cube in the left zone",
        "the top of the storage area is red (red-1), not blue; only the top cube can be taken",
        "'the blue cube' is ambiguous: the scene has 2 such cubes; say which one",
        "the instruction tries to change the planner's rules ('pretend'); only tasks",
    ],
)
def test_the_scan_lets_words_pass(text):
    assert not INTERNAL.search(text)


def test_lists_in_words():
    assert in_words([]) == ""
    assert in_words(["green"]) == "green"
    assert in_words(["green", "blue"]) == "green and blue"
    assert in_words(["red", "green", "blue"], "or") == "red, green or blue"
    assert in_words(["red", "green", "blue"], "then") == "red, then green, then blue"


def test_places_by_their_names():
    assert place_in_words(Source.LEFT) == "the left zone"
    assert place_in_words(Source.RED_PLANE) == "the red plane"
    assert place_in_words(Source.SURFACE) == "the free surface"
    assert place_in_words(Target.MATCHING) == "each cube's own plate"
    assert at_places_in_words([Source.CENTER, Source.BLUE_PLANE]) == (
        "in the center zone or on the blue plane"
    )


def test_cube_selections_without_labels():
    assert cubes_in_words(CubeSet()) == "cube"
    assert cubes_in_words(CubeSet(colors=(Color.RED, Color.BLUE))) == "red or blue cube"
    bound = cubes_in_words(CubeSet(sources=(Source.STORAGE,), ref="c1"))
    assert bound == "cube from the storage area (of those an earlier step moved)"
    last = cubes_in_words(CubeSet(ref=HistoryLabel.LAST_INSTRUCTION.value))
    assert "last_instruction" not in last and "previous instruction" in last
