"""Ground truth by physical support, on the real MuJoCo cell: knocked, tilted, held cubes."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from langrobot.cell.interface import LOOSE, CellTruth, GroundTruth, TruthMove
from langrobot.cell.scripted import move_cube
from langrobot.cell.sim import MujocoCell
from langrobot.cell.support import support_truth, tilt_deg
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Plate
from langrobot.world.scene import scene_from_dict

STACK_SCENE = scene_from_dict(
    {"seed": 0, "cubes": {"red plane": ["red", "green", "blue"], "center": ["green"]}}
)


def _teleport(cell: MujocoCell, cid: str, xyz: tuple[float, float, float], tilt: float = 0.0):
    """Put a cube at a pose (tilted about x by ``tilt`` degrees) and let physics settle it."""
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, np.array([1.0, 0.0, 0.0]), math.radians(tilt))
    adr = cell._cube_qadr[cid]
    cell.data.qpos[adr : adr + 7] = (*xyz, *quat)
    dof = cell.model.jnt_dofadr[cell.model.joint(f"cube:{cid}").id]
    cell.data.qvel[dof : dof + 6] = 0.0
    cell.idle(1.5)


def test_mujoco_cell_implements_the_ground_truth_contract() -> None:
    with MujocoCell(STACK_SCENE) as cell:
        assert isinstance(cell, GroundTruth)
        truth = cell.truth()
        assert isinstance(truth, CellTruth)
        assert truth.stacks["red plane"] == ("red-1", "green-1", "blue-1")
        by_id = {c.id: c for c in truth.cubes}
        assert by_id["blue-1"].on == "green-1" and by_id["blue-1"].level == 2
        assert by_id["red-1"].on is None and by_id["red-1"].location == "red plane"
        assert truth.held is None and truth.loose == ()
        assert cell.truth_moves() == []


def test_a_cube_knocked_beside_its_stack_is_loose_not_stacked() -> None:
    with MujocoCell(STACK_SCENE) as cell:
        cx, cy = L.center_of(Plate.RED)
        # the top cube ends up next to the stack, still on the plate
        _teleport(cell, "blue-1", (cx, cy - 0.08, L.table_top_z + L.plate_thickness + 0.027))
        truth = cell.truth()
        assert truth.stacks["red plane"] == ("red-1", "green-1")
        (loose,) = truth.loose
        assert loose.id == "blue-1" and loose.where == "red plane"
        assert "beside its stack" in loose.reason
        final = cell.ground_truth_final()
        assert final["red plane"] == ["red", "green"] and final[LOOSE] == ["blue"]


def test_a_pushed_cube_falls_and_is_reported_where_it_lies() -> None:
    with MujocoCell(STACK_SCENE) as cell:
        body = cell._cube_body["blue-1"]
        cell.data.xfrc_applied[body, :3] = (0.0, 2.0, 0.0)  # shove the top cube off (+y)
        cell.idle(0.2)
        cell.data.xfrc_applied[body, :3] = 0.0
        cell.idle(2.0)
        truth = cell.truth()
        assert truth.stacks["red plane"] == ("red-1", "green-1")
        (loose,) = truth.loose
        assert loose.id == "blue-1" and loose.reason == "on the floor"
        assert loose.where == "off_table" and loose.position[2] < L.table_top_z


def test_a_tilted_cube_across_the_plate_edge_is_loose() -> None:
    with MujocoCell(STACK_SCENE) as cell:
        cx, cy = L.center_of(Plate.RED)
        _teleport(cell, "green-2", (cx + 0.1, cy - L.plate_size / 2 - 0.012, 0.44))
        truth = cell.truth()
        (loose,) = truth.loose
        assert loose.id == "green-2" and loose.reason.startswith("tilted")
        assert {c.id: c for c in truth.cubes}["green-2"].tilt_deg > 10
        assert truth.stacks["center"] == ()
        assert "green" not in cell.ground_truth_final()["center"]


def test_a_held_cube_is_held_and_a_move_ends_where_it_rests() -> None:
    with MujocoCell(STACK_SCENE) as cell:
        p, _ = cell.cube_poses()["green-2"]
        assert cell.pick(float(p[0]), float(p[1])).run().status.name == "SUCCEEDED"
        truth = cell.truth()
        assert truth.held == "green-2" and truth.location_of("green-2") == "held"
        assert truth.final()["held"] == ["green"] and truth.stacks["center"] == ()
        cell.set_vacuum(False)  # dropped at travel height, over the centre zone
        cell.idle(2.0)
        moves = cell.truth_moves()
        dest = cell.truth().location_of("green-2")
        assert all(isinstance(m, TruthMove) for m in moves)
        assert [m.source for m in moves] == ["center"] * len(moves)
        assert all(m.dest == dest for m in moves)
        # a stack built by the arm is a stack by support
        move_cube(cell, "blue-1", Plate.GREEN)
        assert cell.truth().stacks["green plane"] == ("blue-1",)


def test_support_rules_on_given_poses() -> None:
    flat = np.array([1.0, 0.0, 0.0, 0.0])
    z0 = L.table_top_z + L.plate_thickness + L.cube_size / 2
    cx, cy = L.center_of(Plate.BLUE)
    s = L.cube_size
    poses = {
        "red-1": (np.array([cx, cy, z0]), flat),
        "green-1": (np.array([cx + 0.02, cy, z0 + s]), flat),  # offset but over red-1's top
        "blue-1": (np.array([cx + 0.2, cy, z0 + s]), flat),  # hanging in the air
        "red-2": (np.array([cx, cy + 0.04, z0 + 2 * s]), flat),  # its centre is past green-1's top
    }
    colors = {c: c.split("-")[0] for c in poses}
    truth = support_truth(poses, colors, None, L)
    assert truth.stacks["blue plane"] == ("red-1", "green-1")
    reasons = {c.id: c.reason for c in truth.loose}
    assert set(reasons) == {"blue-1", "red-2"}
    assert "leaning or bridged" in reasons["blue-1"]
    half_turn = np.array([math.cos(0.3), math.sin(0.3), 0.0, 0.0])
    assert abs(tilt_deg(half_turn) - math.degrees(0.6)) < 1e-6
    assert tilt_deg(np.array([math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0])) < 1e-6
