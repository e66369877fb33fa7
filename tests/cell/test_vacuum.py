"""Vacuum: picked cubes move with the tool, released cubes stay, failures are reported."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from langrobot.cell.interface import OpStatus
from langrobot.cell.operations import ALREADY_HOLDING, NOT_ATTACHED, NOT_HOLDING, NOTHING_SENSED
from langrobot.cell.sim import DEFAULT_MOTION, MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Plate, Zone
from langrobot.world.scene import scene_from_dict

SCENE = scene_from_dict({"seed": 6, "cubes": {"center": ["red", "blue"], "left": ["green"]}})


def _pos(cell: MujocoCell, cid: str) -> np.ndarray:
    return cell.cube_poses()[cid][0]


def test_picked_cube_moves_with_the_tool_and_released_cube_stays() -> None:
    with MujocoCell(SCENE) as cell:
        p = _pos(cell, "red-1")
        assert cell.pick(p[0], p[1]).run().status is OpStatus.SUCCEEDED
        assert cell.holding() and cell.vacuum()
        assert cell.attached_cube() == "red-1"
        q = _pos(cell, "blue-1")
        res = cell.pick(q[0], q[1]).run()
        assert res.status is OpStatus.FAILED and res.reason == ALREADY_HOLDING
        tool0, _ = cell.tool_site_pose()
        off0 = _pos(cell, "red-1") - tool0
        op = cell.place(*L.center_of(Plate.GREEN), L.support_z(Plate.GREEN))
        released_at = None
        while not (res := op.advance(0.04)).done:
            tool, _ = cell.tool_site_pose()
            if cell.vacuum():
                assert np.linalg.norm(_pos(cell, "red-1") - tool - off0) < 0.001
            elif released_at is None:
                cell.idle(0.0)
                released_at = _pos(cell, "red-1")
            else:
                assert np.linalg.norm(_pos(cell, "red-1") - released_at) < 0.002
        assert res.status is OpStatus.SUCCEEDED
        assert not cell.holding()
        # the tool is gone; the cube stays where it was put
        rest = _pos(cell, "red-1")
        assert cell.go_home().run().status is OpStatus.SUCCEEDED
        cell.idle(2.0)
        assert np.linalg.norm(_pos(cell, "red-1") - rest) < 0.001
        assert abs(rest[2] - L.cube_center_z(Plate.GREEN, 0)) < 0.001


def test_pick_over_empty_table_or_bare_plate_fails() -> None:
    with MujocoCell(SCENE) as cell:
        for x, y in (L.center_of(Zone.TOP), L.center_of(Plate.BLUE)):
            res = cell.pick(x, y).run()
            assert res.status is OpStatus.FAILED and res.reason == NOTHING_SENSED
            assert not cell.holding()
        assert cell.ground_truth_moves() == []


def test_suction_on_over_empty_table_is_not_holding() -> None:
    with MujocoCell(SCENE) as cell:
        x, y = L.center_of(Zone.BOTTOM)
        assert cell.move_tool(x, y, L.table_top_z + 0.004).run().status is OpStatus.SUCCEEDED
        cell.set_vacuum(True)
        cell.idle(0.2)
        assert cell.vacuum() and not cell.holding()
        assert cell.attached_cube() is None
        res = cell.place(*L.center_of(Plate.RED), L.support_z(Plate.RED)).run()
        assert res.status is OpStatus.FAILED and res.reason == NOT_HOLDING


def test_pick_reports_cube_not_attached_when_suction_fails() -> None:
    weak = replace(DEFAULT_MOTION, capture_gap=-0.01)  # the vacuum never grips
    with MujocoCell(SCENE, motion=weak) as cell:
        p = _pos(cell, "green-1")
        res = cell.pick(p[0], p[1]).run()
        assert res.status is OpStatus.FAILED and res.reason == NOT_ATTACHED
        assert np.linalg.norm(_pos(cell, "green-1") - p) < 0.001


def test_forced_drop_mid_transport() -> None:
    with MujocoCell(SCENE) as cell:
        p = _pos(cell, "blue-1")
        assert cell.pick(p[0], p[1]).run().status is OpStatus.SUCCEEDED
        op = cell.place(*L.center_of(Plate.RED), L.support_z(Plate.RED))
        op.advance(0.5)
        cell.set_vacuum(False)
        assert not cell.holding()
        op.cancel()
        assert op.result.status is OpStatus.FAILED
        cell.idle(2.0)
        moves = cell.ground_truth_moves()
        assert len(moves) == 1 and moves[0]["cube"] == "blue-1" and moves[0]["from"] == "center"
        final = cell.ground_truth_final()
        assert sum(len(v) for v in final.values()) == 3
        assert "held" not in final


def test_place_too_low_stops_on_contact_and_releases_there() -> None:
    from langrobot.cell.operations import BLOCKED

    scene = scene_from_dict(
        {"seed": 0, "cubes": {"center": ["red", "blue"], "blue plane": ["green"]}}
    )
    with MujocoCell(scene) as cell:
        x, y = L.center_of(Plate.BLUE)
        for cid, error in (("red-1", 0.02), ("blue-1", 0.05)):
            level = len(cell.cube_locations()[Plate.BLUE])
            p = _pos(cell, cid)
            assert cell.pick(p[0], p[1]).run().status is OpStatus.SUCCEEDED
            res = cell.place(x, y, L.support_z(Plate.BLUE) + level * L.cube_size - error).run()
            assert res.status is OpStatus.SUCCEEDED and res.reason.startswith(BLOCKED)
            cell.idle(0.5)
            end = _pos(cell, cid)
            assert abs(end[2] - L.cube_center_z(Plate.BLUE, level)) < 0.002
            assert np.linalg.norm(end[:2] - np.array([x, y])) < 0.015
        assert cell.ground_truth_final()["blue plane"] == ["green", "red", "blue"]
