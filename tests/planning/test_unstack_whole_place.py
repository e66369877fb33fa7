"""'Unstack P' with no count takes every cube of P's stack, top first (issue 21: "Unstack
the storage area onto the matching plates" moved only the top cube). A count or "the top
cube" still limits it."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import scene_from_dict

STORED = {"storage area": ["blue", "green", "red"], "center": ["red"], "right": ["green", "blue"]}


def _moves(text: str) -> list[tuple[str, str, str]]:
    result = RulesPlanner(scene_from_dict({"cubes": STORED})).plan(text)
    assert not result.refused, result.plan["warning"]
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def test_unstacking_a_plate_onto_the_matching_plates_moves_its_whole_stack():
    assert _moves("Unstack the storage area onto the matching plates.") == [
        ("red-1", "storage area", "red plane"),
        ("green-1", "storage area", "green plane"),
        ("blue-1", "storage area", "blue plane"),
    ]


@pytest.mark.parametrize(
    "text",
    ["Unstack the storage stack to the left zone.", "Unload the storage area into the left zone."],
)
def test_unstacking_a_stack_to_a_zone_moves_every_cube(text):
    assert [m[0] for m in _moves(text)] == ["red-1", "green-1", "blue-1"]


@pytest.mark.parametrize(
    "text",
    [
        "Remove the top cube of the storage stack to the left zone.",
        "Unstack one cube from the storage area to the left zone.",
    ],
)
def test_a_count_or_the_top_cube_still_limits_it(text):
    assert _moves(text) == [("red-1", "storage area", "left")]
