"""The six skills of the registry as py_trees behaviours (thesis Table 1).

Every skill is a leaf :class:`py_trees.behaviour.Behaviour` built from one plan
step. ``setup()`` checks the step's parameters against the registry and opens a
blackboard client in the execution's namespace with the registry's ``reads``
(READ) and ``writes`` (WRITE) keys. ``update()`` acts on the cell only through
its interface and decides with the world model (:mod:`langrobot.world.effects`):
the target of a search is :func:`~langrobot.world.effects.select_target` on the
memory state, the destination of a place is
:func:`~langrobot.world.effects.resolve_destination`; the memory is changed with
:func:`~langrobot.world.effects.pick` / :func:`~langrobot.world.effects.place`
only after the physical action succeeded and the sensor agrees.

Arm motions (pick, place, going home before a scan) are multi-tick: each tick
advances the current :class:`~langrobot.cell.interface.Operation` by
``ctx.tick_seconds`` of simulated time and returns RUNNING, so a stop request or
a time limit is honoured within one tick. Recoveries (docs/execution.md) are
tried inside the skill and recorded in ``ctx.recoveries``.
"""

from __future__ import annotations

import math
from enum import StrEnum
from typing import Any, ClassVar

import py_trees
from py_trees.common import Access, Status

from langrobot.cell.interface import Operation, OpResult, OpStatus
from langrobot.errors import LangrobotError, PlanError
from langrobot.runtime import JSON
from langrobot.skills.context import SkillContext, StepFailure
from langrobot.skills.perceive import cube_xyz, perceive, scene_map_json, source_of
from langrobot.world import effects
from langrobot.world.effects import FailureReason, SkillFailure
from langrobot.world.locations import Color, Location, Plate, is_plate, parse_color
from langrobot.world.state import Pile, WorldState


class Phase(StrEnum):
    """Where a skill is within its run; a recovery moves it between phases."""

    START = "start"
    """The skill's first tick: nothing has been done yet (PickUpCube, PlaceCube: start the arm operation)."""
    HOME = "home"
    """ScanSearchArea: the arm is moving home, out of the camera's view."""
    LOOK = "look"
    """ScanSearchArea: taking images until something is detected."""
    FIRST_SCAN = "first_scan"
    """TargetedSearch: no scan has been made yet; one is started first."""
    SELECT = "select"
    """TargetedSearch: selecting the target on the memory."""
    RESCAN = "rescan"
    """A recovery's rescan: the arm moves home, then the camera looks again."""
    RESELECT = "reselect"
    """PickUpCube: after a failed pick and its rescan, select the same colour and zone again."""
    PICK = "pick"
    """PickUpCube: the pick operation is running."""
    TRANSPORT = "transport"
    """PlaceCube: carrying the held cube and putting it down."""
    REFIND = "refind"
    """PlaceCube: after a drop and its rescan, look for the dropped cube."""
    REPICK = "repick"
    """PlaceCube: picking the dropped cube up again."""
    PROBE = "probe"
    """PlaceCube's check: the proximity sensor probes the placed cube's top."""
    CHECK_HOME = "check_home"
    """PlaceCube's check: the arm moves home and the camera checks the destination."""
    REBUILD_PICK = "rebuild_pick"
    """PlaceCube's rebuild: picking a cube that fell, to put it back."""
    REBUILD_PLACE = "rebuild_place"
    """PlaceCube's rebuild: putting the fallen cube back on its pile."""


def step_params(step: JSON) -> JSON:
    """The parameters of a plan step (everything but ``behaviour``)."""
    return {k: v for k, v in step.items() if k != "behaviour"}


def node_name(index: int, step: JSON) -> str:
    """The tree node's name: ``3 PlaceCube(target_loc=red plane)`` (1-based step number)."""
    params = step_params(step)
    args = ", ".join(
        f"{k}={'/'.join(map(str, v)) if isinstance(v, list) else v}" for k, v in params.items()
    )
    return f"{index} {step.get('behaviour')}" + (f"({args})" if args else "")


class Skill(py_trees.behaviour.Behaviour):
    """Common frame of the six skills: parameters, blackboard, time limit, failure, events."""

    skill_name: ClassVar[str] = ""
    """The registry name this class implements."""
    default_reason: ClassVar[FailureReason] = FailureReason.INVALID_PLAN
    """Failure reason when the cell or perception raises an error during this skill."""

    def __init__(self, step: JSON, *, index: int, ctx: SkillContext) -> None:
        super().__init__(node_name(index, step))
        self.step = dict(step)
        self.params = step_params(step)
        self.index = index
        self.ctx = ctx
        self.spec = ctx.registry.skill(self.skill_name)
        self.bb: py_trees.blackboard.Client | None = None
        self.failure: StepFailure | None = None
        """Why the last run of this node ended in FAILURE (None otherwise)."""
        self.op: Operation | None = None
        self.phase: Phase = Phase.START
        """Where this run of the skill is."""
        self._after_rescan: Phase = Phase.START
        self._t0 = 0.0
        self._budget = 0.0
        self._active = False

    # --- lifecycle ------------------------------------------------------------------

    def setup(self, **kwargs: Any) -> None:
        """Check the parameters against the registry and open the blackboard client."""
        problem = check_step(self.ctx.registry.skill(self.skill_name), self.step)
        if problem:
            raise PlanError(f"step {self.index} {self.skill_name}: {problem}")
        if self.bb is None:
            self.bb = self.attach_blackboard_client(name=self.name, namespace=self.ctx.namespace)
            for key in self.spec.reads:
                if key not in self.spec.writes:  # WRITE access reads too
                    self.bb.register_key(key, access=Access.READ)
            for key in self.spec.writes:
                self.bb.register_key(key, access=Access.WRITE)

    def initialise(self) -> None:
        """py_trees hook at the start of a run: reset the step's state, start its time limit, emit ``step_started``."""
        self.failure = None
        self.op = None
        self.phase = Phase.START
        self._t0 = self.ctx.cell.time()
        self._budget = self.spec.time_limit_s
        self._active = True
        self.ctx.emit(
            {
                "type": "step_started",
                "step": self.index,
                "behaviour": self.skill_name,
                "params": self.params,
                "sim_time": round(self._t0, 3),
            }
        )
        self.start()

    def update(self) -> Status:
        """py_trees hook, once per tick: the time limit, then :meth:`tick_skill`; errors become FAILURE."""
        try:
            if self.ctx.cell.time() - self._t0 > self._budget + 1e-9:
                return self.fail(self.timeout_reason(), self.timeout_message())
            return self.tick_skill()
        except SkillFailure as exc:
            return self.fail(exc.reason, str(exc))
        except LangrobotError as exc:  # the cell or perception could not do what was asked
            return self.fail(self.default_reason, f"{type(exc).__name__}: {exc}")

    def terminate(self, new_status: Status) -> None:
        """py_trees hook at the end of a run (or a halt): cancel a running operation, emit ``step_ended``."""
        if self.op is not None and not self.op.result.done:
            self.op.cancel()
        if not self._active:
            return
        self._active = False
        event: JSON = {
            "type": "step_ended",
            "step": self.index,
            "behaviour": self.skill_name,
            "status": "halted" if new_status == Status.INVALID else new_status.value.lower(),
            "sim_time": round(self.ctx.cell.time(), 3),
        }
        if new_status == Status.FAILURE and self.failure is not None:
            event["reason"] = self.failure.reason.value
            event["message"] = self.failure.message
        self.ctx.emit(event)

    def shutdown(self) -> None:
        """Release the blackboard client (its keys are cleared with the namespace)."""
        if self.bb is not None:
            self.bb.unregister(clear=True)
            self.blackboards.remove(self.bb)
            self.bb = None

    # --- for subclasses -------------------------------------------------------------

    def start(self) -> None:
        """Reset the skill's own state at the start of a run (initialise)."""

    def tick_skill(self) -> Status:
        """One tick of the skill's work."""
        raise NotImplementedError

    def timeout_reason(self) -> FailureReason:
        """The failure reason when the time limit is exceeded (``timeout``)."""
        return FailureReason.TIMEOUT

    def timeout_message(self) -> str:
        """The failure message when the time limit is exceeded (names the phase)."""
        return (
            f"{self.skill_name} exceeded its time limit of {self._budget:g} s simulated time"
            f" (phase {self.phase})"
        )

    def fail(self, reason: FailureReason, message: str) -> Status:
        """End this run in FAILURE with a reason (``execution.failure_reason``)."""
        if self.op is not None and not self.op.result.done:
            self.op.cancel()
        self.failure = StepFailure(reason, message)
        return Status.FAILURE

    def extend_budget(self, seconds: float) -> None:
        """Give the running skill more simulated time (a recovery takes its own time)."""
        self._budget += seconds

    @property
    def state(self) -> WorldState:
        """The memory's world state, which the skill decides with and changes."""
        return self.ctx.memory.state

    def advance(self) -> OpResult:
        """Advance the current arm operation by one tick (``ctx.tick_seconds``)."""
        assert self.op is not None
        return self.op.advance(self.ctx.tick_seconds)

    def write(self, key: str, value: Any) -> None:
        """Set a blackboard key this skill registered for WRITE."""
        assert self.bb is not None
        self.bb.set(key, value)

    def read(self, key: str) -> Any:
        """Get a blackboard key this skill registered."""
        assert self.bb is not None
        return self.bb.get(key)

    def write_map(self) -> None:
        """Refresh the scene map keys this skill writes from the memory."""
        sm = scene_map_json(self.ctx.memory)
        if "scene_map" in self.spec.writes:
            self.write("scene_map", sm["scene_map"])
        if "plane_pos" in self.spec.writes:
            self.write("plane_pos", sm["plane_pos"])
        if "color_pos_dict" in self.spec.writes:
            self.write("color_pos_dict", sm["color_pos_dict"])

    # --- the rescan used by the recoveries --------------------------------------------

    def begin_rescan(self, then: Phase) -> None:
        """Move the arm out of the camera's view, then scan, then continue with ``then``."""
        self.op = self.ctx.cell.go_home()
        self.phase = Phase.RESCAN
        self._after_rescan = then
        self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)

    def tick_rescan(self) -> bool:
        """Advance a rescan; True once the scan is done (memory refreshed)."""
        result = self.advance()
        if not result.done:
            return False
        perceive(self.ctx)
        self.phase = self._after_rescan
        return True


def check_step(spec, step: JSON) -> str | None:
    """The first thing wrong with a step's parameters by the registry, or None."""
    problems = spec.step_problems(step)
    return problems[0] if problems else None


def _colors(value: Any) -> list[Color] | None:
    if value is None:
        return None
    items = [value] if isinstance(value, str) else list(value)
    return [parse_color(c) for c in items]


class ScanSearchArea(Skill):
    """Scan the work area with the overhead camera and rebuild the scene map.

    The arm first moves home (out of the camera's view): RUNNING. Then every tick
    takes an image and runs perception; SUCCESS once something is detected,
    RUNNING while nothing is (simulated time passes), FAILURE
    ``nothing_detected`` at the time limit.
    """

    skill_name = "ScanSearchArea"
    default_reason = FailureReason.NOTHING_DETECTED

    def start(self) -> None:
        """Send the arm home, out of the camera's view."""
        self.op = self.ctx.cell.go_home()
        self.phase = Phase.HOME

    def tick_skill(self) -> Status:
        """RUNNING while the arm moves home; then scan once per tick until something is seen."""
        if self.phase == Phase.HOME:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            if result.status is OpStatus.FAILED:
                return self.fail(
                    FailureReason.NOTHING_DETECTED,
                    f"could not move the arm out of the camera's view: {result.reason}",
                )
            self.phase = Phase.LOOK
        outcome = perceive(self.ctx)
        if outcome.detected <= 0:
            self.ctx.cell.idle(self.ctx.tick_seconds)
            return Status.RUNNING
        effects.scan(self.state)
        colors = _colors(self.params.get("colors"))
        sm = scene_map_json(self.ctx.memory, colors)
        self.write("scene_map", sm["scene_map"])
        self.write("plane_pos", sm["plane_pos"])
        self.write("color_pos_dict", sm["color_pos_dict"])
        self.write("current_color_pos", None)
        self.write("stack_target_color", None)
        self.write("stack_pick_required", False)
        self.ctx.emit(
            {
                "type": "scan",
                "step": self.index,
                "detected": outcome.detected,
                "discrepancies": outcome.discrepancies,
            }
        )
        return Status.SUCCESS

    def timeout_reason(self) -> FailureReason:
        """Nothing seen within the limit is ``nothing_detected`` (Table 1), not a timeout."""
        return FailureReason.NOTHING_DETECTED

    def timeout_message(self) -> str:
        """Nothing was detected within the scan's limit."""
        return f"nothing was detected within the scan's time limit of {self._budget:g} s"


class StackingInit(Skill):
    """Start a colour sequence for stacking (no motion): SUCCESS at once, or FAILURE."""

    skill_name = "StackingInit"
    default_reason = FailureReason.SEQUENCE_INVALID

    def tick_skill(self) -> Status:
        """Start the stacking sequence on the memory and the blackboard (one tick)."""
        effects.stacking_init(
            self.state, self.params.get("stack_color_order"), self.params.get("target_loc")
        )
        s = self.state
        self.write("color_order", [c.value for c in s.color_order or []])
        self.write("in_sequence", True)
        self.write("stack_index", s.stack_index)
        self.write("stack_target_loc", s.stack_target_loc)
        self.write("current_color_pos", None)
        self.write("picked_up", s.held is not None)
        self.write("current_color_source", None)
        self.write("stack_pick_required", False)
        self.write("stack_target_color", None)
        return Status.SUCCESS


class StackingAdvance(Skill):
    """Advance the stacking sequence pointer: SUCCESS, or FAILURE without a sequence."""

    skill_name = "StackingAdvance"
    default_reason = FailureReason.SEQUENCE_INVALID

    def tick_skill(self) -> Status:
        """Move the stacking sequence to its next colour (one tick)."""
        if not self.read("in_sequence") or self.read("color_order") is None:
            raise SkillFailure(
                FailureReason.SEQUENCE_INVALID, "StackingAdvance needs a StackingInit first"
            )
        effects.stacking_advance(self.state)
        self.write("stack_index", self.state.stack_index)
        return Status.SUCCESS


class TargetedSearch(Skill):
    """Select the next cube to pick from the scene map (by colour and zone).

    SUCCESS: a pickable cube matches (``current_color_pos``). With recovery on, a
    search that finds nothing rescans once (RUNNING while the arm moves out of
    view) before it fails with ``target_not_found``. If nothing was ever
    perceived, it scans first: no position is used before a scan.
    """

    skill_name = "TargetedSearch"
    default_reason = FailureReason.TARGET_NOT_FOUND

    def start(self) -> None:
        """Select at once if the cell has been scanned, else scan first."""
        self.rescans = 0
        self.phase = Phase.SELECT if self.ctx.memory.perceived else Phase.FIRST_SCAN

    def tick_skill(self) -> Status:
        """Select the target with the world model's rule; rescan once if none is found."""
        if self.phase == Phase.FIRST_SCAN:
            self.ctx.emit({"type": "scan", "step": self.index, "why": "no scan yet"})
            self.begin_rescan(then=Phase.SELECT)
        if self.phase == Phase.RESCAN and not self.tick_rescan():
            return Status.RUNNING
        color = self.params.get("target_color")
        zone = self.params.get("zone")
        try:
            cube = effects.targeted_search(self.state, color, zone)
        except SkillFailure as exc:
            policy = self.ctx.recovery
            if (
                exc.reason is FailureReason.TARGET_NOT_FOUND
                and policy.enabled
                and self.rescans < policy.search_rescans
            ):
                self.rescans += 1
                self.ctx.record_recovery(
                    "rescan_search", self.index, self.skill_name, problem=str(exc)
                )
                self.begin_rescan(then=Phase.SELECT)
                return Status.RUNNING
            raise
        self.ctx.last_search = {
            "color": self.state.color_of(cube).value,
            "zone": zone,
            "cube": cube,
            "location": self.state.location_of(cube).value,
        }
        self.write(
            "current_color_pos", [self.state.color_of(cube).value, cube_xyz(self.state, cube)]
        )
        self.write("current_color_source", source_of(self.state, cube))
        return Status.SUCCESS


class PickUpCube(Skill):
    """Pick the targeted cube: travel, guarded descent, suction, lift, sensor check.

    RUNNING while the arm moves; SUCCESS when the proximity sensor confirms the
    cube on the cup; FAILURE ``pick_failed`` when no cube is targeted, one is
    already held, or the cube did not attach (after the bounded retries: rescan,
    select the same colour in the same zone, pick again).
    """

    skill_name = "PickUpCube"
    default_reason = FailureReason.PICK_FAILED

    def start(self) -> None:
        """Forget the attempts of an earlier run."""
        self.attempts = 0
        self._retarget: list[float] | None = None
        self._last_reason = ""

    def tick_skill(self) -> Status:
        """Pick at the selected position; on a failed pick, rescan and pick the same colour again."""
        if self.phase == Phase.RESCAN and not self.tick_rescan():
            return Status.RUNNING
        if self.phase == Phase.RESELECT:
            search = self.ctx.last_search or {}
            try:
                cube = effects.targeted_search(self.state, search.get("color"), search.get("zone"))
            except SkillFailure as exc:
                return self.fail(
                    FailureReason.PICK_FAILED,
                    f"{self._last_reason}; after a rescan: {exc}",
                )
            self.ctx.last_search = {**search, "cube": cube}
            self._retarget = cube_xyz(self.state, cube)
            self.phase = Phase.START
        if self.phase == Phase.START:
            if self.state.held is not None or self.ctx.cell.holding():
                held = self.state.held or "a cube"
                return self.fail(
                    FailureReason.PICK_FAILED, f"the tool already holds {held}; place it first"
                )
            if self.state.selected is None:
                return self.fail(
                    FailureReason.PICK_FAILED,
                    "no cube is selected: a TargetedSearch must come first",
                )
            target = self.read("current_color_pos")
            xyz = self._retarget or (target[1] if target else None)
            if not xyz:
                return self.fail(FailureReason.PICK_FAILED, "current_color_pos is empty")
            x, y = float(xyz[0]), float(xyz[1])
            self.op = self.ctx.cell.pick(x, y)
            self.phase = Phase.PICK
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        if result.status is OpStatus.SUCCEEDED and self.ctx.cell.holding():
            return self.picked()
        reason = result.reason or "the proximity sensor does not see a cube on the cup"
        self._last_reason = f"pick of {self.state.selected} failed: {reason}"
        if self.ctx.cell.vacuum() and not self.ctx.cell.holding():
            self.ctx.cell.set_vacuum(False)
        policy = self.ctx.recovery
        if policy.enabled and self.attempts < policy.pick_retries:
            self.attempts += 1
            self.ctx.record_recovery(
                "retry_pick",
                self.index,
                self.skill_name,
                attempt=self.attempts,
                cube=self.state.selected,
                problem=reason,
            )
            self.extend_budget(self.spec.time_limit_s)
            self.begin_rescan(then=Phase.RESELECT)
            return Status.RUNNING
        return self.fail(FailureReason.PICK_FAILED, self._last_reason)

    def picked(self) -> Status:
        """After the sensor confirmed the cube: update the memory and the pickup history."""
        cube = self.state.selected
        source = self.state.location_of(cube)
        xyz = cube_xyz(self.state, cube)
        effects.pick(self.state)
        entry = {
            "cube": cube,
            "color": self.state.color_of(cube).value,
            "from": source.value if source else None,
            "pos": xyz,
            "sim_time": round(self.ctx.cell.time(), 3),
        }
        history = list(self.read("pickup_history") or [])
        history.append(entry)
        self.ctx.pickup_history.append(entry)
        self.write("pickup_history", history)
        self.write("picked_up", True)
        self.write_map()
        return Status.SUCCESS


class PlaceCube(Skill):
    """Place the held cube at ``target_loc`` (or the active StackingInit target), then check it.

    RUNNING while the cube is carried, put down and checked; SUCCESS once it is
    released and the check confirms it; FAILURE ``place_invalid`` when nothing
    is held or the destination is unknown or full. A cube dropped in transport
    is, with recovery on, found again by a rescan where it fell (same colour
    only) and picked again; otherwise the step fails with ``dropped``.

    The check after the release (perception, never ground truth): the
    proximity sensor, held just above where the placed cube's top must be,
    must see that top; then the arm moves out of view and a scan must show the
    destination's pile exactly as the world model says (on a plate: one pile
    with those colours bottom -> top). On a mismatch, with recovery on, the
    missing part of the pile is rebuilt: each missing cube, bottom first, is
    found where it fell (a cube of its colour that appeared since the place),
    picked and put back, and the check runs again (at most
    ``RecoveryPolicy.place_rebuilds`` cubes per step). Otherwise the step fails
    with ``place_unconfirmed`` and says what the check saw.
    """

    skill_name = "PlaceCube"
    default_reason = FailureReason.PLACE_INVALID

    def start(self) -> None:
        """Forget the drops, rebuilds and checks of an earlier run; note the piles before the place."""
        self.drops = 0
        self.rebuilds = 0
        self.dest: effects.Destination | None = None
        self._released = False
        self._drop: JSON = {}
        self._check: JSON = {}
        self._before = [(p.xy, p.top, len(p.cubes)) for p in self.state.piles if p.cubes]
        self._known = {c for p in self.state.piles for c in p.cubes}

    def tick_skill(self) -> Status:
        """Carry and put down the held cube; then check the place; recover from a drop."""
        if self.phase in CHECK_PHASES:
            return self.tick_check()
        if self.phase == Phase.RESCAN and not self.tick_rescan():
            return Status.RUNNING
        if self.phase == Phase.REFIND:
            status = self.refind()
            if status is not None:
                return status
        if self.phase == Phase.REPICK:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            if result.status is not OpStatus.SUCCEEDED or not self.ctx.cell.holding():
                return self.fail(
                    FailureReason.DROPPED,
                    f"the dropped {self._drop['color']} cube could not be picked again: "
                    f"{result.reason or 'not attached'}",
                )
            effects.pick(self.state)
            self.state.held_from = self._drop["held_from"]
            self.phase = Phase.START
        if self.phase == Phase.START:
            if self.state.held is None:
                return self.fail(
                    FailureReason.PLACE_INVALID, "nothing is held: a PickUpCube must come first"
                )
            if not self.ctx.cell.holding():
                return self.dropped()
            self.dest = effects.resolve_destination(self.state, self.params.get("target_loc"))
            layout = self.ctx.cell.layout
            release_z = layout.support_z(self.dest.location) + self.dest.level * layout.cube_size
            self.op = self.ctx.cell.place(self.dest.xy[0], self.dest.xy[1], release_z)
            self._released = False
            self.phase = Phase.TRANSPORT
        cell = self.ctx.cell
        if not self._released and not cell.vacuum():
            return self.dropped()  # the suction went off between ticks: not our release
        suction_before = cell.vacuum()
        result = self.advance()
        if suction_before and not cell.vacuum():
            self._released = True  # the place operation let go at the release height
        if not self._released and not cell.holding():
            return self.dropped()
        if not result.done:
            return Status.RUNNING
        if result.status is OpStatus.SUCCEEDED and not cell.holding():
            return self.placed()
        return self.fail(
            FailureReason.PLACE_INVALID,
            f"placing {self.state.held} at {self.dest.location.value} failed: {result.reason}",
        )

    def placed(self) -> Status:
        """After the release: update the memory and the stack history, emit ``move``, start the check."""
        cube = self.state.held
        source = self.state.held_from
        release_xy = self.dest.xy if self.dest is not None else None
        dest = effects.place(self.state, self.params.get("target_loc"))
        entry = {
            "cube": cube,
            "color": self.state.color_of(cube).value,
            "from": source.value if source else None,
            "to": dest.location.value,
            "level": dest.level,
            "on_cube": dest.on_cube,
            "pos": cube_xyz(self.state, cube),
            "target_loc": self.params.get("target_loc") or self.state.stack_target_loc,
            "sim_time": round(self.ctx.cell.time(), 3),
        }
        self.ctx.stack_history.append(entry)
        self.write("stack_history", list(self.ctx.stack_history))
        self.write("picked_up", False)
        self.write_map()
        if source != dest.location:
            self.ctx.emit(
                {
                    "type": "move",
                    "step": self.index,
                    "cube": cube,
                    "color": entry["color"],
                    "from": entry["from"],
                    "to": entry["to"],
                }
            )
        pile = self.state.pile_of(cube)
        self._check = {
            "cube": cube,
            "location": dest.location,
            "xy": release_xy or dest.xy,
            "expected": [self.state.color_of(c).value for c in pile.cubes] if pile else [],
        }
        return self.begin_check()

    # --- the check after a place, and the rebuild -------------------------------------

    def begin_check(self) -> Status:
        """Hold the proximity sensor just above where the pile's top must be."""
        check = self._check
        layout = self.ctx.cell.layout
        top_z = layout.support_z(check["location"]) + len(check["expected"]) * layout.cube_size
        check["probe_z"] = top_z + PROBE_CLEARANCE
        x, y = check["xy"]
        self.op = self.ctx.cell.move_tool(x, y, check["probe_z"])
        self.phase = Phase.PROBE
        self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)
        return Status.RUNNING

    def tick_check(self) -> Status:
        """One tick of the check after a place (sensor probe, camera) and of a rebuild."""
        if self.phase == Phase.PROBE:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            reading = self.ctx.cell.proximity() if result.status is OpStatus.SUCCEEDED else None
            self._check["sensor"] = reading
            self.op = self.ctx.cell.go_home()
            self.phase = Phase.CHECK_HOME
            return Status.RUNNING
        if self.phase == Phase.CHECK_HOME:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            try:
                perceive(self.ctx)
            except LangrobotError as exc:
                return self.fail(
                    FailureReason.PLACE_UNCONFIRMED,
                    f"the check after placing {self._check['cube']} could not read the scene: {exc}",
                )
            self.write_map()
            return self.judge()
        if self.phase == Phase.REBUILD_PICK:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            if result.status is not OpStatus.SUCCEEDED or not self.ctx.cell.holding():
                if self.ctx.cell.vacuum():
                    self.ctx.cell.set_vacuum(False)
                why = (
                    f"rebuilding the {self._check['location'].value} pile: the fallen "
                    f"{self._rebuild['color']} cube could not be picked: "
                    f"{result.reason or 'not attached'}"
                )
                self.state.selected = None
                if self.rebuilds >= self.ctx.recovery.place_rebuilds:
                    return self.fail(FailureReason.PLACE_UNCONFIRMED, why)
                # look again: the next check finds the cube where it lies now and retries
                self._check["sensor"] = None
                self._check["pick_failed"] = why
                self.op = self.ctx.cell.go_home()
                self.phase = Phase.CHECK_HOME
                self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)
                return Status.RUNNING
            pile = self.state.pile_of(self._rebuild["cube"])
            effects.pick(self.state)
            if pile is not None and not pile.cubes and pile is not self._rebuild["main"]:
                self.state.piles.remove(pile)
            self.op = self.ctx.cell.place(*self._rebuild["xy"], self._rebuild["release_z"])
            self.phase = Phase.REBUILD_PLACE
            return Status.RUNNING
        assert self.phase == Phase.REBUILD_PLACE
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        cube = self.state.held
        if result.status is OpStatus.SUCCEEDED and not self.ctx.cell.holding():
            main = self._rebuild["main"]
            if main is None:
                main = Pile(self._check["location"], self._rebuild["xy"])
                self.state.piles.append(main)
            main.cubes.append(cube)
            self.state.held, self.state.held_from, self.state.selected = None, None, None
        else:
            if self.ctx.cell.vacuum():
                self.ctx.cell.set_vacuum(False)
            self.state.held, self.state.held_from = None, None  # the next scan finds it
        self.write("picked_up", False)
        self._check["xy"] = self._rebuild["xy"]
        return self.begin_check()

    def judge(self) -> Status:
        """Compare the sensor reading and the fresh scan with the world model's pile."""
        check = self._check
        loc: Location = check["location"]
        expected: list[str] = check["expected"]
        main, others = destination_piles(self.state, loc, check["xy"], expected)
        actual = [self.state.color_of(c).value for c in main.cubes] if main else []
        reading = check["sensor"]
        sensor_ok = reading is not None and abs(reading - PROBE_CLEARANCE) <= PROBE_TOLERANCE
        if check.pop("pick_failed", None) is not None and actual == expected and not others:
            sensor_ok = True  # no probe after a failed rebuild pick; the camera decides
        camera_ok = actual == expected and not others
        self.ctx.emit(
            {
                "type": "place_check",
                "step": self.index,
                "cube": check["cube"],
                "location": loc.value,
                "expected": expected,
                "seen": actual,
                "beside": [[self.state.color_of(c).value for c in p.cubes] for p in others],
                "sensor_m": None if reading is None else round(reading, 4),
                "ok": sensor_ok and camera_ok,
            }
        )
        if sensor_ok and camera_ok:
            return Status.SUCCESS
        what = describe_check(loc, expected, actual, others, self.state, reading, sensor_ok)
        policy = self.ctx.recovery
        if not policy.enabled:
            return self.fail(FailureReason.PLACE_UNCONFIRMED, what)
        if actual != expected[: len(actual)]:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED, f"{what}; a wrong cube is in the pile"
            )
        missing = expected[len(actual) :]
        if not missing:
            return self.fail(FailureReason.PLACE_UNCONFIRMED, what)
        if self.rebuilds >= policy.place_rebuilds:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED,
                f"{what}; {self.rebuilds} cube(s) were put back already",
            )
        color = Color(missing[0])
        found = find_fallen(
            self.state, color, self._before, self._known, exclude=main, near=check["xy"]
        )
        if found is None:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED,
                f"{what}; no {color.value} cube that fell is in view to put back",
            )
        cube, pile = found
        self.rebuilds += 1
        layout = self.ctx.cell.layout
        height = len(main.cubes) if main else 0
        xy = main.xy if main else check["xy"]
        self._rebuild = {
            "cube": cube,
            "color": color.value,
            "main": main,
            "xy": (float(xy[0]), float(xy[1])),
            "release_z": layout.support_z(loc) + height * layout.cube_size,
        }
        self.ctx.record_recovery(
            "rebuild_stack",
            self.index,
            self.skill_name,
            location=loc.value,
            expected=expected,
            seen=actual,
            cube=cube,
            color=color.value,
            found_at=pile.location.value,
            problem=what,
        )
        self.extend_budget(
            self.spec.time_limit_s + self.ctx.registry.skill("PickUpCube").time_limit_s
        )
        self.state.selected = cube
        self.op = self.ctx.cell.pick(*pile.xy)
        self.phase = Phase.REBUILD_PICK
        return Status.RUNNING

    # --- drop recovery ------------------------------------------------------------------

    def dropped(self) -> Status:
        """The cube left the cup in transport: rescan to find it, or fail ``dropped``."""
        if self.op is not None and not self.op.result.done:
            self.op.cancel()
        if self.ctx.cell.vacuum():
            self.ctx.cell.set_vacuum(False)  # a new pick must switch the suction on again
        cube = self.state.held
        color = self.state.color_of(cube)
        policy = self.ctx.recovery
        if not policy.enabled or self.drops >= policy.drop_recoveries:
            # the memory no longer knows where the cube is: the next scan finds it
            self.state.held, self.state.held_from = None, None
            self.write("picked_up", False)
            return self.fail(
                FailureReason.DROPPED,
                f"{cube} ({color.value}) fell off the suction cup in transport"
                + ("" if not policy.enabled else f" {self.drops + 1} times"),
            )
        self.drops += 1
        self._drop = {
            "cube": cube,
            "color": color.value,
            "held_from": self.state.held_from,
            "before": [(p.xy, p.top) for p in self.state.piles if p.cubes],
            "known": {c for p in self.state.piles for c in p.cubes},
        }
        self.ctx.record_recovery(
            "dropped", self.index, self.skill_name, cube=cube, color=color.value, attempt=self.drops
        )
        self.extend_budget(
            self.spec.time_limit_s + self.ctx.registry.skill("PickUpCube").time_limit_s
        )
        self.begin_rescan(then=Phase.REFIND)
        return Status.RUNNING

    def refind(self) -> Status | None:
        """Find the dropped cube in the fresh scan (same colour, where it fell) and pick it."""
        drop = self._drop
        found = find_dropped(
            self.state, drop["cube"], Color(drop["color"]), drop["before"], drop["known"]
        )
        if found is None:
            self.state.held, self.state.held_from = None, None
            self.write("picked_up", False)
            return self.fail(
                FailureReason.DROPPED,
                f"{drop['cube']} ({drop['color']}) fell off the suction cup and a rescan did not "
                "find a cube of that colour where it fell",
            )
        cube, pile = found
        adopt_dropped(self.state, drop["cube"], cube, pile)
        self.ctx.recoveries[-1]["found_at"] = pile.location.value
        x, y = pile.xy
        self.op = self.ctx.cell.pick(x, y)
        self.phase = Phase.REPICK
        return None


CHECK_PHASES = frozenset({Phase.PROBE, Phase.CHECK_HOME, Phase.REBUILD_PICK, Phase.REBUILD_PLACE})
"""PlaceCube phases of the check after a place and of the rebuild."""
PROBE_CLEARANCE = 0.05
"""The sensor check holds the cup this far (m) above where the placed cube's top must be."""
PROBE_TOLERANCE = 0.02
"""The sensor must read the probe clearance within this (m); a missing cube reads 5 cm more."""
CHECK_RADIUS = 0.06
"""A surface pile counts as the destination when perceived this close (m) to the place point."""
FALL_RADIUS = 0.30
"""A rebuild looks for fallen cubes this close (m) to the place point."""


def destination_piles(
    state: WorldState, loc: Location, xy: tuple[float, float], expected: list[str]
) -> tuple[Pile | None, list[Pile]]:
    """The pile a place built (the best match to ``expected``) and, on a plate, the others there.

    On a plate every non-empty pile counts; on the surface only those perceived
    within :data:`CHECK_RADIUS` of the place point.
    """
    plate = isinstance(loc, Plate)
    piles = [
        p
        for p in state.piles
        if p.location == loc
        and p.cubes
        and (plate or math.dist(p.xy, xy) <= CHECK_RADIUS + state.layout.cube_size)
    ]
    if not piles:
        return None, []

    def score(p: Pile) -> tuple[int, int, float]:
        colors = [state.color_of(c).value for c in p.cubes]
        prefix = 0
        while prefix < min(len(colors), len(expected)) and colors[prefix] == expected[prefix]:
            prefix += 1
        return (prefix, len(colors), -math.dist(p.xy, xy))

    main = max(piles, key=score)
    return main, ([p for p in piles if p is not main] if plate else [])


def describe_check(
    loc: Location,
    expected: list[str],
    actual: list[str],
    others: list[Pile],
    state: WorldState,
    reading: float | None,
    sensor_ok: bool,
) -> str:
    """One sentence: what the check after a place expected and what it saw."""

    def pile(colors: list[str]) -> str:
        return "[" + ", ".join(colors) + "]" if colors else "nothing"

    parts = [f"after the place the camera sees {pile(actual)} at {loc.value}"]
    parts[0] += f" where the world model has {pile(expected)}"
    for p in others:
        parts.append(f"{pile([state.color_of(c).value for c in p.cubes])} beside it")
    if not sensor_ok:
        seen = "nothing" if reading is None else f"{reading * 1000:.0f} mm"
        parts.append(
            f"the proximity sensor read {seen} where the top should be "
            f"{PROBE_CLEARANCE * 1000:.0f} mm away"
        )
    return "; ".join(parts)


def find_fallen(
    state: WorldState,
    color: Color,
    before: list[tuple[tuple[float, float], str | None, int]],
    known: set[str],
    exclude: Pile | None,
    near: tuple[float, float],
) -> tuple[str, Pile] | None:
    """An exposed cube of ``color`` that fell near ``near`` since the place started.

    Never one the plan did not touch: it must be new to the memory, lie on a
    second pile of the destination's plate (a plate holds one pile), or lie on a
    pile that was not there (or had another top or height) before, within
    :data:`FALL_RADIUS` of the place point; the nearest such cube is taken.
    """
    tol = state.layout.cube_size * 0.8
    dest_plate = exclude.location if exclude is not None and is_plate(exclude.location) else None
    candidates = []
    for cube, pile in state.exposed():
        if pile is exclude or state.color_of(cube) != color:
            continue
        if math.dist(pile.xy, near) > FALL_RADIUS:
            continue
        same = [
            top
            for xy, top, height in before
            if math.dist(xy, pile.xy) < tol and height == len(pile.cubes)
        ]
        beside = dest_plate is not None and pile.location == dest_plate
        if beside or cube not in known or cube not in same:
            candidates.append((cube, pile))
    if not candidates:
        return None
    candidates.sort(key=lambda cp: (cp[0] in known, math.dist(cp[1].xy, near), cp[0]))
    return candidates[0]


def find_dropped(
    state: WorldState,
    held: str,
    color: Color,
    before: list[tuple[tuple[float, float], str | None]],
    known: set[str],
) -> tuple[str, Pile] | None:
    """The exposed cube of ``color`` that appeared since the drop (not one the plan did not ask for).

    A candidate is the held cube itself (if perception identified it), or a cube
    of the same colour that is new to the memory or lies on a pile that was not
    there (or had another top) before the drop.
    """
    tol = state.layout.cube_size * 0.8
    candidates = []
    for cube, pile in state.exposed():
        if state.color_of(cube) != color:
            continue
        if cube == held or cube not in known:
            candidates.append((cube, pile))
            continue
        same = [top for xy, top in before if math.dist(xy, pile.xy) < tol]
        if not same or cube not in same:
            candidates.append((cube, pile))
    if not candidates:
        return None
    candidates.sort(key=lambda cp: (cp[0] != held, cp[0] in known, cp[0]))
    return candidates[0]


def adopt_dropped(state: WorldState, held: str, cube: str, pile: Pile) -> None:
    """Make the memory say the dropped cube ``held`` rests on ``pile`` and is selected."""
    if cube != held:
        pile.cubes[pile.cubes.index(cube)] = held
        if cube not in {c for p in state.piles for c in p.cubes}:
            state.cubes = {k: v for k, v in state.cubes.items() if k != cube}  # a new map
    state.held = None
    state.selected = held


__all__ = [
    "Phase",
    "Skill",
    "ScanSearchArea",
    "StackingInit",
    "StackingAdvance",
    "TargetedSearch",
    "PickUpCube",
    "PlaceCube",
    "check_step",
    "node_name",
]
