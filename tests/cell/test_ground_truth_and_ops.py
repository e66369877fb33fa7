"""Ground truth (final, moves, loose, held) and the Operation protocol."""

from __future__ import annotations

import numpy as np

from langrobot.cell.interface import OpStatus
from langrobot.cell.kinematics import home_q
from langrobot.cell.operations import CANCELLED
from langrobot.cell.scripted import move_cube
from langrobot.cell.sim import HELD, LOOSE, MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import ALL_LOCATIONS, Plate, Zone
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict


def test_final_lists_every_location_and_default_scene() -> None:
    with MujocoCell(DEFAULT_SCENE) as cell:
        final = cell.ground_truth_final()
        assert list(final) == [loc.value for loc in ALL_LOCATIONS]
        assert sorted(final["center"]) == ["blue", "green", "red", "red"]
        assert sorted(final["right"]) == ["blue", "green"]
        assert cell.ground_truth_moves() == []
        levels = cell.cube_levels()
        assert levels["red-1"][0] == "center"
        import json

        cubes = json.loads(json.dumps(cell.ground_truth_cubes()))
        assert [c["id"] for c in cubes] == [
            "red-1",
            "red-2",
            "green-1",
            "blue-1",
            "green-2",
            "blue-2",
        ]
        assert all(c["level"] == 0 and abs(c["pos"][2] - 0.425) < 1e-3 for c in cubes)


def test_moves_record_from_and_to_and_skip_put_backs() -> None:
    with MujocoCell(DEFAULT_SCENE) as cell:
        move_cube(cell, "green-1", Plate.RED)
        move_cube(cell, "blue-1", Plate.RED)  # stacks on green
        # picked and put back into the same zone: not a move
        p, _ = cell.cube_poses()["red-1"]
        move_cube(cell, "red-1", Zone.CENTER, (float(p[0]) + 0.0, float(p[1])))
        assert cell.ground_truth_moves() == [
            {"cube": "green-1", "color": "green", "from": "center", "to": "red plane"},
            {"cube": "blue-1", "color": "blue", "from": "center", "to": "red plane"},
        ]
        assert cell.ground_truth_final()["red plane"] == ["green", "blue"]
        assert cell.cube_locations()[Plate.RED] == ["green-1", "blue-1"]
        assert cell.cube_levels()["blue-1"] == ("red plane", 1)


def test_held_and_off_table_keys() -> None:
    scene = scene_from_dict({"seed": 0, "cubes": {"bottom": ["red"], "left": ["blue"]}})
    with MujocoCell(scene) as cell:
        p, _ = cell.cube_poses()["red-1"]
        assert cell.pick(p[0], p[1]).run().status is OpStatus.SUCCEEDED
        final = cell.ground_truth_final()
        assert final[HELD] == ["red"] and final["bottom"] == []
        # carry it off the grid (still over the table) and let go
        assert cell.move_tool(0.72, 0.0, 0.50).run().status is OpStatus.SUCCEEDED
        cell.set_vacuum(False)
        cell.idle(1.0)
        final = cell.ground_truth_final()
        assert final[LOOSE] == ["red"] and HELD not in final
        assert cell.ground_truth_moves() == [
            {"cube": "red-1", "color": "red", "from": "bottom", "to": LOOSE}
        ]
        (loose,) = cell.truth().loose
        assert loose.id == "red-1" and loose.where == "off_table"
        assert sum(len(v) for v in final.values()) == 2


def test_advance_budget_early_finish_and_repeat() -> None:
    with MujocoCell(DEFAULT_SCENE) as cell:
        x, y = L.center_of(Zone.TOP)
        op = cell.move_tool(x, y, 0.6)
        assert op.result.status is OpStatus.RUNNING
        t0 = cell.time()
        res = op.advance(0.1)
        assert res.status is OpStatus.RUNNING
        assert 0.1 <= cell.time() - t0 < 0.1 + cell.control_dt + 1e-9
        res = op.advance(100.0)
        assert res.status is OpStatus.SUCCEEDED
        t_end = cell.time()
        assert t_end - t0 < 10.0  # returned early
        assert op.advance(1.0) == res and cell.time() == t_end  # no stepping after the end


def test_cancel_stops_the_arm_and_keeps_the_vacuum() -> None:
    with MujocoCell(DEFAULT_SCENE) as cell:
        p, _ = cell.cube_poses()["blue-2"]
        assert cell.pick(p[0], p[1]).run().status is OpStatus.SUCCEEDED
        op = cell.place(*L.center_of(Plate.BLUE), L.support_z(Plate.BLUE))
        op.advance(0.4)
        op.cancel()
        assert op.result.status is OpStatus.FAILED and op.result.reason == CANCELLED
        q = cell.commanded_q()
        cell.idle(1.0)
        np.testing.assert_allclose(cell.joint_positions(), q, atol=1e-6)
        assert cell.vacuum() and cell.holding()
        assert op.advance(1.0).reason == CANCELLED
        # a new operation works from where the arm stopped
        res = cell.place(*L.center_of(Plate.BLUE), L.support_z(Plate.BLUE)).run()
        assert res.status is OpStatus.SUCCEEDED
        assert cell.ground_truth_final()["blue plane"] == ["blue"]


def test_starting_another_operation_cancels_the_unfinished_one() -> None:
    with MujocoCell(DEFAULT_SCENE) as cell:
        a = cell.move_tool(*L.center_of(Zone.TOP), 0.7)
        a.advance(0.2)
        b = cell.go_home()
        assert b.run().status is OpStatus.SUCCEEDED
        assert a.result.reason == CANCELLED
        np.testing.assert_allclose(cell.commanded_q(), home_q(), atol=1e-9)


def test_time_only_advances_when_stepped() -> None:
    with MujocoCell(DEFAULT_SCENE) as cell:
        assert cell.time() == 0.0
        cell.capture()
        cell.proximity()
        cell.holding()
        cell.ground_truth_final()
        assert cell.time() == 0.0
        cell.idle(0.5)
        assert abs(cell.time() - 0.5) < 1e-9


def test_viewer_without_display_is_a_clear_error(monkeypatch) -> None:
    import os

    import pytest

    from langrobot.errors import CellError

    if os.environ.get("DISPLAY"):
        pytest.skip("a display is available")
    with pytest.raises(CellError, match="needs a display"):
        MujocoCell(DEFAULT_SCENE, viewer=True)
