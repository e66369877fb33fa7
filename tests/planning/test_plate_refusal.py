"""An instruction that moves a plate is refused in words a person reads: plates are
fixed to the table, only cubes move, and what to say instead (a wording the planner
understands)."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import RefusalKind

FIXED = "plates are fixed to the table; only cubes can be moved"


@pytest.mark.parametrize(
    ("text", "plate"),
    [
        ("put the red plate on the blue plate", "red"),
        ("Move the green plane to the center.", "green"),
        ("pick up the blue plate", "blue"),
    ],
)
def test_moving_a_plate_is_refused_with_the_reason(text, plate):
    result = RulesPlanner(None).plan(text, None, [])
    reason = result.plan["warning"]
    assert FIXED in reason
    assert f"the {plate} plate cannot be picked up or moved" in reason
    assert "could not understand" not in reason
    assert result.refusal_kind == RefusalKind.IMPOSSIBLE  # another planner would not help
    suggested = reason.split("name the cubes: ")[1].strip("'")
    assert suggested.startswith(f"move the cubes from the {plate} plate to the ")
    instead = RulesPlanner(None).plan(suggested, None, [])
    assert instead.refusal_kind != RefusalKind.NOT_UNDERSTOOD  # the words are understood


def test_cubes_onto_a_plate_are_not_affected():
    result = RulesPlanner(None).plan("put a green cube on the blue plate", None, [])
    assert not result.refused
