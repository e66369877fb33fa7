"""The goal solver: shortest plans under the cell's rules, refusals with reasons, the fallback."""

from __future__ import annotations

import pytest

from langrobot.planning.compiling.goal_compile import compile_goal, goal_met
from langrobot.planning.compiling.goal_solver import SolveStatus, solve
from langrobot.planning.program.goals import (
    ColorCountGoal,
    ContentsGoal,
    Goal,
    KeepGoal,
    OnlyColorsGoal,
    Others,
    SortedGoal,
    StackGoal,
)
from langrobot.planning.program.vocabulary import ProgramError
from langrobot.world.effects import pick, targeted_search
from langrobot.world.locations import Color, Plate, Zone
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState


def state_of(cubes: dict[str, list[str]], seed: int = 3) -> WorldState:
    return WorldState.from_scene(scene_from_dict({"seed": seed, "cubes": cubes}))


def planned(goal: Goal, state: WorldState, **kw: int):
    result = compile_goal(goal, state, **kw)
    assert result.ok, result.reason
    assert goal_met(goal, state, result.predicted) is None
    return result


def test_stack_on_an_occupied_plate_takes_the_fewest_moves() -> None:
    state = state_of({"center": ["red", "green", "blue"], "blue plane": ["blue", "red"]})
    goal = Goal((StackGoal(Plate.BLUE, ("red", "green", "blue")),))
    result = planned(goal, state)
    assert result.status == SolveStatus.OPTIMAL
    assert len(result.transfers) == 5  # both plate cubes off, then three on
    assert result.predicted.final()["blue plane"] == ["red", "green", "blue"]


def test_either_cube_of_a_colour_meets_a_colour_stack() -> None:
    # reverse a green-red-green stack onto another plate: both greens are interchangeable
    state = state_of({"storage area": ["green", "red", "green"]})
    goal = Goal((StackGoal(Plate.RED, ("green", "red", "green")),))
    result = planned(goal, state)
    assert len(result.transfers) == 3


def test_cube_ids_are_kept_apart_when_named() -> None:
    state = state_of({"storage area": ["green", "red", "green"]})
    goal = Goal((StackGoal(Plate.RED, ("green-1", "red-1", "green-2")),))
    result = planned(goal, state)
    assert result.predicted.stack(Plate.RED) == ["green-1", "red-1", "green-2"]
    assert len(result.transfers) == 5  # green-2 and red-1 wait aside once each


def test_three_plate_deadlock_is_sorted_optimally() -> None:
    state = state_of(
        {
            "red plane": ["green", "blue"],
            "green plane": ["blue", "red"],
            "blue plane": ["red", "green"],
        }
    )
    result = planned(Goal((SortedGoal(),)), state)
    assert result.status == SolveStatus.OPTIMAL
    assert len(result.transfers) == 9


def test_mismatched_and_only_and_count_goals() -> None:
    state = state_of({"center": ["red", "green", "blue"], "blue plane": ["blue", "red"]})
    mism = planned(Goal((SortedGoal(mismatched=True),)), state)
    final = mism.predicted.final()
    for colour in ("red", "green", "blue"):
        assert colour not in final[f"{colour} plane"]
        assert all(colour not in final[z.value] for z in Zone)
    only = planned(Goal((OnlyColorsGoal(Plate.BLUE, (Color.RED,), True),)), state)
    assert set(only.predicted.final()["blue plane"]) == {"red"}
    count = planned(
        Goal((ColorCountGoal(Plate.RED, 2, Color.RED), ColorCountGoal(Plate.RED, 3))), state
    )
    assert sorted(count.predicted.final()["red plane"]).count("red") == 2
    assert len(count.predicted.final()["red plane"]) == 3


def test_zone_contents_goal() -> None:
    state = state_of({"left": ["blue"], "blue plane": ["red", "red"]})
    result = planned(Goal((ContentsGoal(Zone.LEFT, ("red", "red")),)), state)
    assert sorted(result.predicted.final()["left"]) == ["red", "red"]
    assert len(result.transfers) == 3


def test_nothing_unneeded_moves_and_unnamed_plates_get_nothing() -> None:
    state = state_of(
        {"storage area": ["green"], "green plane": ["blue", "red"], "center": ["red", "blue"]}
    )
    result = planned(Goal((StackGoal(Plate.RED, ("blue", "red")),)), state)
    assert len(result.transfers) == 2  # the two centre cubes; nothing else touched
    assert result.predicted.final()["storage area"] == ["green"]
    assert result.predicted.final()["green plane"] == ["blue", "red"]
    buried = state_of({"storage area": ["blue", "green"], "center": ["red"]})
    result = planned(Goal((StackGoal(Plate.RED, ("blue", "red")),)), buried)
    assert all(t.destination != Plate.GREEN for t in result.transfers)
    free = compile_goal(Goal((StackGoal(Plate.RED, ("blue", "red")),), Others.FREE), buried)
    assert free.ok and len(free.transfers) == len(result.transfers)


def test_keep_constraints_hold_or_refuse() -> None:
    state = state_of({"red plane": ["green", "red"], "center": ["blue"]})
    kept = planned(
        Goal((ContentsGoal(Plate.BLUE, ("blue",)), KeepGoal(places=(Plate.RED,)))), state
    )
    assert kept.predicted.stack(Plate.RED) == state.stack(Plate.RED)
    refused = compile_goal(Goal((SortedGoal(), KeepGoal(cubes=("green-1",)))), state)
    assert not refused.ok
    assert "green-1 must not move" in (refused.reason or "")


@pytest.mark.parametrize(
    ("goal", "words"),
    [
        (Goal((StackGoal(Plate.RED, ("red",) * 7),)), "at most 6"),
        (Goal((StackGoal(Plate.RED, ("green", "green", "green")),)), "needs 3 green"),
        (Goal((StackGoal(Plate.RED, ("red-9",)),)), "no cube red-9"),
        (
            Goal((StackGoal(Plate.RED, ("red-1",)), StackGoal(Plate.BLUE, ("red-1",)))),
            "at once",
        ),
        (
            Goal((ColorCountGoal(Plate.RED, 1, Color.RED), ColorCountGoal(Plate.RED, 0))),
            "every reachable",
        ),
    ],
)
def test_unreachable_goals_are_refused_with_the_reason(goal: Goal, words: str) -> None:
    state = state_of({"center": ["red", "green", "blue"], "left": ["red", "green"]})
    result = compile_goal(goal, state)
    assert not result.ok
    assert words in (result.reason or "")
    assert result.plan.get("warning")


def test_the_held_cube_is_put_down_first() -> None:
    state = state_of({"center": ["red", "green"], "red plane": ["blue"]})
    targeted_search(state, "green", "center")
    pick(state)
    result = planned(Goal((SortedGoal(),)), state)
    assert result.plan["children"][1] == {"behaviour": "PlaceCube", "target_loc": "green plane"}
    assert len(result.transfers) == 3


def test_past_the_budget_the_fallback_plan_is_bounded_and_meets_the_goal() -> None:
    state = state_of(
        {
            "red plane": ["green", "blue", "red"],
            "green plane": ["blue", "red", "green"],
            "blue plane": ["red", "green", "blue"],
        }
    )
    result = planned(Goal((SortedGoal(),)), state, max_nodes=5)
    assert result.status == SolveStatus.BOUNDED
    assert 9 <= result.bound <= len(result.transfers)
    exact = solve(Goal((SortedGoal(),)), state)
    assert exact.status == SolveStatus.OPTIMAL
    assert len(exact.moves) <= len(result.transfers)


def test_goal_json_round_trip_and_errors() -> None:
    goal = Goal(
        (
            StackGoal(Plate.BLUE, ("red", "green-2")),
            ContentsGoal(Zone.LEFT, ()),
            OnlyColorsGoal(Plate.RED, (Color.RED,), True),
            ColorCountGoal(Plate.GREEN, 2, Color.GREEN),
            SortedGoal(colors=(Color.BLUE,)),
            KeepGoal(cubes=("red-1",), places=(Plate.STORAGE,)),
        )
    )
    assert Goal.from_dict(goal.to_dict()) == goal
    with pytest.raises(ProgramError, match="allowed"):
        Goal.from_dict({"conditions": [{"kind": "tower"}]})
    with pytest.raises(ProgramError, match="not a colour or a cube id"):
        Goal.from_dict({"conditions": [{"kind": "stack", "at": "red plane", "cubes": ["pink"]}]})


@pytest.mark.parametrize("seed", [0, 1])
def test_a_named_cube_beside_a_same_coloured_one_is_reached_by_moving_the_other_aside(
    seed: int,
) -> None:
    from langrobot.world.effects import select_target

    state = state_of({"center": ["red", "red"]}, seed=seed)
    nearest = select_target(state, "red", "center")
    wanted = "red-2" if nearest == "red-1" else "red-1"
    result = planned(Goal((StackGoal(Plate.RED, (wanted,)),)), state)
    assert result.predicted.stack(Plate.RED) == [wanted]
    assert [t.cube for t in result.transfers] == [nearest, wanted]
    assert result.status == SolveStatus.BOUNDED  # one move more than the solver's plan
    assert result.notes and "singles out" in result.notes[0]
