"""Time-optimal trajectories under speed, acceleration and jerk limits (ruckig).

Two kinds of segments:

* :class:`JointMove`: free-space point-to-point motion in joint space, rest to
  rest, all joints synchronised (ruckig's time-optimal profile for the slowest
  joint; the others are stretched to finish together).
* :class:`LineMove`: a straight vertical Cartesian move of the tool (approach,
  retreat, guarded descent), a 1-D time-optimal profile of the tool height
  mapped through the closed-form IK at every control tick.

Also the lower bound used by the benchmark: per segment, the slowest joint's
minimum time with a trapezoidal velocity profile (infinite jerk).
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from langrobot.cell.kinematics import DEFAULT_ARM, ArmGeometry, ToolColumn
from langrobot.errors import CellError


@dataclass(frozen=True)
class CartesianLimits:
    """Limits of straight-line tool moves (vertical approach, retreat, descent)."""

    v_max: float = 1.0
    """Fast vertical approach/retreat speed (m/s)."""
    a_max: float = 5.0
    """Vertical acceleration (m/s^2)."""
    j_max: float = 60.0
    """Vertical jerk (m/s^3)."""
    v_guarded: float = 0.10
    """Speed of the guarded (sensor-watched) final descent and the first lift (m/s)."""
    a_guarded: float = 1.0
    """Acceleration of the guarded moves (m/s^2)."""


DEFAULT_CARTESIAN = CartesianLimits()
"""The default straight-line move limits."""


def _solve(inp: InputParameter, dofs: int) -> Trajectory:
    traj = Trajectory(dofs)
    result = Ruckig(dofs).calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise CellError(f"trajectory generation failed ({result.name})")
    return traj


class JointMove:
    """Rest-to-rest, time-optimal, synchronised joint-space move."""

    def __init__(self, q0: Sequence[float], q1: Sequence[float], arm: ArmGeometry = DEFAULT_ARM):
        self.q0 = np.asarray(q0, dtype=float).copy()
        self.q1 = np.asarray(q1, dtype=float).copy()
        n = len(self.q0)
        if np.allclose(self.q0, self.q1, atol=1e-9):
            self._traj = None
            self.duration = 0.0
            return
        inp = InputParameter(n)
        inp.current_position = self.q0.tolist()
        inp.current_velocity = [0.0] * n
        inp.current_acceleration = [0.0] * n
        inp.target_position = self.q1.tolist()
        inp.target_velocity = [0.0] * n
        inp.target_acceleration = [0.0] * n
        inp.max_velocity = list(arm.v_max)
        inp.max_acceleration = list(arm.a_max)
        inp.max_jerk = list(arm.j_max)
        inp.synchronization = Synchronization.Time
        self._traj = _solve(inp, n)
        self.duration = float(self._traj.duration)

    def at(self, t: float) -> np.ndarray:
        """Joint positions at time ``t`` (clamped to the segment)."""
        if self._traj is None or t >= self.duration:
            return self.q1.copy()
        if t <= 0.0:
            return self.q0.copy()
        pos, _vel, _acc = self._traj.at_time(t)
        return np.asarray(pos)


class LineMove:
    """Vertical straight-line tool move from ``z0`` to ``z1`` above (x, y), rest to rest."""

    def __init__(
        self,
        x: float,
        y: float,
        z0: float,
        z1: float,
        yaw: float,
        v_max: float,
        a_max: float,
        j_max: float,
        arm: ArmGeometry = DEFAULT_ARM,
    ):
        self.x, self.y, self.z0, self.z1, self.yaw = x, y, z0, z1, yaw
        self.arm = arm
        self._column = ToolColumn(x, y, yaw, arm)
        self._column.joints(z0)  # both ends must be reachable
        self._column.joints(z1)
        self._traj: Trajectory | None = None
        self.duration = 0.0
        if abs(z1 - z0) < 1e-9:
            return
        # plan the height profile; slow it down if a joint would exceed its limits
        for _ in range(4):
            self._plan(v_max, a_max, j_max)
            rv, ra = self._joint_limit_ratios()
            if rv <= 1.0 and ra <= 1.0:
                return
            v_max /= max(rv, 1.0) * 1.02
            a_max /= max(ra, 1.0) * 1.02
            j_max /= max(ra, 1.0) * 1.02
        raise CellError(f"vertical move at ({x:.3f}, {y:.3f}) cannot respect the joint limits")

    def _plan(self, v_max: float, a_max: float, j_max: float) -> None:
        inp = InputParameter(1)
        inp.current_position = [self.z0]
        inp.target_position = [self.z1]
        inp.max_velocity = [v_max]
        inp.max_acceleration = [a_max]
        inp.max_jerk = [j_max]
        self._traj = _solve(inp, 1)
        self.duration = float(self._traj.duration)

    def _joint_limit_ratios(self, samples: int = 120) -> tuple[float, float]:
        """Largest joint speed and acceleration along the move, as fractions of the limits."""
        dt = self.duration / samples
        joints, z_at = self._column.joints, self.z_at
        qs = np.array([joints(z_at(i * dt)) for i in range(samples + 1)])
        v = np.abs(np.diff(qs, axis=0)) / dt
        a = np.abs(np.diff(qs, 2, axis=0)) / dt**2
        rv = float((v.max(axis=0) / np.array(self.arm.v_max)).max())
        ra = float((a.max(axis=0) / np.array(self.arm.a_max)).max())
        return rv, ra

    def z_at(self, t: float) -> float:
        """Tool height at time ``t``."""
        if self._traj is None or t >= self.duration:
            return self.z1
        if t <= 0.0:
            return self.z0
        pos, _vel, _acc = self._traj.at_time(t)
        return float(pos[0])

    def at(self, t: float) -> np.ndarray:
        """Joint positions at time ``t`` (IK of the tool point on the line)."""
        return np.array(self._column.joints(self.z_at(t)))


class LineMoves:
    """Vertical moves planned once for the same arguments, for one cell: the cell asks for
    the same vertical moves again and again (the same approach above the same place, in
    one run and the next), and a move is never changed once planned. At most ``limit``
    are kept; past it the store starts again."""

    def __init__(self, limit: int = 4096) -> None:
        self._moves: dict[tuple[bytes, ArmGeometry], LineMove] = {}
        self._limit = limit

    def get(
        self,
        x: float,
        y: float,
        z0: float,
        z1: float,
        yaw: float,
        v_max: float,
        a_max: float,
        j_max: float,
        arm: ArmGeometry = DEFAULT_ARM,
    ) -> LineMove:
        """``LineMove(...)``, planned once. The arguments are compared by their bits (0.0
        and -0.0 are different moves), so the move returned is equal to the bit to a new
        one; an unreachable move raises each time, as ``LineMove`` does."""
        key = (struct.pack("8d", x, y, z0, z1, yaw, v_max, a_max, j_max), arm)
        move = self._moves.get(key)
        if move is None:
            move = LineMove(x, y, z0, z1, yaw, v_max, a_max, j_max, arm)
            if len(self._moves) >= self._limit:
                self._moves.clear()
            self._moves[key] = move
        return move


def trapezoid_min_time(distance: float, v_max: float, a_max: float) -> float:
    """Minimum rest-to-rest time over ``distance`` with a trapezoidal velocity profile."""
    d = abs(distance)
    if d <= v_max * v_max / a_max:
        return 2.0 * math.sqrt(d / a_max)
    return d / v_max + v_max / a_max


def joint_move_lower_bound(
    q0: Sequence[float], q1: Sequence[float], arm: ArmGeometry = DEFAULT_ARM
) -> float:
    """Lower bound on a joint move's duration: the slowest joint's trapezoidal minimum time."""
    return max(
        trapezoid_min_time(b - a, v, acc)
        for a, b, v, acc in zip(q0, q1, arm.v_max, arm.a_max, strict=True)
    )
