"""The check after a place, step by step: what it sees, and when it may rebuild.

These are the pure steps PlaceCube's check is made of, run on a real world
state built from a scene; the skill as a whole runs on the real cell in
tests/bt/test_ground_truth_promise.py.
"""

from __future__ import annotations

import pytest

from langrobot.skills.context import RecoveryPolicy
from langrobot.skills.place_check import (
    PROBE_CLEARANCE,
    PROBE_TOLERANCE,
    PlaceCheck,
    rebuild_refusal,
    sight,
)
from langrobot.world.locations import Plate
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState


def state_with(red_plane: list[str]) -> WorldState:
    return WorldState.from_scene(scene_from_dict({"cubes": {"red plane": red_plane}}))


def check_of(state: WorldState, expected: list[str], sensor: float | None) -> PlaceCheck:
    pile = state.plate_pile(Plate.RED)
    assert pile is not None
    return PlaceCheck(
        cube=pile.cubes[-1], location=Plate.RED, xy=pile.xy, expected=expected, sensor=sensor
    )


def test_the_pile_as_expected_and_the_top_where_the_sensor_expects_it_is_ok():
    state = state_with(["red", "green"])
    seen = sight(state, check_of(state, ["red", "green"], PROBE_CLEARANCE), after_failed_pick=False)
    assert seen.actual == ["red", "green"] and seen.others == []
    assert seen.sensor_ok and seen.camera_ok and seen.ok


@pytest.mark.parametrize(
    "reading", [None, PROBE_CLEARANCE + PROBE_TOLERANCE + 0.001, PROBE_CLEARANCE + 0.05]
)
def test_a_sensor_that_reads_nothing_or_too_far_fails_the_check(reading):
    state = state_with(["red", "green"])
    seen = sight(state, check_of(state, ["red", "green"], reading), after_failed_pick=False)
    assert seen.camera_ok and not seen.sensor_ok and not seen.ok


def test_after_a_failed_rebuild_pick_the_camera_alone_decides():
    state = state_with(["red", "green"])
    seen = sight(state, check_of(state, ["red", "green"], None), after_failed_pick=True)
    assert seen.ok
    short = state_with(["red"])
    seen = sight(short, check_of(short, ["red", "green"], None), after_failed_pick=True)
    assert seen.actual == ["red"] and not seen.camera_ok and not seen.sensor_ok


def test_a_pile_shorter_than_the_world_model_fails_the_camera():
    state = state_with(["red"])
    seen = sight(state, check_of(state, ["red", "green"], PROBE_CLEARANCE), after_failed_pick=False)
    assert seen.actual == ["red"] and not seen.camera_ok and not seen.ok


def refusal(red_plane: list[str], expected: list[str], rebuilds: int = 0, **policy) -> str | None:
    state = state_with(red_plane)
    seen = sight(state, check_of(state, expected, None), after_failed_pick=False)
    return rebuild_refusal("WHAT", seen, expected, rebuilds, RecoveryPolicy(**policy))


def test_a_missing_top_may_be_rebuilt():
    assert refusal(["red"], ["red", "green"]) is None


def test_without_recovery_the_check_says_only_what_it_saw():
    assert refusal(["red"], ["red", "green"], enabled=False) == "WHAT"


def test_a_wrong_cube_in_the_pile_is_not_rebuilt():
    assert refusal(["blue"], ["red", "green"]) == "WHAT; a wrong cube is in the pile"


def test_nothing_missing_means_nothing_to_put_back():
    assert refusal(["red", "green"], ["red", "green"]) == "WHAT"


def test_the_rebuilds_of_a_step_are_bounded():
    assert refusal(["red"], ["red", "green"], rebuilds=2, place_rebuilds=3) is None
    assert (
        refusal(["red"], ["red", "green"], rebuilds=3, place_rebuilds=3)
        == "WHAT; 3 cube(s) were put back already"
    )
