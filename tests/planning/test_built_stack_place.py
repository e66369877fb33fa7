"""'The mixed stack on the blue plate' restates where an earlier clause built the stack:
the plate is checked, not dropped (before, the words were consumed and ignored)."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner

BUILD = "Build a mixed stack on the red plane in order red, green, blue. "


def test_the_built_stack_on_its_own_plate_is_fine():
    for rest in (
        "Then move one cube from that mixed stack on the red plane to the storage area.",
        "Then move one cube from that mixed stack to the storage area.",
    ):
        result = RulesPlanner().plan(BUILD + rest)
        assert not result.refused, result.plan
        last = result.validation["predicted_moves"][-1]
        assert (last["cube"], last["from"], last["to"]) == ("blue-1", "red plane", "storage area")


@pytest.mark.parametrize("where", ["on the blue plane", "on the storage area", "in the left zone"])
def test_the_built_stack_said_to_be_elsewhere_is_refused(where):
    result = RulesPlanner().plan(
        BUILD + f"Then move one cube from that mixed stack {where} to the storage area."
    )
    assert result.refused
    assert result.validation is None  # nothing planned, nothing moves
