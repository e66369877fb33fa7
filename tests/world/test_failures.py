"""Every way a skill can fail in the world model: the reason, the message, and no change."""

from __future__ import annotations

import pytest
from world_helpers import hand_state, snapshot, state_of

from langrobot.world.effects import (
    FailureReason,
    SkillFailure,
    apply_step,
    pick,
    place,
    resolve_destination,
    select_target,
    stacking_advance,
    stacking_init,
    targeted_search,
)
from langrobot.world.locations import Zone
from langrobot.world.scene import MAX_STACK_HEIGHT


def fails(state, step: dict, reason: FailureReason, *needles: str) -> SkillFailure:
    """Apply ``step``; assert it fails with ``reason``, says every needle, and changes nothing."""
    before = snapshot(state)
    with pytest.raises(SkillFailure) as info:
        apply_step(state, step)
    assert info.value.reason is reason
    for needle in needles:
        assert needle in str(info.value)
    assert snapshot(state) == before
    return info.value


def test_no_cube_of_that_colour_in_the_zone_lists_where_they_are(default_state):
    err = fails(
        default_state,
        {"behaviour": "TargetedSearch", "target_color": "red", "zone": "right"},
        FailureReason.TARGET_NOT_FOUND,
        "no red cube is exposed in right",
        "center",
    )
    assert "green" not in str(err).split("exposed red cubes:")[1]


def test_search_in_an_empty_zone_fails(default_state):
    fails(
        default_state,
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "left"},
        FailureReason.TARGET_NOT_FOUND,
        "left",
    )


def test_search_does_not_see_covered_cubes_and_says_so():
    state = state_of({"storage area": ["red", "blue"]})
    fails(
        state,
        {"behaviour": "TargetedSearch", "target_color": "red", "zone": "storage"},
        FailureReason.TARGET_NOT_FOUND,
        "1 covered by other cubes",
    )


def test_stack_zone_excludes_the_storage_plate():
    state = state_of({"storage area": ["red"]})
    fails(
        state,
        {"behaviour": "TargetedSearch", "target_color": "red", "zone": "stack"},
        FailureReason.TARGET_NOT_FOUND,
    )
    assert select_target(state, "red", "storage") == "red-1"


def test_any_zone_excludes_the_plates():
    state = state_of({"red plane": ["blue"], "storage area": ["blue"]})
    fails(
        state,
        {"behaviour": "TargetedSearch", "target_color": "blue", "zone": "any"},
        FailureReason.TARGET_NOT_FOUND,
    )


def test_unknown_search_zone_lists_the_zones(default_state):
    fails(
        default_state,
        {"behaviour": "TargetedSearch", "target_color": "red", "zone": "under the table"},
        FailureReason.TARGET_NOT_FOUND,
        "'left'",
        "'storage'",
    )


def test_picking_a_cube_covered_after_it_was_selected_fails(default_state):
    cube = targeted_search(default_state, "red", "center")
    pile = default_state.pile_of(cube)
    pile.cubes.append("blue-2")  # something now stands on it (e.g. a re-scan saw it)
    default_state.piles = [p for p in default_state.piles if p is pile or p.cubes != ["blue-2"]]
    fails(default_state, {"behaviour": "PickUpCube"}, FailureReason.PICK_FAILED, cube, "covered")


def test_pick_without_a_search_fails(default_state):
    fails(default_state, {"behaviour": "PickUpCube"}, FailureReason.PICK_FAILED, "TargetedSearch")


def test_pick_while_holding_fails(default_state):
    targeted_search(default_state, "red", "center")
    held = pick(default_state)
    targeted_search(default_state, "green", "right")
    fails(default_state, {"behaviour": "PickUpCube"}, FailureReason.PICK_FAILED, held)


def test_place_with_nothing_held_fails(default_state):
    fails(
        default_state,
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
        FailureReason.PLACE_INVALID,
        "nothing is held",
    )


@pytest.mark.parametrize("target", ["purple plane", "corner", "table", "yellow cube", ""])
def test_unknown_destination_lists_the_allowed_ones(default_state, target):
    targeted_search(default_state, "red", "center")
    pick(default_state)
    fails(
        default_state,
        {"behaviour": "PlaceCube", "target_loc": target},
        FailureReason.PLACE_INVALID,
        "unknown target_loc",
        "'storage area'",
        "'sort_planes'",
        "'left'",  # a zone name is a destination too (a free spot in that zone)
    )


def test_place_without_target_and_without_a_sequence_target_fails(default_state):
    targeted_search(default_state, "red", "center")
    pick(default_state)
    fails(default_state, {"behaviour": "PlaceCube"}, FailureReason.PLACE_INVALID, "StackingInit")


def test_a_full_plate_takes_no_more_cubes():
    state = state_of({"blue plane": ["red"] * MAX_STACK_HEIGHT, "center": ["green"]})
    targeted_search(state, "green", "center")
    pick(state)
    fails(
        state,
        {"behaviour": "PlaceCube", "target_loc": "blue plane"},
        FailureReason.PLACE_INVALID,
        "full",
        str(MAX_STACK_HEIGHT),
    )


def test_a_full_stack_takes_no_more_cubes_through_colour_cube():
    state = state_of({"red plane": ["red"] * MAX_STACK_HEIGHT, "center": ["green"]})
    targeted_search(state, "green", "center")
    pick(state)
    fails(
        state,
        {"behaviour": "PlaceCube", "target_loc": "red cube"},
        FailureReason.PLACE_INVALID,
        "full",
    )


def test_colour_cube_destination_needs_an_exposed_cube_of_that_colour():
    state = state_of({"storage area": ["blue", "red"], "center": ["green"]})
    targeted_search(state, "green", "center")
    pick(state)
    fails(
        state,
        {"behaviour": "PlaceCube", "target_loc": "blue cube"},
        FailureReason.PLACE_INVALID,
        "no blue cube is exposed",
    )


def test_the_held_cube_is_not_a_destination_for_itself():
    state = state_of({"center": ["green"]})
    targeted_search(state, "green", "center")
    pick(state)
    fails(
        state, {"behaviour": "PlaceCube", "target_loc": "green cube"}, FailureReason.PLACE_INVALID
    )


def test_stacking_advance_without_init_fails(default_state):
    fails(
        default_state,
        {"behaviour": "StackingAdvance"},
        FailureReason.SEQUENCE_INVALID,
        "StackingInit",
    )


@pytest.mark.parametrize("order", [[], ["purple"], "orange"])
def test_stacking_init_rejects_an_invalid_order(default_state, order):
    fails(
        default_state,
        {"behaviour": "StackingInit", "stack_color_order": order},
        FailureReason.SEQUENCE_INVALID,
    )


def test_stacking_init_rejects_an_unknown_target(default_state):
    fails(
        default_state,
        {"behaviour": "StackingInit", "stack_color_order": ["red"], "target_loc": "moon"},
        FailureReason.PLACE_INVALID,
    )


def test_an_exhausted_sequence_fails_the_next_search(default_state):
    stacking_init(default_state, ["red", "green"], "blue plane")
    stacking_advance(default_state)
    stacking_advance(default_state)
    fails(
        default_state,
        {"behaviour": "TargetedSearch", "zone": "any"},
        FailureReason.SEQUENCE_INVALID,
        "exhausted",
        "stack_index 2",
    )


def test_random_fails_when_the_surface_is_full():
    # a pile every 6 cm over every zone leaves no spot 9 cm clear of all of them
    piles = []
    n = 0
    state = state_of({})
    for zone in ("left", "right", "top", "bottom", "center"):
        x0, x1, y0, y1 = state.layout.bounds_of(Zone(zone))
        step = 0.06
        x = x0
        while x <= x1:
            y = y0
            while y <= y1:
                n += 1
                piles.append((zone, (x, y), [f"red-{n}"]))
                y += step
            x += step
    state = hand_state(piles + [("center", (1.45, 0.0), ["green-1"])])
    targeted_search(state, "green", "center")
    pick(state)
    fails(
        state,
        {"behaviour": "PlaceCube", "target_loc": "random"},
        FailureReason.PLACE_INVALID,
        "no free spot",
    )


def test_unknown_behaviour_is_an_invalid_plan(default_state):
    fails(default_state, {"behaviour": "Dance"}, FailureReason.INVALID_PLAN, "Dance")


def test_resolve_destination_and_place_agree_on_failures(default_state):
    with pytest.raises(SkillFailure):
        resolve_destination(default_state, "red plane")
    with pytest.raises(SkillFailure):
        place(default_state, "red plane")
