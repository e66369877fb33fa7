"""Sleeping islands (SimParams.sleep): resting cubes are frozen, the arm never is, and a
pick, a stack and a release end as they do with every cube awake."""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np

from langrobot.cell.interface import OpStatus
from langrobot.cell.mjcf import DEFAULT_PARAMS
from langrobot.cell.sim import MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Plate
from langrobot.world.scene import scene_from_dict

SCENE = scene_from_dict(
    {"seed": 3, "cubes": {"center": ["red", "blue"], "left": ["green"], "right": ["red"]}}
)


def _asleep(cell: MujocoCell, cid: str) -> bool:
    tree = cell.model.body_treeid[cell.model.body(f"cube:{cid}").id]
    return not cell.data.tree_awake[tree]


def _stack_two(cell: MujocoCell) -> None:
    """Green onto the green plate, then red-2 onto it; home."""
    for cid, level in (("green-1", 0), ("red-2", 1)):
        p = cell.cube_poses()[cid][0]
        assert cell.pick(p[0], p[1]).run().status is OpStatus.SUCCEEDED
        x, y = L.center_of(Plate.GREEN)
        op = cell.place(x, y, L.support_z(Plate.GREEN) + level * L.cube_size)
        assert op.run().status is OpStatus.SUCCEEDED
    assert cell.go_home().run().status is OpStatus.SUCCEEDED
    cell.idle(1.0)


def test_resting_cubes_sleep_and_the_arm_never_does() -> None:
    with MujocoCell(SCENE) as cell:
        m = cell.model
        assert m.opt.enableflags & mujoco.mjtEnableBit.mjENBL_SLEEP
        arm_tree = m.body_treeid[m.body("link1").id]
        assert m.tree_sleep_policy[arm_tree] == mujoco.mjtSleepPolicy.mjSLEEP_NEVER
        cell.idle(0.2)
        assert all(_asleep(cell, cid) for cid in cell.cube_poses())
        p = cell.cube_poses()["green-1"][0]
        op = cell.pick(p[0], p[1])
        assert op.run().status is OpStatus.SUCCEEDED
        assert not _asleep(cell, "green-1")  # welded to the awake cup
        assert cell.data.tree_awake[arm_tree]


def test_sleep_changes_no_outcome_of_picks_and_places() -> None:
    """The same operations with and without sleeping: every cube on the same support at
    the same level, and within half a millimetre."""
    ends = []
    for sleep in (True, False):
        with MujocoCell(SCENE, params=replace(DEFAULT_PARAMS, sleep=sleep)) as cell:
            assert bool(cell.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_SLEEP) is sleep
            _stack_two(cell)
            ends.append((cell.truth(), cell.cube_poses(), cell.time()))
    (truth_on, poses_on, t_on), (truth_off, poses_off, t_off) = ends

    def placements(truth):  # noqa: ANN001, ANN202
        return [(c.id, c.location, c.level, c.on) for c in truth.cubes]

    assert placements(truth_on) == placements(truth_off)
    for on, off in zip(truth_on.cubes, truth_off.cubes, strict=True):
        assert abs(on.tilt_deg - off.tilt_deg) < 0.1
    assert t_on == t_off
    for cid, (pos, _quat) in poses_off.items():
        assert np.linalg.norm(poses_on[cid][0] - pos) < 0.0005
