"""RulesPlanner: the InstructionPlanner contract, and what its plans do on the world model."""

from __future__ import annotations

import random

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.lexicon import FILLERS, NOUNS, VERBS, WORDS
from langrobot.plans.validator import validate_plan
from langrobot.record import RunRecord
from langrobot.runtime import InstructionPlanner, PlanResult
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState

PREFIX = "instruction unclear or invalid: "


def planner(cubes: dict | None = None) -> RulesPlanner:
    return RulesPlanner(scene_from_dict({"cubes": cubes}) if cubes is not None else None)


def planned(text: str, cubes: dict | None = None) -> PlanResult:
    result = planner(cubes).plan(text, None)
    assert "children" in result.plan, result.plan
    return result


def final(result: PlanResult) -> dict[str, list[str]]:
    assert result.validation is not None
    return result.validation["predicted_final"]


def moves(result: PlanResult) -> list[tuple[str, str, str]]:
    assert result.validation is not None
    return [(m["color"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def surface(fin: dict[str, list[str]]) -> list[str]:
    return sorted(c for z in ("left", "right", "top", "bottom", "center") for c in fin[z])


# --- the contract ----------------------------------------------------------------------------


def test_it_is_an_instruction_planner_and_fills_every_field():
    p: InstructionPlanner = RulesPlanner()
    result = p.plan("Pick up green cube and place it on red plane", None)
    assert result.planner == {"name": "rules", "model": None}
    assert result.planning["attempts"] == 1
    assert result.planning["prompt_tokens"] == result.planning["completion_tokens"] == 0
    assert 0 <= result.planning["seconds"] < 1
    # the planning thread's own CPU time is recorded beside the wall time (docs/bench.md)
    assert 0 <= result.planning["cpu_seconds"] <= result.planning["seconds"] + 0.01
    record = RunRecord.new(instruction="x", scene=None, plan=result.plan, planning=result.planning)
    assert record.to_json()["planning"]["cpu_seconds"] == result.planning["cpu_seconds"]
    assert result.program is not None and result.program["steps"][0]["op"] == "move"
    assert result.validation is not None and result.validation["ok"]
    assert result.plan["children"][0] == {"behaviour": "ScanSearchArea"}
    steps = [s["behaviour"] for s in result.plan["children"]]
    assert steps == ["ScanSearchArea", "TargetedSearch", "PickUpCube", "PlaceCube"]
    assert result.plan["children"][3]["target_loc"] == "red plane"
    assert not result.refused


def test_refusals_use_the_thesis_form_and_keep_nothing_half_done():
    result = RulesPlanner().plan("Sort all cubes and then paint the storage area", None)
    assert set(result.plan) == {"warning"} and result.plan["warning"].startswith(PREFIX)
    assert "paint" in result.plan["warning"]
    assert result.refused and result.validation is None


def test_plans_validate_independently_of_the_planner():
    result = planned(
        "Sort all cubes by colour, then move one top red cube from the red stack to storage."
    )
    check = validate_plan(result.plan, WorldState.from_scene(DEFAULT_SCENE))
    assert check.ok and check.predicted is not None
    assert check.predicted.final() == final(result)


def test_scene_map_overrides_the_scene_in_both_forms():
    state = WorldState.from_scene(scene_from_dict({"cubes": {"top": ["blue"]}}))
    for scene_map in (state.to_dict(), {"cubes": {"top": ["blue"]}}):
        result = RulesPlanner().plan("Put the only cube on its matching plate.", scene_map)
        assert final(result)["blue plane"] == ["blue"]


def test_a_broken_scene_map_is_a_refusal_not_an_exception():
    result = RulesPlanner().plan("Sort all cubes.", {"piles": "nonsense"})
    assert result.refused and "scene map" in result.plan["warning"]
    result = RulesPlanner().plan(None, None)  # type: ignore[arg-type]
    assert result.refused and "text" in result.plan["warning"]


def test_the_same_instruction_gives_the_same_plan():
    text = "Sort all cubes by color, alternating plates so that no plate gets two cubes in a row unless it has to."
    assert planned(text).plan == planned(text).plan


def test_it_never_raises_on_word_salad():
    rng = random.Random(7)
    vocab = sorted(set(WORDS) | set(VERBS) | set(NOUNS) | set(FILLERS)) + [
        "red", "green", "blue", ",", ".", "two", "storage", "left", "center", "sphere",
    ]  # fmt: skip
    p = RulesPlanner()
    for _ in range(150):
        text = " ".join(rng.choice(vocab) for _ in range(rng.randint(1, 14)))
        result = p.plan(text, None)
        assert set(result.plan) in ({"children"}, {"warning"}), text
        if "children" in result.plan:
            assert result.validation is not None and result.validation["ok"], text


# --- what the plans do: new wordings and other scenes ------------------------------------


def test_sort_then_unstack_with_references_on_the_default_scene():
    result = planned(
        "Colour-sort everything. Afterwards take the top cube off the green stack, put it on "
        "a random free spot, then bring it back to the green plane."
    )
    fin = final(result)
    assert fin["green plane"] == ["green", "green"] and surface(fin) == []
    assert moves(result)[-2:] == [
        ("green", "green plane", moves(result)[-2][2]),
        ("green", moves(result)[-2][2], "green plane"),
    ]


def test_staging_then_returning_in_reverse_order_on_another_scene():
    scene = {"left": ["red", "green"], "bottom": ["blue"]}
    result = planned(
        "Stage the blue cube and then the red cube in storage, then return both to their "
        "matching planes in reverse order.",
        scene,
    )
    assert moves(result) == [
        ("blue", "bottom", "storage area"),
        ("red", "left", "storage area"),
        ("red", "storage area", "red plane"),
        ("blue", "storage area", "blue plane"),
    ]
    assert final(result)["left"] == ["green"]


def test_stack_built_on_a_scene_with_cubes_on_plates():
    scene = {"storage area": ["green"], "top": ["red", "blue", "blue"]}
    result = planned(
        "Take the green cube out of storage and put it on the green plane, then build a stack "
        "on the storage plate with blue at the bottom and red on top.",
        scene,
    )
    fin = final(result)
    assert fin["green plane"] == ["green"] and fin["storage area"] == ["blue", "red"]
    assert fin["top"] == ["blue"]


def test_counts_follow_the_scene():
    scene = {"center": ["blue", "blue", "blue"], "right": ["red"]}
    result = planned("Move three blue cubes to the blue plane and nothing else.", scene)
    assert final(result)["blue plane"] == ["blue", "blue", "blue"]
    refused = planner(scene).plan("Move three red cubes to the red plane.", None)
    assert refused.refused and "only 1" in refused.plan["warning"]


def test_one_anaphora_and_on_top_of_it():
    scene = {"left": ["green"], "right": ["green", "blue"]}
    result = planned(
        "Put the green cube from the left zone on the storage plate, and the green one from "
        "the right zone on top of it.",
        scene,
    )
    assert final(result)["storage area"] == ["green", "green"]


def test_sorting_with_a_colour_last():
    result = planned("Sort the cubes by color, but do the reds last.")
    order = [color for color, _, _ in moves(result)]
    assert order[-2:] == ["red", "red"] and "red" not in order[:-2]


def test_order_before_across_zones():
    result = planned("Sort everything. Use right zone cubes before center zone cubes.")
    sources = [src for _, src, _ in moves(result)]
    assert sources[:2] == ["right", "right"]


def test_an_empty_source_is_refused_with_the_place():
    result = planner({"left": ["red"]}).plan("Sort the cubes in the top zone.", None)
    assert result.refused and "top" in result.plan["warning"]
    result = planner({"left": ["red"]}).plan("Sort all cubes not yet sorted.", None)
    assert result.plan["children"][-1]["target_loc"] == "red plane"


@pytest.mark.parametrize(
    "text",
    [
        "Sort all cubes by color.",
        "Build one mixed stack on red plane in order blue, green, red.",
        "Move one red cube and one green cube to storage area first. Then move them to matching planes in reverse order. Finally, sort the remaining cubes by color.",
    ],
)
def test_long_instructions_plan_and_record_their_planning_time(text):
    # how fast is measured by benchmarks/planning_benchmark.py (docs/offline-planner.md), not here
    result = planned(text)
    assert not result.refused
    assert result.planning["seconds"] > 0 and result.planning["cpu_seconds"] >= 0


# --- word order and verbless parts ---------------------------------------------------------


def test_a_fronted_place_applies_to_the_clause():
    result = planned("Onto the red plane, put the green cube from the right zone.")
    assert moves(result) == [("green", "right", "red plane")]


def test_verbless_parts_order_a_sort():
    result = planned("Sort the cubes, blue first, then green, then red.")
    assert [c for c, _, _ in moves(result)] == ["blue", "blue", "green", "green", "red", "red"]


def test_verbless_part_orders_the_move_before_it():
    result = planned("Put all cubes into storage, blue first.", {"left": ["red"], "top": ["blue"]})
    assert moves(result) == [("blue", "top", "storage area"), ("red", "left", "storage area")]


def test_verbless_part_that_cannot_be_placed_is_refused():
    result = RulesPlanner().plan("Move one red cube to the red plane, blue.", None)
    assert result.refused and "blue" in result.plan["warning"]


def test_except_and_the_rest():
    result = planned("Sort everything except the blue cubes.")
    assert final(result)["blue plane"] == [] and final(result)["red plane"] == ["red", "red"]
    result = planned("Move one blue cube to the storage area, then sort the rest.")
    fin = final(result)
    assert fin["storage area"] == ["blue"] and fin["blue plane"] == ["blue"]
    assert surface(fin) == []


def test_before_anything_else():
    result = planned("Sort every cube, but put the reds on their plate before anything else.")
    assert [c for c, _, _ in moves(result)][:2] == ["red", "red"]


def test_return_without_a_place_goes_back_to_the_plate_it_came_from():
    scene = {"green plane": ["green", "green"]}
    result = planned(
        "Move the top cube of the green stack to a random spot, then return it.", scene
    )
    assert final(result)["green plane"] == ["green", "green"]
    result = planned("Move one red cube to storage and return it.")
    assert final(result)["red plane"] == ["red"] and final(result)["storage area"] == []


def test_stack_orders_with_positions_and_then():
    result = planned(
        "Make a mixed stack on the red plane with red at the bottom, then green, then blue on top."
    )
    assert final(result)["red plane"] == ["red", "green", "blue"]


def test_negative_notes_narrow_or_refuse():
    scene = {"storage area": ["blue"], "left": ["red"]}
    result = planned("Sort all cubes, but don't touch the storage stack.", scene)
    assert final(result)["storage area"] == ["blue"]
    refused = planner(scene).plan(
        "Move the blue cube from storage to the blue plane and leave the storage stack untouched.",
        None,
    )
    assert refused.refused


def test_objects_after_the_place_and_sorting_objects_after_by_colour():
    assert moves(planned("Put on the red plane the green cube from the right zone.")) == [
        ("green", "right", "red plane")
    ]
    result = planned("Sort by colour all the cubes in the right zone.")
    assert sorted(moves(result)) == [
        ("blue", "right", "blue plane"),
        ("green", "right", "green plane"),
    ]


def test_ordinal_step_adverbs_and_colour_references():
    scene = {"left": ["red", "blue"], "top": ["green"]}
    result = planned(
        "First put the blue cube in storage. Second, sort the other cubes. "
        "Third, put the blue cube on its plane.",
        scene,
    )
    assert moves(result)[0] == ("blue", "left", "storage area")
    assert moves(result)[-1] == ("blue", "storage area", "blue plane")


def test_on_top_and_the_cube_on_top_of_a_stack():
    result = planned("Stack the two blue cubes on the storage plate, then put a red cube on top.")
    assert final(result)["storage area"] == ["blue", "blue", "red"]
    scene = {"left": ["red"], "storage area": ["red", "blue"]}
    result = planned("Move the cube on top of the storage stack to the blue plane.", scene)
    assert moves(result) == [("blue", "storage area", "blue plane")]


def test_a_headless_one_takes_the_colour_before_it():
    result = planned("Move one red cube to the red plane and one to the blue plane.")
    assert [c for c, _, _ in moves(result)] == ["red", "red"]


def test_picked_cubes_can_be_stacked_by_the_next_clause():
    result = planned("Take both cubes from the right and stack them on the blue plane.")
    assert sorted(final(result)["blue plane"]) == ["blue", "green"]
    assert final(result)["right"] == []


def test_several_zones_plates_and_relative_clauses():
    scene = {"top": ["green", "red"], "bottom": ["blue"], "left": ["blue"]}
    result = planned("Move all the cubes from the top and bottom zones to the storage area.", scene)
    assert sorted(final(result)["storage area"]) == ["blue", "green", "red"]
    assert final(result)["left"] == ["blue"]
    scene = {"left": ["green"], "red plane": ["blue"], "storage area": ["red"]}
    result = planned("Sort the cubes that are on the plates.", scene)
    assert final(result)["left"] == ["green"]
    assert final(result)["blue plane"] == ["blue"] and final(result)["red plane"] == ["red"]


def test_gapped_items_and_sorts_share_the_verb():
    result = planned(
        "Move the green cube from the center to the green plane and then the one from the right."
    )
    assert moves(result) == [("green", "center", "green plane"), ("green", "right", "green plane")]
    result = planned(
        "Sort the green cubes onto the green plane, and the blue cubes onto the blue plane."
    )
    assert [c for c, _, _ in moves(result)] == ["green", "green", "blue", "blue"]
    result = planned(
        "Put a green cube on the blue plane, then a red cube on top of it, then a blue cube on top of that."
    )
    assert final(result)["blue plane"] == ["green", "red", "blue"]


def test_more_recaps_and_every_stack():
    result = planned(
        "Once everything is sorted, take the top cube of every stack and put them on the surface."
    )
    assert sorted(c for c, src, _ in moves(result)[-3:]) == ["blue", "green", "red"]
    assert surface(final(result)) == ["blue", "green", "red"]
    assert (
        planned("Could you please sort the cubes by colour?").plan
        == planned("Sort all cubes.").plan
    )


@pytest.mark.parametrize(
    "text",
    [
        "Build a red-green-blue stack on the storage plate.",
        "Build a stack on the storage plate: red at the bottom, then green, then blue.",
        "Create a tower of three cubes on the storage plate, red on the bottom, then green, then blue.",
        "Stack red, green and blue on the storage plane, in that order.",
    ],
)
def test_more_stack_wordings(text):
    assert final(planned(text))["storage area"] == ["red", "green", "blue"]


def test_matching_plate_wordings():
    for text in (
        "Put each cube on the plane that matches its colour.",
        "Sort the cubes onto the plates with the same colour.",
        "Sort the cubes so that every plate holds only cubes of its own colour.",
    ):
        assert planned(text).plan == planned("Sort all cubes.").plan, text


def test_the_top_two_cubes_of_a_stack():
    scene = {"storage area": ["blue", "red", "green"]}
    result = planned("Move the top two cubes of the storage stack to random spots.", scene)
    assert final(result)["storage area"] == ["blue"]
    assert [c for c, _, _ in moves(result)] == ["green", "red"]


def test_stage_after_a_pick_and_back_to_where_it_was():
    scene = {"red plane": ["red", "blue"], "left": ["green"]}
    result = planned(
        "Take the top cube off the red stack and stage it in storage, then sort everything.", scene
    )
    assert moves(result)[0] == ("blue", "red plane", "storage area")
    assert final(result)["storage area"] == [] and final(result)["blue plane"] == ["blue"]
    result = planned(
        "Put the red cube in storage, then move it back to where it was.", {"red plane": ["red"]}
    )
    assert final(result)["red plane"] == ["red"]
    # from a zone: back to a free spot in that zone (PlaceCube's zone targets)
    back = planned("Move one red cube to storage and return it to where it came from.")
    assert moves(back) == [("red", "center", "storage area"), ("red", "storage area", "center")]
    assert final(back)["storage area"] == [] and sorted(final(back)["center"]) == sorted(
        ["red", "red", "green", "blue"]
    )


def test_a_zone_is_a_destination():
    result = planned("Move one red cube to the left zone.")
    assert moves(result) == [("red", "center", "left")]
    assert result.plan["children"][-1] == {"behaviour": "PlaceCube", "target_loc": "left"}


def test_on_the_colour_one_and_in_the_same_order():
    result = planned("Put the red cube on the blue one.", {"left": ["red"], "top": ["blue"]})
    assert final(result)["top"] == ["blue", "red"]
    refused = RulesPlanner().plan(
        "Move both red cubes to storage, then return them in the same order.", None
    )
    assert refused.refused and "covered" in refused.plan["warning"]


def test_exceptions_by_colour_and_by_zone():
    result = planned("Sort all cubes by colour, except the ones in the right zone.")
    assert sorted(final(result)["right"]) == ["blue", "green"] and final(result)["center"] == []
    result = planned("Move every cube except the red ones to storage.")
    assert final(result)["center"] == ["red", "red"] and len(final(result)["storage area"]) == 4
