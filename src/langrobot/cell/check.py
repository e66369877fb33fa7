"""``check_cell``: run any backend through the ``Cell`` and ``GroundTruth`` contracts.

In the spirit of Gymnasium's ``env_checker``: a second backend (CoppeliaSim, another
simulator) proves itself by passing :func:`check_cell`, which uses nothing but the
contracts of :mod:`langrobot.cell.interface`. It resets the cell to a small scene
of its own, then picks and places cubes, probes the documented failure cases,
takes camera frames, and finally repeats the whole rollout to compare. The first
broken rule raises :class:`CellContractError`, whose message names the rule
(:class:`Rule`) and says what was expected and what the cell did.

The rollout (about 40 simulated seconds): reset; camera frame; idle; a tool move
over an empty plate and back home; a pick over
an empty plate; a pick of a cube; a pick while holding; a place on the red plate;
a place with nothing held; a second pick and a place on top of the first cube; a
cancelled go-home, then a full one; a last camera frame. Then reset and the same
again, which must give the same rollout.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import numpy as np

from langrobot.cell.interface import (
    ALREADY_HOLDING,
    CANCELLED,
    NOT_HOLDING,
    NOTHING_SENSED,
    CameraFrame,
    Cell,
    CellTruth,
    GroundTruth,
    Operation,
    OpResult,
    OpStatus,
)
from langrobot.errors import CellError
from langrobot.world.locations import Plate, Zone, is_plate
from langrobot.world.scene import SceneSpec, scene_from_dict

CHECK_SCENE: SceneSpec = scene_from_dict(
    {"seed": 11, "cubes": {"center": ["red", "green"], "right": ["blue"]}}
)
"""The scene the checker resets the cell to: two cubes in ``center``, one in ``right``,
every plate empty."""


class Rule(Enum):
    """The rules :func:`check_cell` holds a backend to (the value names it in messages)."""

    RESET = "reset"
    """After ``reset(scene)``: the clock at 0, the suction off, nothing held, no moves,
    and the ground truth puts every cube where the scene puts it."""
    OPERATION_PROTOCOL = "operation_protocol"
    """An operation does nothing until advanced (RUNNING, no time passes); each
    ``advance(dt)`` passes more than 0 and at most about ``dt`` of simulated time; a
    finished operation keeps its result and no longer steps; ``cancel()`` makes a
    running one FAILED with ``CANCELLED``."""
    IDLE = "idle"
    """``idle(t)`` lets ``t`` simulated seconds pass and moves no cube."""
    MOVE_TOOL = "move_tool"
    """``move_tool(x, y, z)`` over an empty plate succeeds; then the proximity sensor reads
    the distance from the cup face down to the plate (within 5 mm); ``go_home()``
    succeeds."""
    PICK_PRECONDITIONS = "pick_preconditions"
    """A pick over an empty plate fails with ``NOTHING_SENSED`` and leaves nothing held,
    the suction off; a pick while holding fails with ``ALREADY_HOLDING`` at once, and
    nothing moves."""
    PICK_POSTCONDITIONS = "pick_postconditions"
    """A pick over a cube succeeds; then ``holding()`` and ``vacuum()`` are True and the
    proximity sensor reads the cube against the cup."""
    PLACE_PRECONDITIONS = "place_preconditions"
    """A place with nothing held fails with ``NOT_HOLDING`` at once, and nothing moves."""
    PLACE_POSTCONDITIONS = "place_postconditions"
    """A place of the held cube succeeds; then ``holding()`` and ``vacuum()`` are False."""
    GROUND_TRUTH = "ground_truth"
    """The cell implements ``GroundTruth`` and it agrees with what was done: the held
    cube, each placed cube's location, level and the cube it rests on, the stacks
    bottom -> top, ``final()`` and the moves."""
    CAMERA = "camera"
    """``capture()`` takes no time and returns a frame with RGB (H, W, 3) uint8 and depth
    (H, W) float32, positive focal lengths, a principal point inside the image and a
    rigid camera pose looking down; every cube's top projects into the image where the
    depth image sees it."""
    SAME_SEED_SAME_ROLLOUT = "same_seed_same_rollout"
    """Reset to the same scene and seed and doing the same again gives the same results,
    the same times and the same cube positions."""


class CellContractError(CellError):
    """A cell broke a rule of the contract; :attr:`rule` says which."""

    def __init__(self, rule: Rule, detail: str) -> None:
        self.rule = rule
        self.detail = detail
        super().__init__(f"cell contract rule {rule.value!r} broken: {detail}")


@dataclass
class _Trace:
    """What a rollout did, for the determinism rule."""

    steps: list[tuple[str, str, str | None, float]] = field(default_factory=list)
    positions: list[np.ndarray] = field(default_factory=list)

    def add(self, what: str, result: OpResult, time: float, truth: CellTruth) -> None:
        self.steps.append((what, result.status.value, result.reason, time))
        self.positions.append(np.array([c.position for c in truth.cubes], dtype=float))


TIME_TOLERANCE = 0.05
"""Simulated seconds an ``advance`` or ``idle`` may overrun its budget (one control tick)."""
POSITION_TOLERANCE = 1e-4
"""Metres two rollouts of the same seed may differ by (0.1 mm)."""
STILL_TOLERANCE = 1e-3
"""Metres a cube may shift when nothing should move it (1 mm)."""
OP_TIME_LIMIT = 60.0
"""Simulated seconds one operation may take before the checker gives up."""


def check_cell(cell: Cell, *, tick: float = 0.1) -> list[Rule]:
    """Run ``cell`` through the contract; raise :class:`CellContractError` at the first
    broken rule, else return the rules checked. The cell ends reset to :data:`CHECK_SCENE`.

    ``tick`` is the simulated time budget of each ``advance`` call (the executor's tick).
    """
    _require(isinstance(cell, Cell), Rule.RESET, f"{type(cell).__name__} is not a Cell")
    _require(
        isinstance(cell, GroundTruth),
        Rule.GROUND_TRUTH,
        f"{type(cell).__name__} does not implement GroundTruth (truth(), truth_moves())",
    )
    first = _Rollout(cell, CHECK_SCENE, tick).run()
    second = _Rollout(cell, CHECK_SCENE, tick).run()
    _compare(first, second)
    cell.reset(CHECK_SCENE)
    return list(Rule)


def _require(ok: bool, rule: Rule, detail: str) -> None:
    if not ok:
        raise CellContractError(rule, detail)


def _compare(a: _Trace, b: _Trace) -> None:
    rule = Rule.SAME_SEED_SAME_ROLLOUT
    for i, (x, y) in enumerate(zip(a.steps, b.steps, strict=True)):
        what = x[0]
        _require(
            x[1:3] == y[1:3],
            rule,
            f"{what}: {x[1]} ({x[2]}) the first time, {y[1]} ({y[2]}) after the same reset",
        )
        _require(
            abs(x[3] - y[3]) <= 1e-6,
            rule,
            f"{what}: ended at t={x[3]:.6f} s the first time, t={y[3]:.6f} s the second",
        )
        shift = float(np.max(np.abs(a.positions[i] - b.positions[i])))
        _require(
            shift <= POSITION_TOLERANCE,
            rule,
            f"after {what} the cubes are up to {1000 * shift:.2f} mm apart between two "
            f"rollouts of the same seed (allowed {1000 * POSITION_TOLERANCE:.1f} mm)",
        )


class _Rollout:
    """One pass of the checker's rollout, checking each rule on the way."""

    def __init__(self, cell: Cell, scene: SceneSpec, tick: float) -> None:
        self.cell = cell
        self.gt: GroundTruth = cell  # type: ignore[assignment]
        self.scene = scene
        self.tick = tick
        self.lay = cell.layout
        self.trace = _Trace()

    # --- helpers ---------------------------------------------------------------------

    def truth(self) -> CellTruth:
        return self.gt.truth()

    def cube(self, truth: CellTruth, cube_id: str) -> Any:
        for c in truth.cubes:
            if c.id == cube_id:
                return c
        raise CellContractError(Rule.GROUND_TRUTH, f"truth() does not list cube {cube_id!r}")

    def positions(self) -> np.ndarray:
        return np.array([c.position for c in self.truth().cubes], dtype=float)

    def still(self, before: np.ndarray, rule: Rule, what: str) -> None:
        shift = float(np.max(np.abs(self.positions() - before))) if len(before) else 0.0
        _require(
            shift <= STILL_TOLERANCE,
            rule,
            f"{what} moved a cube by {1000 * shift:.1f} mm; nothing should have moved",
        )

    def finish(self, start_op: Callable[[], Operation], what: str) -> OpResult:
        """Start an operation and advance it tick by tick to its end, holding it to the
        operation protocol."""
        rule = Rule.OPERATION_PROTOCOL
        cell = self.cell
        t0 = cell.time()
        op = start_op()
        _require(
            op.result.status is OpStatus.RUNNING,
            rule,
            f"{what}: result before the first advance is {op.result.status.value}, not running",
        )
        _require(cell.time() == t0, rule, f"{what}: time passed before the operation was advanced")
        start = cell.time()
        while True:
            before = cell.time()
            result = op.advance(self.tick)
            _require(isinstance(result, OpResult), rule, f"{what}: advance() returned {result!r}")
            spent = cell.time() - before
            _require(
                spent <= self.tick + TIME_TOLERANCE,
                rule,
                f"{what}: advance({self.tick:g}) let {spent:.3f} s pass "
                f"(allowed {self.tick + TIME_TOLERANCE:.3f} s)",
            )
            if result.done:
                break
            _require(
                spent > 0,
                rule,
                f"{what}: advance({self.tick:g}) returned running but no time passed",
            )
            _require(
                cell.time() - start <= OP_TIME_LIMIT,
                rule,
                f"{what}: still running after {OP_TIME_LIMIT:g} s of simulated time",
            )
        end = cell.time()
        again = op.advance(self.tick)
        _require(
            again == result and op.result == result,
            rule,
            f"{what}: a finished operation changed its result from {result} to {again}",
        )
        _require(cell.time() == end, rule, f"{what}: a finished operation still let time pass")
        self.trace.add(what, result, end, self.truth())
        return result

    # --- the rollout -------------------------------------------------------------------

    def run(self) -> _Trace:
        cell, lay = self.cell, self.lay
        self.check_reset()
        self.check_camera("the frame after reset")
        self.check_idle()

        self.check_move_tool()
        red_plane = lay.center_of(Plate.RED)
        bottom, top = (s.id for s in self.scene.cube_specs() if s.location is Zone.CENTER)

        # a pick over an empty plate
        before = self.positions()
        result = self.finish(lambda: cell.pick(*red_plane), "pick over the empty red plane")
        rule = Rule.PICK_PRECONDITIONS
        _require(
            result.status is OpStatus.FAILED and result.reason == NOTHING_SENSED,
            rule,
            f"a pick over the empty red plane ended {result.status.value} ({result.reason}); "
            f"expected failed ({NOTHING_SENSED!r})",
        )
        _require(not cell.holding(), rule, "holding() is True after a pick that sensed nothing")
        _require(
            not cell.vacuum(), rule, "the suction is still on after a pick that sensed nothing"
        )
        self.still(before, rule, "a pick over an empty plate")

        self.pick_cube(bottom)

        # a pick while holding: refused at once
        other = self.cube(self.truth(), top)
        before, t0 = self.positions(), cell.time()
        op = cell.pick(other.position[0], other.position[1])
        result = op.advance(self.tick)
        rule = Rule.PICK_PRECONDITIONS
        _require(
            result.status is OpStatus.FAILED and result.reason == ALREADY_HOLDING,
            rule,
            f"a pick while holding ended {result.status.value} ({result.reason}); "
            f"expected failed at once ({ALREADY_HOLDING!r})",
        )
        _require(cell.time() == t0, rule, "a pick refused for holding let time pass")
        _require(cell.holding(), rule, "a refused pick dropped the held cube")
        self.still(before, rule, "a pick refused for holding")
        self.trace.add("pick while holding", result, cell.time(), self.truth())

        self.place_cube(bottom, Plate.RED, level=0, on=None)

        # a place with nothing held: refused at once
        before, t0 = self.positions(), cell.time()
        result = cell.place(*red_plane, lay.support_z(Plate.RED) + lay.cube_size).advance(self.tick)
        rule = Rule.PLACE_PRECONDITIONS
        _require(
            result.status is OpStatus.FAILED and result.reason == NOT_HOLDING,
            rule,
            f"a place with nothing held ended {result.status.value} ({result.reason}); "
            f"expected failed at once ({NOT_HOLDING!r})",
        )
        _require(cell.time() == t0, rule, "a place refused for holding nothing let time pass")
        self.still(before, rule, "a place with nothing held")
        self.trace.add("place with nothing held", result, cell.time(), self.truth())

        self.pick_cube(top)
        self.place_cube(top, Plate.RED, level=1, on=bottom)
        self.check_moves(
            [
                {"cube": bottom, "from": Zone.CENTER.value, "to": Plate.RED.value},
                {"cube": top, "from": Zone.CENTER.value, "to": Plate.RED.value},
            ]
        )

        # cancel a running operation, then go home for real
        op = cell.go_home()
        first = op.advance(self.tick)
        rule = Rule.OPERATION_PROTOCOL
        if not first.done:
            op.cancel()
            _require(
                op.result.status is OpStatus.FAILED and op.result.reason == CANCELLED,
                rule,
                f"a cancelled operation's result is {op.result}; expected failed ({CANCELLED!r})",
            )
            t0 = cell.time()
            again = op.advance(self.tick)
            _require(
                again.status is OpStatus.FAILED and cell.time() == t0,
                rule,
                "a cancelled operation kept running when advanced",
            )
        result = self.finish(cell.go_home, "go home")
        _require(
            result.status is OpStatus.SUCCEEDED,
            Rule.OPERATION_PROTOCOL,
            f"go_home() ended {result.status.value} ({result.reason})",
        )
        self.check_camera("the frame after the stack was built")
        return self.trace

    # --- rules -------------------------------------------------------------------------

    def check_reset(self) -> None:
        rule = Rule.RESET
        cell = self.cell
        cell.reset(self.scene)
        _require(
            abs(cell.time()) <= 1e-9, rule, f"time() is {cell.time():.4f} s after reset, not 0"
        )
        _require(not cell.vacuum(), rule, "the suction is on after reset")
        _require(not cell.holding(), rule, "holding() is True after reset")
        truth = self.truth()
        _require(truth.held is None, rule, f"truth() says {truth.held} is held after reset")
        _require(list(self.gt.truth_moves()) == [], rule, "truth_moves() is not empty after reset")
        _require(not truth.loose, rule, f"cubes are loose after reset: {truth.loose}")
        for spec in self.scene.cube_specs():
            c = self.cube(truth, spec.id)
            _require(
                c.color == spec.color.value,
                rule,
                f"{spec.id} is {c.color} after reset; the scene says {spec.color.value}",
            )
            level = spec.level if is_plate(spec.location) else 0  # a zone's cubes lie side by side
            _require(
                c.location == spec.location.value and c.level == level,
                rule,
                f"{spec.id} is at {c.location} level {c.level} after reset; the scene puts it "
                f"at {spec.location.value} level {level}",
            )

    def check_move_tool(self) -> None:
        rule = Rule.MOVE_TOOL
        cell, lay = self.cell, self.lay
        x, y = lay.center_of(Plate.GREEN)
        height = 0.20
        before = self.positions()
        result = self.finish(
            lambda: cell.move_tool(x, y, lay.support_z(Plate.GREEN) + height),
            "move_tool over the green plane",
        )
        _require(
            result.status is OpStatus.SUCCEEDED,
            rule,
            f"move_tool over the empty green plane ended {result.status.value} ({result.reason})",
        )
        reading = cell.proximity()
        _require(
            reading is not None and abs(reading - height) <= 0.005,
            rule,
            f"{height:.2f} m above the green plane the proximity sensor reads {reading}",
        )
        self.still(before, rule, "move_tool over an empty plate")
        result = self.finish(cell.go_home, "go home after move_tool")
        _require(
            result.status is OpStatus.SUCCEEDED,
            rule,
            f"go_home() ended {result.status.value} ({result.reason})",
        )

    def check_idle(self) -> None:
        rule = Rule.IDLE
        before, t0 = self.positions(), self.cell.time()
        self.cell.idle(0.5)
        spent = self.cell.time() - t0
        _require(
            0.5 - 1e-9 <= spent <= 0.5 + TIME_TOLERANCE,
            rule,
            f"idle(0.5) let {spent:.3f} s of simulated time pass",
        )
        self.still(before, rule, "idle(0.5)")

    def pick_cube(self, cube_id: str) -> None:
        cell = self.cell
        c = self.cube(self.truth(), cube_id)
        what = f"pick of {cube_id}"
        result = self.finish(lambda: cell.pick(c.position[0], c.position[1]), what)
        rule = Rule.PICK_POSTCONDITIONS
        _require(
            result.status is OpStatus.SUCCEEDED,
            rule,
            f"the {what} at its position ended {result.status.value} ({result.reason})",
        )
        _require(cell.holding(), rule, f"holding() is False after the {what} succeeded")
        _require(cell.vacuum(), rule, f"the suction is off after the {what} succeeded")
        reading = cell.proximity()
        _require(
            reading is not None and reading <= self.lay.cube_size / 2,
            rule,
            f"the proximity sensor reads {reading} after the {what}; expected the cube on the cup",
        )
        held = self.truth().held
        _require(
            held == cube_id,
            Rule.GROUND_TRUTH,
            f"truth() says {held!r} is held after the {what}",
        )

    def place_cube(self, cube_id: str, plate: Plate, *, level: int, on: str | None) -> None:
        cell, lay = self.cell, self.lay
        x, y = lay.center_of(plate)
        release_z = lay.support_z(plate) + level * lay.cube_size
        what = f"place of {cube_id} on the {plate.value} at level {level}"
        result = self.finish(lambda: cell.place(x, y, release_z), what)
        rule = Rule.PLACE_POSTCONDITIONS
        _require(
            result.status is OpStatus.SUCCEEDED,
            rule,
            f"the {what} ended {result.status.value} ({result.reason})",
        )
        _require(not cell.holding(), rule, f"holding() is True after the {what} succeeded")
        _require(not cell.vacuum(), rule, f"the suction is on after the {what} succeeded")
        rule = Rule.GROUND_TRUTH
        truth = self.truth()
        c = self.cube(truth, cube_id)
        _require(truth.held is None, rule, f"truth() says {truth.held} is held after the {what}")
        _require(
            (c.location, c.level, c.on) == (plate.value, level, on),
            rule,
            f"after the {what} truth() puts it at {c.location} level {c.level} on {c.on}; "
            f"expected {plate.value} level {level} on {on}",
        )
        _require(
            abs(c.position[0] - x) <= lay.cube_size / 2
            and abs(c.position[1] - y) <= lay.cube_size / 2,
            rule,
            f"after the {what} truth() has it at ({c.position[0]:.3f}, {c.position[1]:.3f}), "
            f"more than half a cube from ({x:.3f}, {y:.3f})",
        )
        stack = tuple(truth.stacks.get(plate.value, ()))
        _require(
            len(stack) == level + 1 and stack[-1] == cube_id and (on is None or stack[-2] == on),
            rule,
            f"after the {what} truth().stacks[{plate.value!r}] is {stack}",
        )
        final = truth.final().get(plate.value)
        color = {k.id: k.color for k in truth.cubes}
        _require(
            final == [color[i] for i in stack],
            rule,
            f"truth().final()[{plate.value!r}] is {final}; its stack is {stack}",
        )

    def check_moves(self, expected: list[dict[str, str]]) -> None:
        moves = [m.as_record() for m in self.gt.truth_moves()]
        got = [{k: m[k] for k in ("cube", "from", "to")} for m in moves]
        _require(
            got == expected,
            Rule.GROUND_TRUTH,
            f"truth_moves() lists {got}; expected {expected}",
        )

    def check_camera(self, what: str) -> None:
        rule = Rule.CAMERA
        t0 = self.cell.time()
        frame = self.cell.capture()
        _require(self.cell.time() == t0, rule, f"{what}: capture() let time pass")
        _require(isinstance(frame, CameraFrame), rule, f"{what}: capture() returned {frame!r}")
        rgb, depth = np.asarray(frame.rgb), np.asarray(frame.depth)
        _require(
            rgb.ndim == 3 and rgb.shape[2] == 3 and rgb.dtype == np.uint8,
            rule,
            f"{what}: rgb is {rgb.dtype} {rgb.shape}; expected (H, W, 3) uint8",
        )
        h, w = rgb.shape[:2]
        _require(
            depth.shape == (h, w) and depth.dtype == np.float32,
            rule,
            f"{what}: depth is {depth.dtype} {depth.shape}; expected ({h}, {w}) float32",
        )
        _require(
            bool(np.all(np.isfinite(depth))) and float(depth.min()) > 0,
            rule,
            f"{what}: depth has values that are not finite and positive",
        )
        for name in ("fx", "fy"):
            value = getattr(frame, name)
            _require(
                isinstance(value, float | int) and math.isfinite(value) and value > 0,
                rule,
                f"{what}: focal length {name} is {value!r}; expected a positive number of pixels",
            )
        _require(
            0 <= frame.cx <= w - 1 and 0 <= frame.cy <= h - 1,
            rule,
            f"{what}: principal point ({frame.cx}, {frame.cy}) is outside the {w} x {h} image",
        )
        pos, rot = np.asarray(frame.cam_pos, float), np.asarray(frame.cam_rot, float)
        _require(
            pos.shape == (3,) and rot.shape == (3, 3) and bool(np.all(np.isfinite(rot))),
            rule,
            f"{what}: camera pose is cam_pos {pos.shape}, cam_rot {rot.shape}; expected (3,), (3, 3)",
        )
        _require(
            np.allclose(rot.T @ rot, np.eye(3), atol=1e-6) and np.linalg.det(rot) > 0,
            rule,
            f"{what}: cam_rot is not a rotation",
        )
        axis = rot @ np.array([0.0, 0.0, -1.0])
        _require(axis[2] < -0.9, rule, f"{what}: the camera looks along {axis}, not down")
        truth = self.truth()
        half = self.lay.cube_size / 2
        covered = {c.on for c in truth.cubes if c.on is not None}
        for c in truth.cubes:
            if c.id == truth.held or c.id in covered:
                continue  # on the cup, or under another cube: its top is not in view
            top = np.array(c.position) + np.array([0.0, 0.0, half])
            u, v, d = frame.world_to_pixel(top)
            _require(
                0 <= u <= w - 1 and 0 <= v <= h - 1,
                rule,
                f"{what}: {c.id}'s top projects to pixel ({u:.0f}, {v:.0f}), outside the image",
            )
            seen = float(depth[int(round(v)), int(round(u))])
            _require(
                abs(seen - d) <= half,
                rule,
                f"{what}: at {c.id}'s pixel ({u:.0f}, {v:.0f}) the depth image reads {seen:.3f} m; "
                f"intrinsics and pose put its top at {d:.3f} m",
            )
