"""Request words (issue 21): "I want / I need / I'd like X at P" asks to put X there, and
"I want you to / I need to ..." asks for the clause after it, like "I would like ..."."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE


def _plan(text: str):
    return RulesPlanner(DEFAULT_SCENE).plan(text)


@pytest.mark.parametrize(
    ("wish", "plain"),
    [
        ("I want the red cubes on the red plate.", "Put the red cubes on the red plate."),
        (
            "I'd like all the blue cubes in the storage area.",
            "Put all the blue cubes in the storage area.",
        ),
        (
            "I need the green cube from the right on the blue plate.",
            "Put the green cube from the right on the blue plate.",
        ),
        ("I want you to sort the cubes.", "Sort the cubes."),
        ("I need to sort the cubes.", "Sort the cubes."),
    ],
)
def test_a_request_is_read_as_the_task_it_asks_for(wish, plain):
    got, want = _plan(wish), _plan(plain)
    assert not got.refused, got.plan["warning"]  # before: 'want' read as 'went', "i'd" unknown
    assert got.plan == want.plan
    assert "corrections" not in got.planning


def test_what_a_request_cannot_account_for_is_refused_not_dropped():
    result = _plan("I want every cube on the plate of its colour except one red cube.")
    assert result.refused and "except one red cube" in result.plan["warning"]
