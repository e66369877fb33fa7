"""Arm geometry, forward kinematics and closed-form inverse kinematics (no MuJoCo).

The arm has the proportions of an ABB IRB 4600-40/2.55 and a spherical wrist.
Joint frames in the zero pose: axis 1 vertical (+z) at the origin; axes 2, 3
and 5 along +y; axes 4 and 6 along the forearm (+x). In the zero pose the
upper arm points straight up and the forearm straight forward (+x); positive
q2 leans the upper arm forward, positive q3 tilts the forearm down.

The tool (suction cup) always points straight down in this project, so the
IK is closed form: the wrist centre sits a fixed distance above the cup face,
axes 1-3 place the wrist centre (elbow up), axis 4 stays at 0, axis 5 makes the
flange vertical and axis 6 sets the tool's yaw about the vertical.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from langrobot.errors import CellError

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class ArmGeometry:
    """Link lengths (m), joint limits and motion limits of the IRB 4600-like arm."""

    d1: float = 0.495
    """Height of axis 2 above the base (axis 1 frame)."""
    a1: float = 0.175
    """Horizontal offset of axis 2 from axis 1."""
    a2: float = 1.095
    """Upper arm: axis 2 to axis 3."""
    a3: float = 0.175
    """Offset of the forearm axis above axis 3."""
    d4: float = 1.270
    """Forearm: axis 3 to the wrist centre, along the forearm."""
    d6: float = 0.135
    """Wrist centre to the flange."""
    tool_length: float = 0.150
    """Flange to the suction cup face (the tool point)."""
    q_min: tuple[float, ...] = tuple(
        v * _DEG for v in (-180.0, -90.0, -180.0, -400.0, -125.0, -400.0)
    )
    """Lower joint limits (rad)."""
    q_max: tuple[float, ...] = tuple(v * _DEG for v in (180.0, 150.0, 75.0, 400.0, 120.0, 400.0))
    """Upper joint limits (rad)."""
    v_max: tuple[float, ...] = tuple(v * _DEG for v in (175.0, 175.0, 175.0, 250.0, 250.0, 360.0))
    """Joint speed limits (rad/s): the IRB 4600's data sheet."""
    a_max: tuple[float, ...] = (5.0, 5.0, 5.0, 10.0, 10.0, 15.0)
    """Joint acceleration limits (rad/s^2), chosen (see docs/cell.md)."""
    j_max: tuple[float, ...] = (50.0, 50.0, 50.0, 100.0, 100.0, 150.0)
    """Joint jerk limits (rad/s^3), chosen."""

    @property
    def wrist_to_tool(self) -> float:
        """Distance from the wrist centre to the tool point (cup face)."""
        return self.d6 + self.tool_length

    @property
    def forearm_length(self) -> float:
        """Effective link from axis 3 to the wrist centre."""
        return math.hypot(self.d4, self.a3)

    @property
    def forearm_angle(self) -> float:
        """Angle of the effective forearm link above the forearm axis."""
        return math.atan2(self.a3, self.d4)


DEFAULT_ARM = ArmGeometry()
"""The default cell's arm."""


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def forward(q: np.ndarray, arm: ArmGeometry = DEFAULT_ARM) -> tuple[np.ndarray, np.ndarray]:
    """Tool point position (3,) and tool rotation (3x3) for joint vector ``q``.

    The tool frame's +z is the tool axis, pointing out of the cup (straight
    down when the tool is vertical), matching the MuJoCo tool site.
    """
    q1, q2, q3, q4, q5, q6 = (float(v) for v in q)
    r1 = _rot_z(q1)
    p2 = r1 @ np.array([arm.a1, 0.0, arm.d1])
    r2 = r1 @ _rot_y(q2)
    p3 = p2 + r2 @ np.array([0.0, 0.0, arm.a2])
    r3 = r2 @ _rot_y(q3)
    pw = p3 + r3 @ np.array([arm.d4, 0.0, arm.a3])
    r6 = r3 @ _rot_x(q4) @ _rot_y(q5) @ _rot_x(q6)
    tool_rot = r6 @ TOOL_IN_FLANGE  # tool z = flange x
    tool_pos = pw + r6 @ np.array([arm.wrist_to_tool, 0.0, 0.0])
    return tool_pos, tool_rot


TOOL_IN_FLANGE: np.ndarray = _rot_y(math.pi / 2) @ _rot_z(math.pi)
"""Rotation of the tool frame in the flange frame: tool +z along the flange's +x."""


def tool_yaw(tool_rot: np.ndarray) -> float:
    """Yaw about the world vertical of a downward tool: the angle of its +x axis."""
    return math.atan2(tool_rot[1, 0], tool_rot[0, 0])


def solve_ik(
    x: float, y: float, z: float, yaw: float = 0.0, arm: ArmGeometry = DEFAULT_ARM
) -> np.ndarray:
    """Joint vector placing the tool point at (x, y, z), tool pointing down, at ``yaw``.

    Elbow-up, wrist not flipped (q4 = 0). Raises :class:`CellError` when the
    point is out of reach or a joint limit would be exceeded.
    """
    return np.array(ToolColumn(x, y, yaw, arm).joints(z))


class ToolColumn:
    """The inverse kinematics of every tool point above (x, y) at one yaw, tool down.

    What depends on (x, y) and the yaw alone is computed once, so a vertical move asks
    for each height at a fraction of :func:`solve_ik`'s cost; each height's joints are
    computed by the same operations in the same order, so they are equal to the bit.
    """

    def __init__(self, x: float, y: float, yaw: float = 0.0, arm: ArmGeometry = DEFAULT_ARM):
        self.x, self.y, self.arm = x, y, arm
        self._wrist_to_tool = arm.wrist_to_tool
        self._a, self._b = arm.a2, arm.forearm_length
        self._forearm_angle = arm.forearm_angle
        self._q1 = math.atan2(y, x)
        self._dr = math.hypot(x, y) - arm.a1
        # tool yaw = q1 - q6 for a downward tool with q4 = 0; no wrapping, so q6 stays continuous
        self._q6 = self._q1 - _wrap(yaw)
        # the limits as _check_limits compares with them, and whether the joints that do
        # not change with the height (1, 4, 6) are inside theirs
        self._lo = [lo - 1e-9 for lo in arm.q_min]
        self._hi = [hi + 1e-9 for hi in arm.q_max]
        fixed = ((0, self._q1), (3, 0.0), (5, self._q6))
        self._fixed_inside = all(self._lo[i] <= v <= self._hi[i] for i, v in fixed)

    def joints(self, z: float) -> list[float]:
        """The joints (rad) for the tool point at height ``z``; :class:`CellError` when it
        is out of reach or a joint limit would be exceeded."""
        arm, a, b, dr = self.arm, self._a, self._b, self._dr
        zw = z + self._wrist_to_tool
        dz = zw - arm.d1
        dist2 = dr * dr + dz * dz
        c = (dist2 - a * a - b * b) / (2 * a * b)
        if c > 1.0 or c < -1.0:
            raise CellError(
                f"point ({self.x:.3f}, {self.y:.3f}, {z:.3f}) is out of the arm's reach "
                f"(wrist centre {math.sqrt(dist2):.3f} m from axis 2, reach {a - b:.3f}..{a + b:.3f} m)"
            )
        delta = -math.acos(c)  # elbow up: forearm bends down relative to the upper arm
        alpha1 = math.atan2(dz, dr) - math.atan2(b * math.sin(delta), a + b * math.cos(delta))
        alpha2 = alpha1 + delta
        q2 = math.pi / 2 - alpha1
        theta = -alpha2 + self._forearm_angle
        q3 = theta - q2
        q5 = math.pi / 2 - theta
        values = [self._q1, q2, q3, 0.0, q5, self._q6]
        lo, hi = self._lo, self._hi
        inside = self._fixed_inside and lo[1] <= q2 <= hi[1] and lo[2] <= q3 <= hi[2]
        if not (inside and lo[4] <= q5 <= hi[4]):
            _check_limits(values, arm)  # raises, naming the first joint outside its limits
        return values


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def check_limits(q: np.ndarray, arm: ArmGeometry = DEFAULT_ARM) -> None:
    """Raise :class:`CellError` naming the first joint outside its limits."""
    _check_limits(np.asarray(q, dtype=float).tolist(), arm)


def _check_limits(q: list[float], arm: ArmGeometry) -> None:
    for i, (v, lo, hi) in enumerate(zip(q, arm.q_min, arm.q_max, strict=True)):
        if not lo - 1e-9 <= v <= hi + 1e-9:
            raise CellError(
                f"joint {i + 1} would be at {v / _DEG:.1f} deg, outside its limits "
                f"{lo / _DEG:.0f}..{hi / _DEG:.0f} deg"
            )


def home_q(arm: ArmGeometry = DEFAULT_ARM) -> np.ndarray:
    """The home pose: arm turned to -y, upper arm up, forearm level, tool down.

    The whole arm is then outside the overhead camera's view of the grid.
    """
    q1 = -math.pi / 2
    return np.array([q1, 0.0, 0.0, 0.0, math.pi / 2, q1])
