"""English for the goal operations (issue 20): "clear P", "swap the stacks on P and Q",
"make P hold only red cubes", "restore the starting layout". Each becomes a goal step the
goal solver orders; each plan is checked here through the validator's prediction, against
what the sentence asks, on several starting scenes (occupied plates, buried cubes)."""

from __future__ import annotations

from typing import Any

import pytest
from planning_support import BURIED, OCCUPIED, TALL

from langrobot.planning.compiling.compiler import compile_json
from langrobot.planning.rules import RulesPlanner
from langrobot.plans.validator import validate_plan
from langrobot.world.locations import ALL_LOCATIONS, Location, Plate, Zone
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

SCENES: dict[str, dict[str, Any]] = {"buried": BURIED, "occupied": OCCUPIED, "tall": TALL}


def state_of(scene: dict[str, Any]) -> WorldState:
    return WorldState.from_scene(scene_from_dict(scene))


def layout(state: WorldState) -> dict[Location, list[str]]:
    """Colours per place: a plate's stack bottom first, a zone's cubes sorted."""
    out: dict[Location, list[str]] = {}
    for loc in ALL_LOCATIONS:
        colours = [state.color_of(c).value for c in state.stack(loc)]
        out[loc] = colours if isinstance(loc, Plate) else sorted(colours)
    return out


def planned(
    text: str, start: WorldState, history: list[dict[str, Any]] | None = None
) -> tuple[dict[str, Any], WorldState, int]:
    """The program, the validator's predicted end state and the number of moves."""
    result = RulesPlanner().plan(text, start.to_dict(), history)
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok and verdict.predicted is not None, verdict.errors
    moves = sum(1 for c in result.plan["children"] if c.get("behaviour") == "PickUpCube")
    return result.program, verdict.predicted, moves


def unmoved_elsewhere(start: WorldState, end: WorldState, places: set[Location]) -> None:
    """No cube that started outside ``places`` moved, and no plate outside them changed."""
    for cube in start.cubes:
        if start.location_of(cube) not in places:
            assert end.location_of(cube) == start.location_of(cube), cube
    for plate in Plate:
        if plate not in places:
            assert end.stack(plate) == start.stack(plate), plate


# --- clear ---------------------------------------------------------------------------------

CLEARS = [
    ("Clear the red plane.", "buried", {Plate.RED}),
    ("Clear the storage area.", "buried", {Plate.STORAGE}),
    ("Empty the green plate.", "occupied", {Plate.GREEN}),
    ("Take apart the stack on the storage area.", "tall", {Plate.STORAGE}),
    ("Clear the right zone.", "occupied", {Zone.RIGHT}),
    ("Clear the red and green stacks.", "occupied", {Plate.RED, Plate.GREEN}),
]


@pytest.mark.parametrize(("text", "scene", "places"), CLEARS)
def test_clear_empties_the_place_and_moves_nothing_else(text, scene, places):
    start = state_of(SCENES[scene])
    program, end, moves = planned(text, start)
    assert [s["op"] for s in program["steps"]] == ["goal"]
    for loc in places:
        assert end.stack(loc) == [], loc
    unmoved_elsewhere(start, end, places)
    # every cube there moves once: no cube goes to another plate and back
    assert moves == sum(len(start.stack(loc)) for loc in places)
    for cube in (c for loc in places for c in start.stack(loc)):
        assert isinstance(end.location_of(cube), Zone), cube


def test_clear_then_a_put_is_still_a_move_of_its_cubes():
    # a clause that says where the cubes go keeps the procedural reading
    start = state_of(SCENES["buried"])
    program, end, _ = planned("Clear the red plane and put its cubes on the storage area.", start)
    assert all(s["op"] != "goal" for s in program["steps"])
    assert end.stack(Plate.RED) == []


# --- swap ----------------------------------------------------------------------------------

SWAPS = [
    ("Swap the stacks on the red plane and the storage area.", "buried", Plate.RED, Plate.STORAGE),
    ("Swap the cubes of the green plate and the red plate.", "occupied", Plate.GREEN, Plate.RED),
    ("Swap the red plane and the storage area.", "tall", Plate.RED, Plate.STORAGE),
    ("Exchange the contents of the left and right zones.", "occupied", Zone.LEFT, Zone.RIGHT),
    (
        "Swap the stack on the storage area with the stack on the green plate.",
        "tall",
        Plate.STORAGE,
        Plate.GREEN,
    ),
]


@pytest.mark.parametrize(("text", "scene", "a", "b"), SWAPS)
def test_swap_gives_each_place_what_the_other_held(text, scene, a, b):
    start = state_of(SCENES[scene])
    program, end, _ = planned(text, start)
    assert [s["op"] for s in program["steps"]] == ["goal"]
    before, after = layout(start), layout(end)
    assert after[a] == before[b] and after[b] == before[a], (after[a], after[b])
    for plate in Plate:
        if plate not in (a, b):
            assert end.stack(plate) == start.stack(plate), plate


def test_a_swap_that_changes_nothing_is_refused():
    start = state_of({"seed": 1, "cubes": {"red plane": ["green"], "blue plane": ["green"]}})
    result = RulesPlanner().plan(
        "Swap the stacks on the red plane and the blue plane.", start.to_dict()
    )
    assert result.refused and "changes nothing" in result.plan["warning"]


def test_the_top_cubes_swap_is_still_the_composite():
    start = state_of(SCENES["buried"])
    program, end, moves = planned(
        "Swap the top cubes of the red plane and the storage area.", start
    )
    assert all(s["op"] != "goal" for s in program["steps"])
    assert moves == 3
    assert [end.color_of(c).value for c in end.stack(Plate.RED)] == ["blue", "blue"]


# --- hold only -----------------------------------------------------------------------------

ONLY = [
    ("Make the storage area hold only red cubes.", "buried", Plate.STORAGE, {"red"}),
    ("The red plane should hold only red cubes.", "buried", Plate.RED, {"red"}),
    (
        "Make the green plate hold only green and blue cubes.",
        "occupied",
        Plate.GREEN,
        {"green", "blue"},
    ),
    ("The storage area should contain only blue cubes.", "tall", Plate.STORAGE, {"blue"}),
    ("Make sure that the right zone holds only green cubes.", "occupied", Zone.RIGHT, {"green"}),
]


@pytest.mark.parametrize(("text", "scene", "place", "colours"), ONLY)
def test_hold_only_leaves_only_those_colours(text, scene, place, colours):
    start = state_of(SCENES[scene])
    program, end, moves = planned(text, start)
    assert program["steps"][0]["conditions"][0]["kind"] == "only"
    assert {end.color_of(c).value for c in end.stack(place)} <= colours
    unmoved_elsewhere(start, end, {place})
    # the fewest moves: on a plate, everything from the lowest cube of another colour up
    here = [start.color_of(c).value for c in start.stack(place)]
    if isinstance(place, Plate):
        wrong = [i for i, col in enumerate(here) if col not in colours]
        assert moves == (len(here) - wrong[0] if wrong else 0)
    else:
        assert moves == sum(1 for col in here if col not in colours)


# --- restore -------------------------------------------------------------------------------


def _history_after(program: dict[str, Any], start: WorldState) -> tuple[WorldState, list]:
    """The state after ``program`` and the move history it leaves (one job)."""
    done = compile_json(program, start)
    assert done.ok, done.reason
    moves = [{**m.to_dict(), "job": "earlier"} for m in done.predicted.moves[len(start.moves) :]]
    assert moves
    return done.predicted, moves


EARLIER = [
    ("buried", {"steps": [{"op": "sort"}]}),
    ("occupied", {"steps": [{"op": "move", "count": "all", "cubes": {}, "to": "storage area"}]}),
    (
        "tall",
        {
            "steps": [
                {"op": "unstack", "from": ["storage area"], "count": 3, "to": "random"},
                {"op": "sort"},
            ]
        },
    ),
]


@pytest.mark.parametrize(
    "text",
    [
        "Restore the starting layout.",
        "Put everything back where it was.",
        "Return every cube to where it started.",
        "Put all the cubes back the way they were at the start.",
        "Restore the original arrangement of the cubes.",
    ],
)
@pytest.mark.parametrize(("scene", "earlier"), EARLIER)
def test_restore_brings_back_the_layout_before_the_history(text, scene, earlier):
    first = state_of(SCENES[scene])
    now, history = _history_after(earlier, first)
    assert layout(now) != layout(first)
    program, end, _ = planned(text, now, history)
    assert [s["op"] for s in program["steps"]] == ["goal"]
    assert layout(end) == layout(first)


def test_restore_with_nothing_moved_is_refused():
    result = RulesPlanner().plan("Restore the starting layout.", history=[])
    assert result.refused and "still where they were" in result.plan["warning"]


def test_restore_when_the_history_no_longer_fits_the_scene_is_refused():
    first = state_of(SCENES["buried"])
    _, history = _history_after({"steps": [{"op": "sort"}]}, first)
    result = RulesPlanner().plan("Put everything back where it was.", first.to_dict(), history)
    assert result.refused and "no longer describes this scene" in result.plan["warning"]


# --- goal clauses mixed with procedural clauses ----------------------------------------------


def test_clear_then_put_reaches_the_clear_first():
    start = state_of(SCENES["buried"])
    program, end, moves = planned(
        "Clear the red plane, then put all the red cubes on the red plane.", start
    )
    assert [s["op"] for s in program["steps"]] == ["goal", "move"]
    assert [end.color_of(c).value for c in end.stack(Plate.RED)] == ["red"] * 3
    result = RulesPlanner().plan(
        "Clear the red plane, then put all the red cubes on the red plane.", start.to_dict()
    )
    picked = [c for c in result.plan["children"] if c.get("behaviour") == "TargetedSearch"]
    # the two cubes of the red plate come off first (the clear), then the reds go on
    assert [c["zone"] for c in picked[:2]] == ["red plane", "red plane"]
    # 2 off the red plate, the blue cube off the storage red, then the three reds
    assert moves == 6


def test_a_procedural_step_after_a_swap_starts_from_the_swapped_scene():
    start = state_of(SCENES["buried"])
    program, end, _ = planned(
        "Swap the stacks on the red plane and the storage area, then move the top cube of "
        "the red plane to the center.",
        start,
    )
    assert [s["op"] for s in program["steps"]] == ["goal", "unstack"]
    # the red plate held green, red, blue after the swap; its top (blue) went to the center
    assert [end.color_of(c).value for c in end.stack(Plate.RED)] == ["green", "red"]
    assert [end.color_of(c).value for c in end.stack(Plate.STORAGE)] == ["blue", "red"]


def test_sort_then_hold_only_keeps_the_clause_order():
    start = state_of(SCENES["occupied"])
    program, end, _ = planned(
        "Sort all cubes by colour, then make the blue plane hold only red cubes.", start
    )
    assert [s["op"] for s in program["steps"]] == ["sort", "goal"]
    assert {end.color_of(c).value for c in end.stack(Plate.BLUE)} <= {"red"}
    for plate, colour in ((Plate.RED, "red"), (Plate.GREEN, "green")):
        assert {end.color_of(c).value for c in end.stack(plate)} == {colour}


# --- orders the user states for a goal -------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "order", "note"),
    [
        ("Clear the red plane one at a time.", "one_at_a_time", "one at a time"),
        ("Make the storage area hold only red cubes, in any order.", "any", "in any order"),
        (
            "Swap the stacks on the storage area and the red plane, top cube first.",
            "top_first",
            "top cube first",
        ),
    ],
)
def test_an_order_said_for_a_goal_is_kept_in_the_program_and_the_notes(text, order, note):
    start = state_of(SCENES["buried"])
    result = RulesPlanner().plan(text, start.to_dict())
    assert not result.refused, result.plan.get("warning")
    (step,) = result.program["steps"]
    assert step["op"] == "goal" and step["order"] == order
    assert any(note in n for n in result.planning["notes"]), result.planning["notes"]
    assert validate_plan(result.plan, start).ok


def test_top_cube_first_wins_over_the_optimum_and_says_what_it_costs():
    # the green cube could go straight onto the red one (1 move), but the red plate's top
    # must move first: red aside, back, then green (3 moves)
    start = state_of({"seed": 2, "cubes": {"red plane": ["red"], "storage area": ["green"]}})
    conditions = [
        {"kind": "stack", "at": "red plane", "cubes": ["red", "green"]},
        {"kind": "contents", "at": "storage area", "cubes": []},
    ]
    free = compile_json({"steps": [{"op": "goal", "conditions": conditions}]}, start)
    kept = compile_json(
        {"steps": [{"op": "goal", "conditions": conditions, "order": "top_first"}]}, start
    )
    assert free.ok and kept.ok, (free.reason, kept.reason)
    assert len(free.transfers) == 1 and len(kept.transfers) == 3
    assert kept.transfers[0].source == Plate.RED
    assert any("costs 2 move(s) over the optimum (3 against 1)" in n for n in kept.notes)
    end = validate_plan(kept.plan, start).predicted
    assert [end.color_of(c).value for c in end.stack(Plate.RED)] == ["red", "green"]


@pytest.mark.parametrize(
    ("text", "said"),
    [
        ("Restore the starting layout, top cube first.", "of which stack"),
        ("Clear the right zone, top cube first.", "side by side"),
    ],
)
def test_top_cube_first_without_a_stack_is_refused(text, said):
    start = state_of(SCENES["occupied"])
    result = RulesPlanner().plan(text, start.to_dict(), [])
    assert result.refused and said in result.plan["warning"]
