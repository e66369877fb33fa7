"""Closed-form IK against forward kinematics and MuJoCo; trajectory limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from langrobot.cell.kinematics import DEFAULT_ARM, check_limits, forward, home_q, solve_ik, tool_yaw
from langrobot.cell.sim import MujocoCell
from langrobot.cell.trajectory import (
    JointMove,
    LineMove,
    LineMoves,
    joint_move_lower_bound,
    trapezoid_min_time,
)
from langrobot.errors import CellError
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import ALL_LOCATIONS


def _grid_points() -> list[tuple[float, float]]:
    pts = []
    for loc in ALL_LOCATIONS:
        xmin, xmax, ymin, ymax = L.bounds_of(loc)
        pts += [(x, y) for x in (xmin, xmax) for y in (ymin, ymax)]
        pts.append(L.center_of(loc))
    return pts


@pytest.mark.parametrize("z", [0.44, 0.6, 0.86, 1.2])
def test_ik_round_trip_over_the_whole_grid(z: float) -> None:
    for x, y in _grid_points():
        for yaw in (0.0, 0.7, -2.0):
            q = solve_ik(x, y, z, yaw)
            p, r = forward(q)
            np.testing.assert_allclose(p, [x, y, z], atol=1e-9)
            np.testing.assert_allclose(r[:, 2], [0, 0, -1], atol=1e-9)
            assert abs(math.remainder(tool_yaw(r) - yaw, 2 * math.pi)) < 1e-9


def test_forward_kinematics_matches_mujoco(cell: MujocoCell) -> None:
    rng = np.random.default_rng(0)
    d = cell.data
    for _ in range(20):
        q = rng.uniform(np.array(DEFAULT_ARM.q_min) / 2, np.array(DEFAULT_ARM.q_max) / 2)
        d.qpos[cell._arm_qadr] = q
        import mujoco

        mujoco.mj_kinematics(cell.model, d)
        p, r = forward(q)
        sp, sr = cell.tool_site_pose()
        np.testing.assert_allclose(sp, p, atol=1e-9)
        np.testing.assert_allclose(sr, r, atol=1e-9)
    cell.reset()


def test_unreachable_and_limits_raise_cell_error() -> None:
    with pytest.raises(CellError, match="out of the arm's reach"):
        solve_ik(4.0, 0.0, 0.5)
    with pytest.raises(CellError, match="out of the arm's reach"):
        solve_ik(1.0, 0.0, 3.5)
    with pytest.raises(CellError, match="joint 2"):
        check_limits(np.array([0.0, 3.0, 0.0, 0.0, 0.0, 0.0]))


def test_home_is_outside_the_grid_and_above_travel(cell: MujocoCell) -> None:
    p, r = forward(home_q())
    assert L.location_at(float(p[0]), float(p[1])) is None
    assert p[2] > cell.travel_z
    np.testing.assert_allclose(r[:, 2], [0, 0, -1], atol=1e-9)


def test_joint_move_respects_limits_and_is_near_time_optimal() -> None:
    arm = DEFAULT_ARM
    q0 = solve_ik(0.85, 0.6, 0.86)
    q1 = solve_ik(2.05, -0.6, 0.86)
    move = JointMove(q0, q1)
    dt = 0.001
    ts = np.arange(0, move.duration + dt, dt)
    qs = np.array([move.at(t) for t in ts])
    v = np.diff(qs, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    assert np.all(np.abs(v) <= np.array(arm.v_max) * 1.001)
    assert np.all(np.abs(a) <= np.array(arm.a_max) * 1.01)
    np.testing.assert_allclose(qs[0], q0)
    np.testing.assert_allclose(qs[-1], q1)
    lb = joint_move_lower_bound(q0, q1)
    assert lb <= move.duration < 1.3 * lb


def test_trapezoid_min_time() -> None:
    assert trapezoid_min_time(1.0, 1.0, 1.0) == pytest.approx(2.0)  # triangle
    assert trapezoid_min_time(3.0, 1.0, 1.0) == pytest.approx(4.0)  # cruise
    assert trapezoid_min_time(-3.0, 1.0, 1.0) == pytest.approx(4.0)


def test_travel_between_grid_points_keeps_height() -> None:
    """Joint-space travel between travel-height poses never dips towards the stacks."""
    travel = 0.86
    worst = 0.0
    pts = _grid_points()
    for i, (x0, y0) in enumerate(pts):
        for x1, y1 in pts[i + 1 :: 5]:
            m = JointMove(solve_ik(x0, y0, travel), solve_ik(x1, y1, travel))
            for t in np.linspace(0, m.duration, 25):
                worst = max(worst, travel - float(forward(m.at(t))[0][2]))
    assert worst < 0.03


def test_line_move_is_vertical() -> None:
    m = LineMove(1.2, 0.3, 0.86, 0.47, 0.0, 1.0, 5.0, 60.0)
    for t in np.linspace(0, m.duration, 30):
        p, _ = forward(m.at(t))
        assert abs(p[0] - 1.2) < 1e-9 and abs(p[1] - 0.3) < 1e-9


def test_vertical_moves_respect_joint_limits_everywhere() -> None:
    from langrobot.cell.trajectory import DEFAULT_CARTESIAN as C

    arm = DEFAULT_ARM
    for x, y in _grid_points():
        for z0, z1 in ((0.86, 0.44), (0.44, 0.86)):
            m = LineMove(x, y, z0, z1, 0.0, C.v_max, C.a_max, C.j_max)
            dt = 0.002
            qs = np.array([m.at(t) for t in np.arange(0, m.duration + dt, dt)])
            v = np.abs(np.diff(qs, axis=0)) / dt
            a = np.abs(np.diff(qs, 2, axis=0)) / dt**2
            assert np.all(v <= np.array(arm.v_max) * 1.01)
            assert np.all(a <= np.array(arm.a_max) * 1.03)


def test_a_vertical_move_gives_the_full_ik_of_each_height_to_the_bit() -> None:
    from langrobot.cell.trajectory import DEFAULT_CARTESIAN as C

    for x, y in _grid_points()[::3]:
        m = LineMove(x, y, 0.86, 0.44, 0.3, C.v_max, C.a_max, C.j_max)
        for t in np.linspace(0, m.duration, 17):
            assert m.at(t).tobytes() == solve_ik(x, y, m.z_at(t), 0.3).tobytes()


def test_a_vertical_move_planned_once_is_a_new_ones_equal_to_the_bit() -> None:
    from langrobot.cell.trajectory import DEFAULT_CARTESIAN as C

    line_move = LineMoves().get
    for x, y in _grid_points()[::4]:
        args = (x, y, 0.86, 0.47, 0.3, C.v_guarded, C.a_guarded, 1e3)
        again = line_move(*args)
        assert line_move(*args) is again
        new = LineMove(*args)
        assert again.duration == new.duration
        for t in np.arange(0.0, new.duration + 0.008, 0.008):
            assert again.at(t).tobytes() == new.at(t).tobytes()
    # the arguments are told apart by their bits, and an unreachable move raises each time
    assert line_move(1.2, 0.0, 0.86, 0.47, 0.0, 1.0, 5.0, 60.0) is not line_move(
        1.2, -0.0, 0.86, 0.47, 0.0, 1.0, 5.0, 60.0
    )
    for _ in range(2):
        with pytest.raises(CellError):
            line_move(9.0, 0.0, 0.86, 0.47, 0.0, 1.0, 5.0, 60.0)


def test_one_tool_column_serves_every_height() -> None:
    from langrobot.cell.kinematics import ToolColumn

    x, y = L.center_of(ALL_LOCATIONS[0])
    column = ToolColumn(x, y, -0.2)
    for z in (0.86, 0.5, 0.44, 0.7):
        assert column.joints(z) == ToolColumn(x, y, -0.2).joints(z)
        assert np.array(column.joints(z)).tobytes() == solve_ik(x, y, z, -0.2).tobytes()
    with pytest.raises(CellError, match=r"point \(.*, 9\.000\) is out of the arm's reach"):
        column.joints(9.0)
