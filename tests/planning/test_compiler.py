"""The task program compiler: plan shape, target selection, refusals, determinism."""

from __future__ import annotations

import json
from typing import Any

from langrobot.planning.compiling.compiler import (
    CompileResult,
    _compile_procedural,
    compile_program,
)
from langrobot.planning.program import TaskProgram
from langrobot.plans.validator import validate_plan
from langrobot.world.effects import apply_step, pick
from langrobot.world.locations import Color, Plate, Zone
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState


def state_of(cubes: dict[str, list[str]] | None = None, seed: int = 0) -> WorldState:
    if cubes is None:
        return WorldState.from_scene(DEFAULT_SCENE)
    return WorldState.from_scene(scene_from_dict({"seed": seed, "cubes": cubes}))


def compile_json(data: dict[str, Any], state: WorldState | None = None) -> CompileResult:
    return compile_program(TaskProgram.from_dict(data), state or state_of())


def replay_checks_targets(result: CompileResult, state: WorldState) -> None:
    """Every TargetedSearch selects the transfer's cube; the plan moves exactly those cubes."""
    sim = state.copy()
    children = result.plan["children"]
    assert children[0] == {"behaviour": "ScanSearchArea"}
    assert len(children) == 1 + 3 * len(result.transfers)
    for k, t in enumerate(result.transfers):
        search, pick, place = children[1 + 3 * k : 4 + 3 * k]
        assert search == {
            "behaviour": "TargetedSearch",
            "target_color": t.color.value,
            "zone": t.zone.value,
        }
        assert pick == {"behaviour": "PickUpCube"} and place == {
            "behaviour": "PlaceCube",
            "target_loc": t.target_loc,
        }
        if k == 0:
            apply_step(sim, children[0])
        assert apply_step(sim, search) == t.cube
        assert sim.location_of(t.cube) == t.source
        apply_step(sim, pick)
        apply_step(sim, place)
        assert sim.location_of(t.cube) == t.destination
    assert sim.final() == result.predicted.final()


def test_sort_all_compiles_to_the_thesis_plan_shape():
    state = state_of()
    before = state.to_dict()
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert result.ok, result.reason
    assert state.to_dict() == before  # the input state is not changed
    assert validate_plan(result.plan, state).ok
    replay_checks_targets(result, state)
    final = result.predicted.final()
    assert final["red plane"] == ["red", "red"]
    assert final["green plane"] == ["green", "green"]
    assert final["blue plane"] == ["blue", "blue"]
    assert final["center"] == [] and final["right"] == []
    assert {t.zone.value for t in result.transfers} == {
        "center",
        "right",
    }  # exact zones, never "any"


def test_compiling_is_deterministic():
    data = {
        "steps": [
            {"op": "sort"},
            {"op": "unstack", "from": ["red plane", "blue plane"], "to": "random"},
        ],
        "constraints": [{"kind": "alternate"}],
    }
    first, second = compile_json(data), compile_json(data)
    assert first.ok and first.plan == second.plan
    assert [t.to_dict() for t in first.transfers] == [t.to_dict() for t in second.transfers]


def test_unstacking_takes_the_top_and_uses_the_stack_or_storage_zone():
    state = state_of({"red plane": ["red", "green"], "storage area": ["blue", "red"]})
    result = compile_json(
        {"steps": [{"op": "unstack", "from": ["red plane", "storage area", "storage area"]}]}, state
    )
    assert result.ok, result.reason
    assert [(t.cube, t.zone.value) for t in result.transfers] == [
        ("green-1", "stack"),
        ("red-2", "storage"),
        ("blue-1", "storage"),
    ]
    replay_checks_targets(result, state)
    assert result.predicted.final()["storage area"] == [] and result.predicted.final()[
        "red plane"
    ] == ["red"]


def test_a_covered_cube_is_refused_not_dug_out():
    state = state_of({"storage area": ["green", "red"], "center": ["blue"]})
    result = compile_json(
        {"steps": [{"op": "move", "cubes": {"colors": ["green"]}, "to": "green plane"}]}, state
    )
    assert not result.ok
    assert "green-1" in result.reason and "covered by red-1" in result.reason
    assert result.plan == {"warning": "instruction unclear or invalid: " + result.reason}


def test_not_enough_cubes_of_a_colour_is_refused_with_the_counts():
    result = compile_json(
        {
            "steps": [
                {"op": "move", "count": 3, "cubes": {"colors": ["green"]}, "to": "storage area"}
            ]
        }
    )
    assert not result.ok
    assert "needs 3 green cube" in result.reason and "2 match" in result.reason


def test_a_stack_needing_a_colour_that_is_not_exposed_is_refused_step_by_step():
    state = state_of({"center": ["red", "blue"], "storage area": ["green", "red"]})
    program = {"steps": [{"op": "stack", "at": "red plane", "order": ["red", "green"]}]}
    result = _compile_procedural(TaskProgram.from_dict(program), state)
    assert not result.ok
    assert "1 green cube(s) from the free surface" in result.reason and "only 0" in result.reason
    # compile_program then plans it as its goal (docs/goals.md): the covering red goes aside
    planned = compile_json(program, state)
    assert planned.ok, planned.reason
    assert planned.predicted.final()["red plane"] == ["red", "green"]
    assert len(planned.transfers) == 2  # red off the storage stack, then green
    # from the storage stack too: red comes off first, which exposes the green cube
    from_storage = {
        "op": "stack",
        "at": "blue plane",
        "order": ["red", "green"],
        "from": ["surface", "storage area"],
    }
    result = compile_json({"steps": [from_storage]}, state)
    assert result.ok, result.reason
    # the center red would come first by the search order, but then the green stays covered
    assert [(t.cube, t.source.value) for t in result.transfers] == [
        ("red-2", "storage area"),
        ("green-1", "storage area"),
    ]
    replay_checks_targets(result, state)


def test_stacking_in_an_order_the_plates_make_impossible_is_refused_step_by_step():
    # the only blue cube is under the red one on the storage plate
    state = state_of({"storage area": ["blue", "red"], "center": ["green"]})
    program = {
        "steps": [{"op": "stack", "at": "red plane", "order": ["blue", "red"], "from": ["plates"]}]
    }
    result = _compile_procedural(TaskProgram.from_dict(program), state)
    assert not result.ok and "blue" in result.reason
    # as a goal: the red goes aside, blue goes on, then the red (docs/goals.md)
    planned = compile_json(program, state)
    assert planned.ok and planned.predicted.final()["red plane"] == ["blue", "red"]
    assert len(planned.transfers) == 3
    reverse_ok = compile_json(
        {
            "steps": [
                {"op": "stack", "at": "red plane", "order": ["red", "blue"], "from": ["plates"]}
            ]
        },
        state,
    )
    assert reverse_ok.ok and reverse_ok.predicted.final()["red plane"] == ["red", "blue"]


def test_building_on_a_plate_that_holds_cubes_needs_on_top():
    state = state_of({"red plane": ["green"], "center": ["red", "blue"]})
    program = {"steps": [{"op": "stack", "at": "red plane", "order": ["red"]}]}
    refused = _compile_procedural(TaskProgram.from_dict(program), state)
    assert not refused.ok and "already holds 1 cube" in refused.reason
    assert "clear the red plane first" in refused.reason  # in words, no field names
    assert "on_top" not in refused.reason
    # compile_program plans the stated stack as a goal: the plate ends holding exactly it
    exact = compile_json(program, state)
    assert exact.ok and exact.predicted.final()["red plane"] == ["red"]
    allowed = compile_json(
        {"steps": [{"op": "stack", "at": "red plane", "order": ["red"], "on_top": True}]}, state
    )
    assert allowed.ok and allowed.predicted.final()["red plane"] == ["green", "red"]


def test_contradictory_constraints_are_refused_naming_both():
    data = {
        "steps": [{"op": "sort"}],
        "constraints": [
            {"kind": "order", "groups": [{"colors": ["green"]}, {"colors": ["blue"]}]},
            {"kind": "order", "groups": [{"colors": ["blue"]}, {"colors": ["green"]}]},
        ],
    }
    result = compile_json(data)
    assert not result.ok
    assert "constraint 1" in result.reason and "constraint 2" in result.reason


def test_a_constraint_no_order_meets_is_refused():
    # only one cube comes from the right zone in that scene: it cannot be in the middle and also first
    data = {
        "steps": [{"op": "sort"}],
        "constraints": [
            {"kind": "contiguous", "moves": {"from": ["right"]}, "position": "middle"},
            {"kind": "starts_with", "moves": [{"from": ["right"]}]},
        ],
    }
    result = compile_json(data)
    assert not result.ok and "constraint" in result.reason


def test_return_to_origin_works_for_plates_and_zones():
    ok = compile_json(
        {
            "steps": [
                {"op": "sort"},
                {
                    "op": "move",
                    "cubes": {"colors": ["green"], "from": ["green plane"]},
                    "to": "random",
                    "bind": "it",
                },
                {"op": "return", "ref": "it", "to": "origin"},
            ]
        }
    )
    assert ok.ok, ok.reason
    last = ok.transfers[-1]
    assert last.cube == ok.transfers[-2].cube and last.destination.value == "green plane"
    # a cube from a zone goes back to a free spot in that zone (PlaceCube's zone targets)
    back = compile_json(
        {
            "steps": [
                {"op": "move", "cubes": {"colors": ["red"]}, "to": "storage area", "bind": "it"},
                {"op": "return", "ref": "it", "to": "origin"},
            ]
        }
    )
    assert back.ok, back.reason
    assert [t.destination.value for t in back.transfers] == ["storage area", "center"]
    assert back.plan["children"][-1] == {"behaviour": "PlaceCube", "target_loc": "center"}
    assert back.predicted.stack(Plate.STORAGE) == []


def test_a_plate_top_the_stack_search_cannot_single_out_is_searched_by_its_plate():
    # both the red and the green plate have a green top: zone "stack" selects the red plate's
    # first, so the green plate's top is searched by the plate's own name
    state = state_of({"red plane": ["green"], "green plane": ["green"]})
    result = compile_json(
        {"steps": [{"op": "unstack", "from": ["green plane"], "to": "storage area"}]}, state
    )
    assert result.ok, result.reason
    assert result.transfers[0].cube == "green-2" and result.transfers[0].zone.value == "green plane"
    search = result.plan["children"][1]
    assert search == {"behaviour": "TargetedSearch", "target_color": "green", "zone": "green plane"}
    other = compile_json(
        {"steps": [{"op": "unstack", "from": ["red plane"], "to": "storage area"}]}, state
    )
    # the thesis's value is kept wherever it selects the intended cube
    assert other.ok and other.transfers[0].cube == "green-1"
    assert other.plan["children"][1]["zone"] == "stack"


def test_a_green_cube_comes_off_the_blue_plate_while_the_green_plate_top_is_green():
    state = state_of({"green plane": ["green"], "blue plane": ["red", "green"]})
    result = compile_json(
        {
            "steps": [
                {
                    "op": "move",
                    "cubes": {"colors": ["green"], "from": ["blue plane"]},
                    "to": "storage area",
                }
            ]
        },
        state,
    )
    assert result.ok, result.reason
    assert result.predicted.stack(Plate.BLUE) == ["red-1"]
    assert [state.color_of(c) for c in result.predicted.stack(Plate.GREEN)] == [Color.GREEN]


def test_unordered_groups_try_the_written_order_first_then_others():
    data = {
        "steps": [
            {"op": "move", "cubes": {"colors": ["red"]}, "to": "storage area", "bind": "r"},
            {"op": "move", "cubes": {"colors": ["blue"]}, "to": "storage area", "bind": "b"},
            {"op": "group", "steps": [{"op": "return", "ref": "r"}, {"op": "return", "ref": "b"}]},
        ]
    }
    result = compile_json(data)
    assert result.ok, result.reason
    assert [t.color.value for t in result.transfers[2:]] == ["blue", "red"]  # red was covered
    data["steps"][2]["ordered"] = True
    refused = compile_json(data)
    assert not refused.ok and "covered by blue" in refused.reason


def test_goals_are_checked_on_the_predicted_state():
    ok = compile_json({"steps": [{"op": "sort"}], "goals": [{"at": "red plane", "count": 2}]})
    assert ok.ok
    refused = compile_json({"steps": [{"op": "sort"}], "goals": [{"at": "red plane", "count": 3}]})
    assert not refused.ok and "red plane ends with 3" in refused.reason


def test_alternation_is_relaxed_only_when_not_strict():
    state = state_of({"center": ["red", "red", "blue"]})
    soft = compile_json({"steps": [{"op": "sort"}], "constraints": [{"kind": "alternate"}]}, state)
    assert soft.ok
    dests = [t.destination.value for t in soft.transfers]
    assert dests[1] == "blue plane"  # red, blue, red: no repeat needed
    only_red = state_of({"center": ["red", "red"]})
    relaxed = compile_json(
        {"steps": [{"op": "sort"}], "constraints": [{"kind": "alternate"}]}, only_red
    )
    assert relaxed.ok and len(relaxed.transfers) == 2
    strict = compile_json(
        {"steps": [{"op": "sort"}], "constraints": [{"kind": "alternate", "strict": True}]},
        only_red,
    )
    assert not strict.ok and "alternate" in strict.reason


def test_a_search_that_runs_out_of_budget_refuses():
    data = {
        "steps": [{"op": "sort"}],
        "constraints": [
            {
                "kind": "order",
                "groups": [
                    {"colors": ["red"], "pick": "last"},
                    {"colors": ["red"], "pick": "first"},
                ],
            }
        ],
    }
    result = compile_program(TaskProgram.from_dict(data), state_of(), max_nodes=3)
    assert not result.ok and "within 3 search steps" in result.reason


def test_a_held_cube_is_put_down_first_and_an_inconsistent_one_is_refused():
    state = state_of()
    state.held = "red-1"  # still in its pile too: not a state the world model can reach
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert not result.ok and "red-1 is on the tool and also in a pile" in result.reason
    state = state_of()
    state.selected = state.stack(Zone.CENTER)[0]
    pick(state)
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert result.ok, result.reason
    assert result.plan["children"][1] == {"behaviour": "PlaceCube", "target_loc": "red plane"}


def test_result_json_form():
    result = compile_json(
        {
            "steps": [
                {"op": "move", "cubes": {"colors": ["blue"], "from": ["right"]}, "to": "red cube"}
            ]
        }
    )
    assert result.ok, result.reason
    data = result.to_dict()
    assert data["transfers"] == [
        {
            "cube": "blue-2",
            "color": "blue",
            "from": "right",
            "zone": "right",
            "target_loc": "red cube",
            "to": "center",
            "step": "1",
        }
    ]
    assert data["predicted_final"]["right"] == ["green"]


def test_compile_json_turns_a_malformed_program_into_a_refusal():
    from langrobot.planning.compiling.compiler import compile_json as compile_text

    state = state_of()
    bad = compile_text('{"steps": [{"op": "move", "to": "attic"}]}', state)
    assert not bad.ok and bad.reason.startswith(
        "invalid task program: steps[0].to: unknown value 'attic'"
    )
    assert "'random'" in bad.reason  # the allowed values are listed
    broken = compile_text("{not json", state)
    assert not broken.ok and "not valid JSON" in broken.reason
    good = compile_text(
        '{"steps": [{"op": "stack", "at": "red plane", "order": ["green", "red"]}]}', state
    )
    assert good.ok and good.predicted.final()["red plane"] == ["green", "red"]


def test_sorting_a_colour_the_scene_does_not_have_is_refused():
    state = state_of({"center": ["green", "blue"]})
    refused = compile_json({"steps": [{"op": "sort", "cubes": {"colors": ["red"]}}]}, state)
    assert not refused.ok and "no red cube in the scene" in refused.reason
    assert "green, blue" in refused.reason or "blue, green" in refused.reason
    # a colour that is there but already sorted is simply nothing to do
    done = state_of({"green plane": ["green"]})
    noop = compile_json({"steps": [{"op": "sort", "cubes": {"colors": ["green"]}}]}, done)
    assert (
        noop.ok
        and noop.plan == {"children": [{"behaviour": "ScanSearchArea"}]}
        and noop.transfers == []
    )


def test_plate_capacity_is_checked_before_searching():
    state = state_of(
        {"center": ["red", "red", "red"], "left": ["red", "red"], "red plane": ["red", "green"]}
    )
    result = compile_json(
        {
            "steps": [
                {"op": "move", "count": "all", "cubes": {"from": ["surface"]}, "to": "red plane"}
            ]
        },
        state,
    )
    assert not result.ok and "would hold 7 cubes" in result.reason and result.nodes <= 2


def test_a_program_the_world_cannot_do_is_refused_with_the_worlds_reason_despite_constraints():
    data = {
        "steps": [{"op": "sort"}, {"op": "stack", "at": "storage area", "order": ["red"]}],
        "constraints": [
            {"kind": "alternate", "strict": True},
            {"kind": "order", "groups": [{"colors": ["blue"]}, {"colors": ["red"]}]},
        ],
    }
    result = compile_json(data)
    assert not result.ok
    assert (
        result.reason.startswith("step 2 (stack on the storage area)")
        and "red cube" in result.reason
    )
    assert result.nodes < 100


def test_a_sort_clears_plates_before_placing_on_them():
    # the red plate holds green under blue: both must leave before a red cube goes there
    state = state_of(
        {"red plane": ["green", "blue"], "bottom": ["red", "red"], "right": ["green"]}, seed=3
    )
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert result.ok, result.reason
    order = [t.cube for t in result.transfers]
    assert (
        order.index("blue-1")
        < order.index("green-1")
        < min(order.index("red-1"), order.index("red-2"))
    )
    assert result.predicted.final()["red plane"] == ["red", "red"]
    replay_checks_targets(result, state)


def test_a_sort_takes_a_detour_when_no_direct_move_is_safe():
    # each plate holds the other's cube: one of them must wait on a free spot
    state = state_of({"red plane": ["blue"], "blue plane": ["red"]})
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert result.ok, result.reason
    assert [t.target_loc for t in result.transfers] == ["random", "red plane", "blue plane"]
    assert result.predicted.final()["red plane"] == ["red"] and result.predicted.final()[
        "blue plane"
    ] == ["blue"]
    replay_checks_targets(result, state)


def test_a_sorted_cube_above_one_to_sort_comes_off_and_goes_back():
    state = state_of({"red plane": ["green", "red"], "center": ["red"]})
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert result.ok, result.reason
    moves = [(t.cube, t.target_loc) for t in result.transfers]
    assert moves[:2] == [("red-1", "random"), ("green-1", "green plane")]
    assert sorted(moves[2:]) == [("red-1", "red plane"), ("red-2", "red plane")]
    assert result.predicted.final()["red plane"] == ["red", "red"]


def test_a_sort_refuses_step_by_step_when_a_cube_outside_it_covers_one_inside():
    state = state_of({"red plane": ["blue", "green"]})
    program = {"steps": [{"op": "sort", "cubes": {"colors": ["blue"]}}]}
    result = _compile_procedural(TaskProgram.from_dict(program), state)
    assert not result.ok
    assert "blue-1 (blue) at red plane is covered by green-1" in result.reason
    assert "not part of this sort" in result.reason
    # as a goal: the green goes aside to a zone, then blue to its plate
    planned = compile_json(program, state)
    assert planned.ok and planned.predicted.final()["blue plane"] == ["blue"]
    assert len(planned.transfers) == 2


def test_a_sort_picks_same_coloured_cubes_off_later_plates_before_topping_their_plate():
    # once a red cube tops the red plate, TargetedSearch(red, stack) can never reach red-1
    # on the green plate; so red-1 (under green-1) must reach the red plate first
    state = state_of(
        {"green plane": ["red", "green"], "blue plane": ["green"], "center": ["blue", "red"]},
        seed=6,
    )
    result = compile_json({"steps": [{"op": "sort"}]}, state)
    assert result.ok, result.reason
    order = [(t.cube, t.target_loc) for t in result.transfers]
    assert len(order) == 6
    assert order[0] == ("green-1", "random")
    assert order.index(("red-1", "red plane")) < order.index(("red-2", "red plane"))
    replay_checks_targets(result, state)


def test_returning_cubes_that_are_already_home_is_nothing_to_do():
    data = {
        "steps": [
            {
                "op": "move",
                "cubes": {"colors": ["green"], "from": ["right"]},
                "to": "green plane",
                "bind": "it",
            },
            {"op": "return", "ref": "it"},
        ]
    }
    result = compile_json(data)
    assert result.ok, result.reason
    assert [t.cube for t in result.transfers] == ["green-2"]


_DETERMINISM_SCRIPT = """
import json
from langrobot.planning.compiling.compiler import compile_json
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState
programs = [
    {"steps": [{"op": "sort"}], "constraints": [{"kind": "alternate"}]},
    {"steps": [{"op": "group", "steps": [{"op": "move", "cubes": {"colors": ["red"]}, "to": "storage area"},
               {"op": "move", "cubes": {"colors": ["blue"]}, "to": "random"}], "bind": "x"},
               {"op": "return", "ref": "x"}, {"op": "sort"}]},
    {"steps": [{"op": "stack", "at": "red plane", "order": ["green", "green", "green"]}]},
]
scenes = [WorldState.from_scene(DEFAULT_SCENE),
          WorldState.from_scene(scene_from_dict({"seed": 6, "cubes": {"green plane": ["red", "green"], "center": ["blue", "red"]}}))]
print(json.dumps([compile_json(p, s).to_dict() for p in programs for s in scenes], sort_keys=True))
"""


def test_plans_do_not_depend_on_the_hash_seed():
    import os
    import subprocess
    import sys

    outputs = []
    for seed in ("1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        run = subprocess.run(
            [sys.executable, "-c", _DETERMINISM_SCRIPT], capture_output=True, text=True, env=env
        )
        assert run.returncode == 0, run.stderr
        outputs.append(run.stdout)
    first = json.loads(outputs[0])
    for item in first:
        item.pop("seconds")
    second = json.loads(outputs[1])
    for item in second:
        item.pop("seconds")
    assert first == second
    # the second program on the second scene reaches red-1 on the green plate by the plate's
    # own name; the third needs three green cubes, which neither scene has
    assert [item["ok"] for item in first] == [True, True, True, True, False, False]


def test_the_examples_in_the_docs_compile():
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "task-programs.md").read_text(
        encoding="utf-8"
    )
    programs = [json.loads(b) for b in re.findall(r"```json\n(.*?)```", text, re.S)]
    programs = [p for p in programs if "steps" in p]
    assert len(programs) >= 5
    for data in programs:
        result = compile_json(data)
        assert result.ok, (data, result.reason)
