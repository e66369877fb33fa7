"""Each skill's SUCCESS, RUNNING and FAILURE paths on the real cell, and every registry value.

Plans run through the real executor (py_trees tree, MuJoCo cell, perception).
Where a failure path is one the validator would refuse up front, the plan is run
with ``validate=False`` so that the skill's own check is what fails.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from langrobot.bt.executor import SimExecutor
from langrobot.bt.record import finals_agree
from langrobot.bt.watch import Watch
from langrobot.cell.sim import MujocoCell
from langrobot.plans.registry import load_registry
from langrobot.world.effects import SkillFailure, select_target
from langrobot.world.locations import Zone
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState
from plan_snippets import SCAN, move, plan

REG = load_registry()


def allowed(skill: str, param: str) -> list[str]:
    return list(REG.skill(skill).params[param].allowed_values)


def run(ex: SimExecutor, p: dict, **kw) -> tuple[dict, Watch]:
    watch = Watch()
    record = ex.execute(p, hooks=watch.hooks(), **kw)
    return record, watch


def poses(cell: MujocoCell) -> dict[str, np.ndarray]:
    return {cid: pos.copy() for cid, (pos, _q) in cell.cube_poses().items()}


def unchanged(before: dict, after: dict) -> bool:
    return all(np.allclose(before[c], after[c], atol=1e-4) for c in before)


# --- ScanSearchArea -------------------------------------------------------------------


@pytest.mark.parametrize("colors", [None, *allowed("ScanSearchArea", "colors"), ["red", "blue"]])
def test_scan_succeeds_and_writes_the_scene_map(make_executor, colors):
    ex = make_executor()
    step = dict(SCAN) if colors is None else {**SCAN, "colors": colors}
    record, watch = run(ex, plan(step))
    assert record["status"] == "succeeded"
    bb = watch.ticks[-1]["blackboard"]
    wanted = (
        {"red", "green", "blue"}
        if colors is None
        else set([colors] if isinstance(colors, str) else colors)
    )
    assert set(bb["color_pos_dict"]) == wanted
    assert {e["color"] for e in bb["scene_map"]} <= wanted
    # the default scene has 6 cubes; the restricted map lists exactly the wanted colours' cubes
    counts = {"red": 2, "green": 2, "blue": 2}
    assert len(bb["scene_map"]) == sum(counts[c] for c in wanted)
    assert {"red", "green", "blue", "yellow"} <= set(bb["plane_pos"])
    assert bb["current_color_pos"] is None and bb["stack_pick_required"] is False
    assert ex.memory.perceived


def test_scan_runs_while_the_arm_moves_out_of_view(make_executor):
    ex = make_executor()
    x, y = ex.layout.center_of(Zone.CENTER)
    ex.cell.move_tool(x, y, 0.7).run()  # the arm above the table, in the camera's view
    record, watch = run(ex, plan(SCAN, move("green", "center", "red plane"), SCAN))
    assert record["status"] == "succeeded"
    statuses = watch.statuses(1)
    assert "RUNNING" in statuses and statuses[-1] == "SUCCESS"


class CoveredCameraCell(MujocoCell):
    """The default cell with a cap on the camera lens: black images, no depth."""

    def capture(self):
        frame = super().capture()
        return dataclasses.replace(
            frame, rgb=np.zeros_like(frame.rgb), depth=np.zeros_like(frame.depth)
        )


def test_scan_fails_when_nothing_is_detected_within_its_time_limit():
    cell = CoveredCameraCell(DEFAULT_SCENE)
    try:
        ex = SimExecutor(DEFAULT_SCENE, cell=cell)
        record, watch = run(ex, plan(SCAN))
    finally:
        cell.close()
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "nothing_detected"
    assert record["execution"]["failed_behaviour"] == "ScanSearchArea"
    assert watch.statuses(1).count("RUNNING") >= 10
    limit = REG.skill("ScanSearchArea").time_limit_s
    assert limit <= record["execution"]["sim_seconds"] <= limit + 0.5


# --- StackingInit / StackingAdvance ---------------------------------------------------


@pytest.mark.parametrize(
    "order, target_loc",
    [(c, None) for c in allowed("StackingInit", "stack_color_order")]
    + [(["blue", "red", "green"], t) for t in allowed("StackingInit", "target_loc")],
)
def test_stacking_init_starts_a_sequence(make_executor, order, target_loc):
    ex = make_executor()
    step = {"behaviour": "StackingInit", "stack_color_order": order}
    if target_loc is not None:
        step["target_loc"] = target_loc
    record, watch = run(ex, plan(SCAN, step))
    assert record["status"] == "succeeded"
    bb = watch.ticks[-1]["blackboard"]
    assert bb["color_order"] == ([order] if isinstance(order, str) else order)
    assert bb["stack_index"] == 0 and bb["in_sequence"] is True
    assert bb["stack_target_loc"] == target_loc
    assert record["moves"] == []


def test_stacking_init_with_an_unknown_colour_is_refused_before_the_first_tick(make_executor):
    ex = make_executor()
    step = {"behaviour": "StackingInit", "stack_color_order": ["red", "yellow"]}
    record, watch = run(ex, plan(SCAN, step), validate=False)
    assert record["status"] == "rejected"
    assert "step 2 StackingInit" in record["message"] and "stack_color_order" in record["message"]
    assert watch.ticks == []


def test_stacking_advance_moves_the_pointer(make_executor):
    ex = make_executor()
    init = {"behaviour": "StackingInit", "stack_color_order": ["green", "blue"]}
    record, watch = run(ex, plan(SCAN, init, {"behaviour": "StackingAdvance"}))
    assert record["status"] == "succeeded"
    assert watch.ticks[-1]["blackboard"]["stack_index"] == 1


def test_stacking_advance_fails_without_a_sequence(make_executor):
    ex = make_executor()
    record, _ = run(ex, plan(SCAN, {"behaviour": "StackingAdvance"}), validate=False)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "sequence_invalid"
    assert record["execution"]["failed_step"] == 2


# --- TargetedSearch -----------------------------------------------------------------

EVERY_ZONE = scene_from_dict(
    {
        "seed": 3,
        "cubes": {
            "left": ["red"],
            "right": ["green"],
            "top": ["blue"],
            "bottom": ["red"],
            "center": ["green"],
            "red plane": ["blue"],
            "green plane": ["red"],
            "blue plane": ["green"],
            "storage area": ["blue"],
        },
    }
)


@pytest.mark.parametrize("zone", [None, *allowed("TargetedSearch", "zone")])
@pytest.mark.parametrize("color", [None, *allowed("TargetedSearch", "target_color")])
def test_targeted_search_selects_by_colour_and_zone(make_executor, color, zone):
    ex = make_executor(EVERY_ZONE)
    step: dict = {"behaviour": "TargetedSearch"}
    if color is not None:
        step["target_color"] = color
    if zone is not None:
        step["zone"] = zone
    record, watch = run(ex, plan(SCAN, step), validate=False)
    try:
        expected = select_target(WorldState.from_scene(EVERY_ZONE), color, zone)
    except SkillFailure:
        expected = None
    if expected is None:
        assert record["status"] == "failed"
        assert record["execution"]["failure_reason"] == "target_not_found"
        assert [r["kind"] for r in record["execution"]["recoveries"]] == ["rescan_search"]
        return
    assert record["status"] == "succeeded", record["message"]
    picked_color, xyz = watch.ticks[-1]["blackboard"]["current_color_pos"]
    truth = ex.cell.cube_poses()[expected][0]
    assert picked_color == ex.cell.cube_colors()[expected]
    assert math.dist(xyz[:2], truth[:2]) < 0.01
    assert ex.memory.state.selected == expected
    source = watch.ticks[-1]["blackboard"]["current_color_source"]
    where = ex.cell.cube_levels()[expected][0]
    assert source == (
        "storage" if where == "storage area" else "stack" if "plane" in where else "surface"
    )


def test_targeted_search_scans_first_when_nothing_was_ever_perceived(make_executor):
    ex = make_executor()
    record, watch = run(ex, plan(move("green", "center", "red plane")))
    assert record["status"] == "succeeded"
    scans = watch.of_type("scan")
    assert scans and scans[0]["step"] == 1
    assert finals_agree(record["final"], record["validation"]["predicted_final"])


@pytest.mark.parametrize("recovery", [True, False])
def test_targeted_search_rescans_once_then_fails(make_executor, recovery):
    ex = make_executor(recovery=recovery)
    steps = plan(
        SCAN,
        move("green", "center", "red plane")[:2],
        {"behaviour": "TargetedSearch", "target_color": "red", "zone": "left"},
    )
    record, watch = run(ex, steps, validate=False)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "target_not_found"
    assert record["execution"]["failed_step"] == 4
    statuses = watch.statuses(4)
    kinds = [r["kind"] for r in record["execution"]["recoveries"]]
    if recovery:
        # the rescan first moves the arm (holding the green cube) out of the camera's view
        assert "RUNNING" in statuses and kinds == ["rescan_search"]
    else:
        assert "RUNNING" not in statuses and kinds == []
    assert record["execution"]["holding"] == "green-1"


# --- PickUpCube -----------------------------------------------------------------------


def test_pick_runs_then_succeeds_and_updates_the_memory(make_executor):
    ex = make_executor()
    record, watch = run(ex, plan(SCAN, move("green", "center", "red plane")))
    assert record["status"] == "succeeded"
    statuses = watch.statuses(3)
    assert statuses.count("RUNNING") >= 5 and "SUCCESS" in statuses
    # while the place step carried the cube, the blackboard said a cube was on the cup;
    # from the release on (the check after the place) it says the cup is empty
    during_place = [t for t in watch.ticks if t["nodes"][4]["status"] == "RUNNING"]
    held = [t["blackboard"]["picked_up"] for t in during_place]
    assert held[0] and not held[-1] and held == sorted(held, reverse=True)
    assert during_place[0]["blackboard"]["pickup_history"][0]["cube"] == "green-1"
    assert record["moves"] == [
        {"cube": "green-1", "color": "green", "from": "center", "to": "red plane"}
    ]


def test_pick_without_a_target_fails_and_nothing_moves(make_executor):
    ex = make_executor()
    before = poses(ex.cell)
    record, _ = run(ex, plan(SCAN, {"behaviour": "PickUpCube"}), validate=False)
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "pick_failed"
    assert "TargetedSearch must come first" in record["message"]
    assert unchanged(before, poses(ex.cell))


def test_pick_while_holding_fails(make_executor):
    ex = make_executor()
    steps = plan(SCAN, move("green", "center", None)[:2], move("red", "center", None)[:2])
    record, _ = run(ex, steps, validate=False)
    assert record["status"] == "failed"
    assert record["execution"]["failed_step"] == 5
    assert "already holds green-1" in record["message"]


def _misplace_green_after_scan(ex: SimExecutor):
    """After the scan, the memory believes green-1 lies in the empty top zone (a perception error)."""
    top = ex.layout.center_of(ex.layout.location_at(1.85, 0.0))

    def on_event(event):
        if event.get("type") == "step_ended" and event["behaviour"] == "ScanSearchArea":
            pile = ex.memory.state.pile_of("green-1")
            pile.xy = top

    return on_event


@pytest.mark.parametrize("recovery", [True, False])
def test_pick_that_senses_nothing_rescans_and_retries(make_executor, recovery):
    ex = make_executor(recovery=recovery)
    watch = Watch()
    hooks = watch.hooks()
    misplace = _misplace_green_after_scan(ex)
    hooks.on_event = lambda e: (watch.events.append(e), misplace(e))
    record = ex.execute(plan(SCAN, move("green", "center", "red plane")), hooks=hooks)
    kinds = [r["kind"] for r in record["execution"]["recoveries"]]
    if recovery:
        assert record["status"] == "succeeded", record["message"]
        assert kinds == ["retry_pick"]
        assert record["moves"] == [
            {"cube": "green-1", "color": "green", "from": "center", "to": "red plane"}
        ]
    else:
        assert record["status"] == "failed"
        assert record["execution"]["failure_reason"] == "pick_failed"
        assert "nothing sensed" in record["message"]
        assert kinds == [] and record["moves"] == []


# --- PlaceCube ------------------------------------------------------------------------

PLACE_CASES = {
    "red plane": move("green", "center", "red plane"),
    "green plane": move("blue", "right", "green plane"),
    "blue plane": move("red", "center", "blue plane"),
    "storage area": move("green", "right", "storage area"),
    "red cube": move("green", "center", "red cube"),
    "green cube": move("blue", "right", "green cube"),
    "blue cube": move("red", "center", "blue cube"),
    "random": move("green", "center", "random"),
    "sort_planes": move("blue", "right", "sort_planes"),
    # langrobot's additions: a zone name is a free spot in that zone
    "left": move("green", "center", "left"),
    "right": move("red", "center", "right"),
    "top": move("blue", "right", "top"),
    "bottom": move("green", "right", "bottom"),
    "center": move("blue", "right", "center"),
}


def test_every_place_target_of_the_registry_has_a_case():
    assert set(PLACE_CASES) == set(allowed("PlaceCube", "target_loc"))


@pytest.mark.parametrize("target_loc", list(PLACE_CASES))
def test_place_puts_the_cube_where_the_world_model_says(make_executor, target_loc):
    ex = make_executor()
    record, watch = run(ex, plan(SCAN, PLACE_CASES[target_loc]))
    assert record["status"] == "succeeded", record["message"]
    assert "RUNNING" in watch.statuses(4)
    assert finals_agree(record["final"], record["validation"]["predicted_final"]), record["final"]
    predicted = [(m["color"], m["from"], m["to"]) for m in record["validation"]["predicted_moves"]]
    assert [(m["color"], m["from"], m["to"]) for m in record["moves"]] == predicted
    assert record["history"][0]["target_loc"] == target_loc


def test_place_without_target_uses_the_stacking_target(make_executor):
    ex = make_executor()
    init = {
        "behaviour": "StackingInit",
        "stack_color_order": ["blue"],
        "target_loc": "storage area",
    }
    record, _ = run(ex, plan(SCAN, init, move(None, "right", None)))
    assert record["status"] == "succeeded", record["message"]
    assert record["final"]["storage area"] == ["blue"]
    assert finals_agree(record["final"], record["validation"]["predicted_final"])


def test_place_with_nothing_held_fails(make_executor):
    ex = make_executor()
    before = poses(ex.cell)
    record, _ = run(
        ex, plan(SCAN, {"behaviour": "PlaceCube", "target_loc": "red plane"}), validate=False
    )
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "place_invalid"
    assert "nothing is held" in record["message"]
    assert unchanged(before, poses(ex.cell))
