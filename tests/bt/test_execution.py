"""Plans of every thesis class on the real cell, refusals, drops, stops, limits and the record."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from py_trees.blackboard import Blackboard

from langrobot.bt.blackboard import NAMESPACE_ROOT
from langrobot.bt.record import finals_agree
from langrobot.bt.watch import Watch
from langrobot.perception import load_scene_map
from langrobot.plans.registry import load_registry
from langrobot.world.scene import scene_from_dict
from plan_snippets import SCAN, move, plan

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "plans"
CLASS_PLANS = [
    "fig18_green_to_red.json",
    "c1_t01_sort_by_color.json",
    "c2_t03_sort_then_move_red_top_to_green.json",
    "c3_t04_mixed_stack_red_plane.json",
    "c4_t44_storage_then_sort.json",
]

RECORD_FIELDS = {
    "instruction",
    "scene",
    "planner",
    "status",
    "message",
    "plan",
    "planning",
    "execution",
    "moves",
    "final",
}
EXECUTION_FIELDS = {"bt_steps", "sim_seconds", "wall_seconds", "failed_behaviour", "failure_reason"}


def poses(cell) -> dict[str, np.ndarray]:
    return {cid: pos.copy() for cid, (pos, _q) in cell.cube_poses().items()}


@pytest.mark.parametrize("name", CLASS_PLANS)
def test_class_plans_end_where_the_world_model_predicts(make_executor, name):
    ex = make_executor()
    p = json.loads((EXAMPLES / name).read_text())
    record = ex.execute(p, instruction=name)
    assert record["status"] == "succeeded", record["message"]
    assert set(record) >= RECORD_FIELDS and set(record["execution"]) >= EXECUTION_FIELDS
    assert record["execution"]["bt_steps"] == len(p["children"])
    assert record["execution"]["failure_reason"] is None
    assert finals_agree(record["final"], record["validation"]["predicted_final"]), record["final"]
    predicted = sorted(
        (m["color"], m["from"], m["to"]) for m in record["validation"]["predicted_moves"]
    )
    assert sorted((m["color"], m["from"], m["to"]) for m in record["moves"]) == predicted
    assert record["message"] == f"placed {len(predicted)} cube" + (
        "" if len(predicted) == 1 else "s"
    )
    json.dumps(record)  # the record is plain JSON


INVALID = [
    (plan(SCAN, {"behaviour": "Fly"}), ["step 2", "unknown behaviour 'Fly'"]),
    (
        plan(SCAN, {"behaviour": "PickUpCube", "speed": 3}),
        ["step 2 PickUpCube", "unknown parameter 'speed'"],
    ),
    (
        plan(
            SCAN,
            {"behaviour": "TargetedSearch", "target_color": "purple"},
            {"behaviour": "PickUpCube"},
        ),
        ["step 2 TargetedSearch", "target_color='purple' is not allowed"],
    ),
    (plan(SCAN, move("green", "moon", "red plane")), ["step 2 TargetedSearch", "zone='moon'"]),
    (
        plan(
            SCAN,
            move("green", "center", "red plane")[:2],
            {"behaviour": "PlaceCube", "target_loc": "sky"},
        ),
        ["step 4 PlaceCube", "target_loc='sky'"],
    ),
    ('{"children": [{"behaviour": "ScanSearchArea"},', ["not valid JSON"]),
    ([{"behaviour": "ScanSearchArea"}], ["a plan is a JSON object"]),
    ({"children": []}, ["non-empty list"]),
    (
        plan(SCAN, {"behaviour": "PlaceCube", "target_loc": "red plane"}),
        ["step 2 PlaceCube", "nothing is held"],
    ),
    (
        plan(SCAN, move("red", "left", "red plane")),
        ["step 2 TargetedSearch", "no red cube is exposed in left"],
    ),
    (plan(SCAN, move("green", "center", "red plane")[:2]), ["still on the suction cup"]),
]


@pytest.mark.parametrize("bad, words", INVALID)
def test_invalid_plans_are_rejected_and_nothing_moves(make_executor, bad, words):
    ex = make_executor()
    before, t0 = poses(ex.cell), ex.cell.time()
    watch = Watch()
    record = ex.execute(bad, hooks=watch.hooks())
    assert record["status"] == "rejected"
    for w in words:
        assert w in record["message"], record["message"]
    assert record["execution"]["failure_reason"] == "invalid_plan"
    assert record["moves"] == [] and watch.ticks == []
    assert ex.cell.time() == t0
    after = poses(ex.cell)
    assert all(np.allclose(before[c], after[c]) for c in before)


def test_a_refusal_runs_nothing(make_executor):
    ex = make_executor()
    t0 = ex.cell.time()
    record = ex.execute({"warning": "instruction unclear or invalid: there is no yellow cube"})
    assert record["status"] == "rejected"
    assert record["message"] == "refused: instruction unclear or invalid: there is no yellow cube"
    assert record["execution"]["failure_reason"] is None
    assert ex.cell.time() == t0 and record["moves"] == []


# --- drops -------------------------------------------------------------------------

DROP_SCENE = scene_from_dict(
    {"seed": 0, "cubes": {"center": ["green", "red"], "left": ["green"], "right": ["blue"]}}
)
DROP_PLAN = plan(SCAN, move("green", "center", "red plane"))


def _drop_on_first_place_tick(ex):
    state = {"dropped": False}

    def after_tick(info):
        place = info["nodes"][4]
        if place["status"] == "RUNNING" and not state["dropped"] and ex.cell.holding():
            ex.cell.set_vacuum(False)  # the cube falls off the cup in transport
            state["dropped"] = True

    return after_tick, state


def test_a_dropped_cube_is_found_where_it_fell_and_placed(make_executor):
    ex = make_executor(DROP_SCENE)
    after_tick, state = _drop_on_first_place_tick(ex)
    watch = Watch(after_tick=after_tick)
    record = ex.execute(DROP_PLAN, hooks=watch.hooks())
    assert state["dropped"]
    assert record["status"] == "succeeded", record["message"]
    recoveries = record["execution"]["recoveries"]
    assert [r["kind"] for r in recoveries] == ["dropped"]
    assert recoveries[0]["cube"] == "green-1"
    assert watch.of_type("recovery")[0]["kind"] == "dropped"
    # the cube that fell (into the left zone, next to the other green cube) is the one placed
    levels = ex.cell.cube_levels()
    assert recoveries[0]["found_at"] == "left"
    assert levels["green-1"] == ("red plane", 0) and levels["green-2"] == ("left", 0)
    assert finals_agree(record["final"], record["validation"]["predicted_final"])


def test_a_drop_without_recovery_fails_with_reason_dropped(make_executor):
    ex = make_executor(DROP_SCENE, recovery=False)
    after_tick, state = _drop_on_first_place_tick(ex)
    record = ex.execute(DROP_PLAN, hooks=Watch(after_tick=after_tick).hooks())
    assert state["dropped"]
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "dropped"
    assert record["execution"]["failed_behaviour"] == "PlaceCube"
    assert record["execution"]["recoveries"] == []
    assert record["final"]["red plane"] == []


# --- stop, time limits, blackboard, persistence ------------------------------------------


def test_stop_halts_within_one_tick_and_the_cube_stays_held(make_executor):
    ex = make_executor()
    watch = Watch(stop_when=lambda info: info["nodes"][4]["status"] == "RUNNING")
    record = ex.execute(plan(SCAN, move("green", "center", "red plane")), hooks=watch.hooks())
    first = next(i for i, t in enumerate(watch.ticks) if t["nodes"][4]["status"] == "RUNNING")
    assert len(watch.ticks) == first + 1  # no tick after the one the stop was asked at
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "stopped"
    assert record["execution"]["failed_behaviour"] == "PlaceCube"
    assert record["execution"]["holding"] == "green-1"
    assert ex.cell.holding()
    assert record["message"] == (
        "stopped during step 4 PlaceCube(target_loc=red plane); green-1 is still on the suction cup"
    )
    assert "PlaceCube" in ex.last_tree_text and "[*]" in ex.last_tree_text
    t = ex.cell.time()
    assert record["execution"]["sim_seconds"] == pytest.approx(t, abs=1e-3)


def test_a_skill_over_its_time_limit_fails_with_timeout(make_executor, tmp_path):
    data = yaml.safe_load(load_registry().text)
    for skill in data["skills"]:
        if skill["name"] == "PickUpCube":
            skill["time_limit_s"] = 1.0
    path = tmp_path / "registry.yaml"
    path.write_text(yaml.safe_dump(data))
    ex = make_executor(registry=load_registry(path))
    record = ex.execute(plan(SCAN, move("green", "center", "red plane")))
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "timeout"
    assert record["execution"]["failed_behaviour"] == "PickUpCube"
    assert 1.0 <= record["execution"]["sim_seconds"] <= 1.2


def test_each_run_has_its_own_blackboard_namespace_and_leaves_nothing(make_executor):
    ex = make_executor()
    spaces = []
    watch = Watch(after_tick=lambda info: spaces.append(info["blackboard"]))
    ex.execute(plan(SCAN, move("green", "center", "red plane")), hooks=watch.hooks())
    assert not any(k.startswith(NAMESPACE_ROOT) for k in Blackboard.storage)
    assert spaces[0]["stack_history"] == []
    second = Watch()
    record = ex.execute(plan(SCAN, move("green", "right", "green plane")), hooks=second.hooks())
    assert record["status"] == "succeeded"
    first_bb = second.ticks[0]["blackboard"]
    assert first_bb["stack_history"] == [] and first_bb["picked_up"] is False
    assert not any(k.startswith(NAMESPACE_ROOT) for k in Blackboard.storage)


def test_memory_history_and_scene_map_persist_between_commands(make_executor, tmp_path):
    ex = make_executor(
        scene_map_path=tmp_path / "scene_map.json", history_path=tmp_path / "history.json"
    )
    first = ex.execute(plan(SCAN, move("green", "center", "red plane")), instruction="first")
    # the second command's scene is the cell as the first left it, and its plan is checked on the memory
    second = ex.execute(plan(SCAN, move("green", "stack", "green plane")), instruction="second")
    assert first["status"] == second["status"] == "succeeded"
    assert second["scene"]["cubes"]["red plane"] == ["green"]
    saved = json.loads((tmp_path / "scene_map.json").read_text())
    assert {"scene_map", "plane_pos", "color_pos_dict", "state"} <= set(saved)
    restored = load_scene_map(tmp_path / "scene_map.json")
    assert finals_agree(second["final"], restored.final())
    history = json.loads((tmp_path / "history.json").read_text())
    assert [(h["instruction"], h["from"], h["to"]) for h in history] == [
        ("first", "center", "red plane"),
        ("second", "red plane", "green plane"),
    ]
    assert ex.scene_map()["state"] == saved["state"]


def test_events_and_ticks_report_every_node(make_executor):
    ex = make_executor()
    watch = Watch()
    record = ex.execute(plan(SCAN, move("green", "center", "red plane")), hooks=watch.hooks())
    assert record["execution"]["ticks"] == len(watch.ticks)
    names = [n["name"] for n in watch.ticks[0]["nodes"]]
    assert names == [
        "plan",
        "1 ScanSearchArea",
        "2 TargetedSearch(target_color=green, zone=center)",
        "3 PickUpCube",
        "4 PlaceCube(target_loc=red plane)",
    ]
    started = [e["step"] for e in watch.of_type("step_started")]
    ended = [(e["step"], e["status"]) for e in watch.of_type("step_ended")]
    assert started == [1, 2, 3, 4] and ended == [(i, "success") for i in range(1, 5)]
    assert watch.of_type("move") == [
        {
            "type": "move",
            "step": 4,
            "cube": "green-1",
            "color": "green",
            "from": "center",
            "to": "red plane",
        }
    ]


def test_a_stop_before_the_first_tick_moves_nothing(make_executor):
    ex = make_executor()
    t0 = ex.cell.time()
    watch = Watch(stop_when=lambda info: True)
    watch.ticks.append({"tick": 0, "nodes": [], "blackboard": {}})  # ask to stop at once
    record = ex.execute(plan(SCAN, move("green", "center", "red plane")), hooks=watch.hooks())
    assert record["status"] == "failed" and record["execution"]["failure_reason"] == "stopped"
    assert record["message"] == "stopped before the first tick"
    assert record["execution"]["bt_steps"] == 0 and ex.cell.time() == t0


def test_plans_run_with_perception_noise(make_executor):
    ex = make_executor(noise_mm=3.0)
    p = json.loads((EXAMPLES / "c1_t01_sort_by_color.json").read_text())
    record = ex.execute(p)
    assert record["status"] == "succeeded", record["message"]
    assert finals_agree(record["final"], record["validation"]["predicted_final"])
