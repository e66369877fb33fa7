"""langrobot's two registry additions, executed on the MuJoCo cell.

TargetedSearch's ``zone`` takes a plate name (the top of that plate) and PlaceCube's
``target_loc`` a zone name (a free spot in that zone). The two tasks the thesis's
registry could not express plan with the offline planner and execute: returning a cube
to the zone it came from, and taking a green cube off the blue plate while the green
plate's top is green too.
"""

from __future__ import annotations

from langrobot.bt.record import finals_agree
from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict


def run_instruction(make_executor, scene, text: str) -> tuple[dict, dict]:
    result = RulesPlanner(scene).plan(text, None)
    assert "children" in result.plan, result.plan
    record = make_executor(scene).execute(result.plan)
    assert record["status"] == "succeeded", record["message"]
    assert finals_agree(record["final"], record["validation"]["predicted_final"]), record["final"]
    return result.plan, record


def test_a_cube_returns_to_the_zone_it_came_from(make_executor):
    plan, record = run_instruction(
        make_executor,
        DEFAULT_SCENE,
        "Move one red cube to storage and return it to where it came from.",
    )
    assert plan["children"][-1] == {"behaviour": "PlaceCube", "target_loc": "center"}
    assert [(m["color"], m["from"], m["to"]) for m in record["moves"]] == [
        ("red", "center", "storage area"),
        ("red", "storage area", "center"),
    ]
    assert sorted(record["final"]["center"]) == ["blue", "green", "red", "red"]
    assert record["final"]["storage area"] == []


def test_a_green_cube_comes_off_the_blue_plate_while_the_green_plate_top_is_green(
    make_executor,
):
    scene = scene_from_dict(
        {"seed": 2, "cubes": {"green plane": ["green"], "blue plane": ["red", "green"]}}
    )
    plan, record = run_instruction(
        make_executor, scene, "Move the green cube from the blue plate to the left zone."
    )
    assert plan["children"][1] == {
        "behaviour": "TargetedSearch",
        "target_color": "green",
        "zone": "blue plane",
    }
    assert plan["children"][-1] == {"behaviour": "PlaceCube", "target_loc": "left"}
    assert record["moves"] == [
        {"cube": "green-2", "color": "green", "from": "blue plane", "to": "left"}
    ]
    assert record["final"]["green plane"] == ["green"]
    assert record["final"]["blue plane"] == ["red"]
    assert record["final"]["left"] == ["green"]
