"""Pick, place and go-home as sensor-driven state machines advanced tick by tick.

Each operation is a generator: every ``yield`` is one control tick of the cell.
Decisions use only the arm's own joint commands (proprioception), the
proximity sensor along the tool axis, the vacuum state and the known table
geometry (layout); cube poses from the simulator are never read here.

Pick(x, y): retreat to travel height if low, joint move above (x, y), read the
proximity sensor for the surface below, fast vertical approach to a few cm
above it, guarded slow descent until the reading drops to ``pick_threshold``,
suction on, short wait, slow then fast lift, and confirm the cube came along:
the reading must stay at or below ``hold_threshold``.

Place(x, y, release_z): require a held cube (sensor), travel above, descend so
that the cube's bottom face is at ``release_z`` plus ``release_clearance``
(using the cup-to-cube gap the sensor reads), suction off, wait, slow retreat,
confirm the cube stayed behind (the reading grows), fast retreat.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from langrobot.cell.interface import (  # noqa: F401  (the reasons are re-exported here)
    ALREADY_HOLDING,
    BLOCKED,
    CANCELLED,
    LOST,
    NOT_ATTACHED,
    NOT_HOLDING,
    NOTHING_SENSED,
    STILL_ATTACHED,
    Operation,
    OpResult,
    OpStatus,
)
from langrobot.cell.kinematics import home_q, solve_ik
from langrobot.cell.trajectory import (
    DEFAULT_CARTESIAN,
    CartesianLimits,
    JointMove,
    LineMove,
)
from langrobot.errors import CellError

if TYPE_CHECKING:
    from langrobot.cell.sim import MujocoCell

log = logging.getLogger(__name__)

Ticks = Generator[None, None, OpResult | None]


@dataclass
class OpStats:
    """Simulated seconds an operation spent per phase, and its joint moves."""

    travel: float = 0.0
    """Free-space joint moves at travel height."""
    vertical: float = 0.0
    """Fast vertical approach and retreat."""
    guarded: float = 0.0
    """Slow, sensor-watched descent and first lift."""
    dwell: float = 0.0
    """Waiting for the vacuum to grip or release."""
    joint_moves: list[tuple[np.ndarray, np.ndarray, float]] = field(default_factory=list)
    """(q0, q1, duration) of every free-space joint move."""

    @property
    def total(self) -> float:
        """Sum of all phases."""
        return self.travel + self.vertical + self.guarded + self.dwell


class CellOperation(Operation):
    """Base of the MuJoCo cell's operations: runs the ``_run`` generator tick by tick."""

    def __init__(self, cell: MujocoCell, cart: CartesianLimits = DEFAULT_CARTESIAN):
        self.cell = cell
        self.cart = cart
        self.stats = OpStats()
        self._gen: Ticks | None = None
        self._result = OpResult(OpStatus.RUNNING)
        self.yaw = 0.0
        """World yaw of the tool during the operation (cubes keep their yaw)."""

    @property
    def result(self) -> OpResult:
        """The latest result."""
        return self._result

    def advance(self, sim_seconds: float) -> OpResult:
        """Run control ticks until ``sim_seconds`` have passed or the operation ends.

        Time advances in whole ticks (``cell.control_dt``), at least one per call.
        """
        if self._result.done:
            return self._result
        self.cell._activate(self)
        if self._gen is None:
            self._gen = self._run()
        t_end = self.cell.time() + sim_seconds
        try:
            while True:
                next(self._gen)
                if self.cell.time() >= t_end - 1e-9:
                    break
        except StopIteration as stop:
            self._result = stop.value or OpResult(OpStatus.SUCCEEDED)
            self._gen = None
        except CellError as exc:
            log.warning("%s failed: %s", type(self).__name__, exc)
            self._result = OpResult(OpStatus.FAILED, str(exc))
            self._gen = None
        return self._result

    def run(self, max_sim_seconds: float = 60.0) -> OpResult:
        """Advance until the end (convenience for tests and scripts)."""
        return self.advance(max_sim_seconds)

    def cancel(self) -> None:
        """Stop where the arm is (it holds its last command); the vacuum is left as is."""
        if self._result.done:
            return
        if self._gen is not None:
            self._gen.close()
            self._gen = None
        self._result = OpResult(OpStatus.FAILED, CANCELLED)

    def _run(self) -> Ticks:  # pragma: no cover - overridden
        raise NotImplementedError
        yield

    # ------------------------------------------------------------ primitives

    def _follow(self, seg: JointMove | LineMove, phase: str) -> Ticks:
        dt = self.cell.control_dt
        t = 0.0
        while t < seg.duration - 1e-12:
            t = min(t + dt, seg.duration)
            self.cell.tick(seg.at(t))
            self._add(phase, dt)
            yield
        return None

    def _follow_until(
        self, seg: JointMove | LineMove, phase: str, stop: Callable[[], bool]
    ) -> Generator[None, None, bool]:
        """Follow ``seg`` but halt at the first tick where ``stop()`` is true; return whether."""
        dt = self.cell.control_dt
        t = 0.0
        while t < seg.duration - 1e-12:
            if stop():
                return True
            t = min(t + dt, seg.duration)
            self.cell.tick(seg.at(t))
            self._add(phase, dt)
            yield
        return stop()

    def _add(self, phase: str, seconds: float) -> None:
        setattr(self.stats, phase, getattr(self.stats, phase) + seconds)

    def _wait(self, seconds: float) -> Ticks:
        q = self.cell.commanded_q()
        n = max(1, math.ceil(seconds / self.cell.control_dt - 1e-9))
        for _ in range(n):
            self.cell.tick(q)
            self._add("dwell", self.cell.control_dt)
            yield
        return None

    def _tool_xyz(self) -> tuple[float, float, float]:
        p, _ = self.cell.tool_pose()
        return float(p[0]), float(p[1]), float(p[2])

    def _vertical(self, z1: float, guarded: bool = False) -> LineMove:
        x, y, z0 = self._tool_xyz()
        c = self.cart
        if guarded:
            moves = self.cell.line_moves
            return moves.get(x, y, z0, z1, self.yaw, c.v_guarded, c.a_guarded, 1e3, self.cell.arm)
        moves = self.cell.line_moves
        return moves.get(x, y, z0, z1, self.yaw, c.v_max, c.a_max, c.j_max, self.cell.arm)

    def _to_travel_height(self) -> Ticks:
        """Vertical retreat to travel height when the tool is below it."""
        _, _, z = self._tool_xyz()
        if z < self.cell.travel_z - 1e-4:
            yield from self._follow(self._vertical(self.cell.travel_z), "vertical")
        return None

    def _travel_to(self, q1: np.ndarray) -> Ticks:
        q0 = self.cell.commanded_q()
        move = JointMove(q0, q1, self.cell.arm)
        self.stats.joint_moves.append((q0, np.asarray(q1).copy(), move.duration))
        yield from self._follow(move, "travel")
        return None

    def _travel_above(self, x: float, y: float) -> Ticks:
        yield from self._to_travel_height()
        yield from self._travel_to(solve_ik(x, y, self.cell.travel_z, self.yaw, self.cell.arm))
        return None


class PickOp(CellOperation):
    """Sensor-guided vacuum pick at (x, y)."""

    def __init__(self, cell: MujocoCell, x: float, y: float, **kw: object):
        super().__init__(cell, **kw)  # type: ignore[arg-type]
        self.x, self.y = float(x), float(y)

    def _run(self) -> Ticks:
        cell, mp, lay = self.cell, self.cell.motion, self.cell.layout
        if cell.holding():
            return OpResult(OpStatus.FAILED, ALREADY_HOLDING)
        yield from self._travel_above(self.x, self.y)
        reading = cell.proximity()
        if reading is None:
            return OpResult(OpStatus.FAILED, NOTHING_SENSED)
        surface = cell.travel_z - reading
        if surface < lay.table_top_z + lay.plate_thickness + lay.cube_size / 2:
            # the sensor sees the table or a bare plate: no cube top under the cup
            return OpResult(OpStatus.FAILED, NOTHING_SENSED)
        z_guard = max(surface + mp.approach_clearance, cell.pick_floor_z)
        yield from self._follow(self._vertical(z_guard), "vertical")

        # guarded descent: stop as soon as the sensor reads the threshold
        def close_enough() -> bool:
            r = cell.proximity()
            return r is not None and r <= mp.pick_threshold

        seg = self._vertical(cell.pick_floor_z, guarded=True)
        sensed = yield from self._follow_until(seg, "guarded", close_enough)
        if not sensed:
            yield from self._to_travel_height()
            return OpResult(OpStatus.FAILED, NOTHING_SENSED)
        cell.set_vacuum(True)
        yield from self._wait(mp.vacuum_settle)
        _, _, z = self._tool_xyz()
        yield from self._follow(self._vertical(z + mp.guarded_lift, guarded=True), "guarded")
        yield from self._to_travel_height()
        if not cell.holding():
            return OpResult(OpStatus.FAILED, NOT_ATTACHED)
        return OpResult(OpStatus.SUCCEEDED)


class PlaceOp(CellOperation):
    """Place the held cube at (x, y) with its bottom face at ``release_z``."""

    def __init__(self, cell: MujocoCell, x: float, y: float, release_z: float, **kw: object):
        super().__init__(cell, **kw)  # type: ignore[arg-type]
        self.x, self.y, self.release_z = float(x), float(y), float(release_z)

    def _run(self) -> Ticks:
        cell, mp, lay = self.cell, self.cell.motion, self.cell.layout
        gap = cell.proximity()
        if not cell.holding() or gap is None:
            return OpResult(OpStatus.FAILED, NOT_HOLDING)
        z_tool = self.release_z + lay.cube_size + gap + mp.release_clearance
        if z_tool + mp.approach_clearance > cell.travel_z:
            raise CellError(
                f"release height {self.release_z:.3f} m is above the travel height; "
                f"allowed up to {cell.travel_z - lay.cube_size - mp.approach_clearance:.3f} m"
            )
        solve_ik(self.x, self.y, z_tool, self.yaw, cell.arm)  # reachable, else CellError
        yield from self._travel_above(self.x, self.y)
        if not cell.holding():
            return OpResult(OpStatus.FAILED, LOST)

        def contact() -> bool:
            # the held cube touching something shifts it on the cup: the reading changes
            r = cell.proximity()
            return r is None or abs(r - gap) > mp.contact_shift

        z_low = z_tool + mp.approach_clearance
        early = yield from self._follow_until(self._vertical(z_low), "vertical", contact)
        if not early:
            seg = self._vertical(z_tool, guarded=True)
            early = yield from self._follow_until(seg, "guarded", contact)
        note = None
        if early:
            _, _, z = self._tool_xyz()
            note = f"{BLOCKED}: released {1000 * (z - z_tool):.0f} mm above the release height"
            log.info("place at (%.3f, %.3f): %s", self.x, self.y, note)
        cell.set_vacuum(False)
        yield from self._wait(mp.release_settle)
        _, _, z = self._tool_xyz()
        yield from self._follow(self._vertical(z + mp.guarded_lift, guarded=True), "guarded")
        r = cell.proximity()
        if r is not None and r <= mp.hold_threshold:
            return OpResult(OpStatus.FAILED, STILL_ATTACHED)
        yield from self._to_travel_height()
        return OpResult(OpStatus.SUCCEEDED, note)


class MoveToolOp(CellOperation):
    """Move the tool point to (x, y, z), pointing down: travel above, then vertical."""

    def __init__(self, cell: MujocoCell, x: float, y: float, z: float, **kw: object):
        super().__init__(cell, **kw)  # type: ignore[arg-type]
        self.x, self.y, self.z = float(x), float(y), float(z)

    def _run(self) -> Ticks:
        cell = self.cell
        target = solve_ik(self.x, self.y, self.z, self.yaw, cell.arm)  # reachable, else CellError
        if self.z >= cell.travel_z:
            yield from self._to_travel_height()
            yield from self._travel_to(target)
        else:
            yield from self._travel_above(self.x, self.y)
            yield from self._follow(self._vertical(self.z), "vertical")
        return OpResult(OpStatus.SUCCEEDED)


class HomeOp(CellOperation):
    """Retreat to travel height (if low) and move to the home pose."""

    def _run(self) -> Ticks:
        yield from self._to_travel_height()
        yield from self._travel_to(home_q(self.cell.arm))
        return OpResult(OpStatus.SUCCEEDED)
