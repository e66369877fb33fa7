"""The common frame of every skill behaviour: parameters, blackboard, time limit, failure, events.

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
tried inside the skill and recorded in ``ctx.recoveries``. The rescan the
recoveries share (arm home, then the camera) lives here, in :class:`Skill`.
"""

from __future__ import annotations

from enum import StrEnum
from typing import Any, ClassVar

import py_trees
from py_trees.common import Access, Status

from langrobot.cell.interface import Operation, OpResult
from langrobot.errors import LangrobotError, PlanError
from langrobot.runtime import JSON
from langrobot.skills.context import SkillContext, StepFailure
from langrobot.skills.perceive import perceive, scene_map_json
from langrobot.world.effects import FailureReason, SkillFailure
from langrobot.world.state import WorldState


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
