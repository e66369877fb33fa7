"""``SimExecutor``: validated plans -> Behaviour Tree -> ticks on one simulated cell -> run record.

The executor owns one cell for its lifetime and keeps, between executions, the
memory (the world model state the skills decide with, merged with every scan),
the scene map, and the move history. One execution:

1. parse and validate the plan against the memory (:func:`validate_plan`:
   structure + a dry run). A refusal or an invalid plan returns a ``rejected``
   record; nothing moves.
2. build the tree (root ``Sequence(memory=True)``, one skill per step) in a fresh
   blackboard namespace seeded from the memory.
3. tick the root until SUCCESS or FAILURE, each tick advancing the running arm
   operation by ``tick_seconds`` of simulated time; after every tick
   ``hooks.on_tick``, when given, gets every node's status and the blackboard;
   ``hooks.should_stop`` is polled before every tick.
4. write the run record: ``moves``, ``final`` and ``loose_cubes`` from the cell's
   ground truth (the ``GroundTruth`` contract), never from the plan or perception.
   A tree that succeeded while the ground truth differs from the validator's
   prediction is ``failed`` (``result_mismatch``), with the difference in the message.

See docs/execution.md.
"""

from __future__ import annotations

import json
import logging
import random
import time
from pathlib import Path
from typing import Any

import py_trees
from py_trees.common import Status

from langrobot.bt.blackboard import RunBlackboard
from langrobot.bt.builder import build_tree, shutdown_tree, skills_of
from langrobot.bt.pacing import Pacer
from langrobot.bt.record import (
    RunStatus,
    final_difference,
    moves_since,
    placed_message,
    scene_of_final,
    tree_text,
)
from langrobot.bt.run import Emitter, RunStart, Ticked, parse_given_plan
from langrobot.bt.ticking import TickSnapshots, tick_until_stop
from langrobot.cell.interface import Cell, CellTruth, GroundTruth
from langrobot.errors import LangrobotError, PlanError
from langrobot.plans.registry import Registry, load_registry
from langrobot.plans.validator import ValidationResult, validate_plan
from langrobot.record import RunRecord
from langrobot.runtime import JSON, ExecutionHooks, PlanResult
from langrobot.skills.context import Memory, RecoveryPolicy, SkillContext
from langrobot.skills.perceive import perceive, scene_map_json
from langrobot.world.effects import FailureReason
from langrobot.world.layout import DEFAULT_LAYOUT, CellLayout
from langrobot.world.scene import SceneSpec
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)


SCENE_MAP_VERSION = 1
"""Version of the scene map file this executor writes."""


class SimExecutor:
    """Executes plans one at a time on one simulated cell (implements ``PlanExecutor``).

    Args:
        scene: the cubes and the seed the cell starts with.
        layout: grid geometry.
        recovery: allow the recoveries of docs/execution.md (False: fail at once).
        noise_mm: perception noise (standard deviation of x/y, mm).
        tick_seconds: simulated seconds one tick advances a running arm operation.
        cell: the robot cell to run on (its state is taken as is); any backend that
            implements the ``Cell`` contract. ``langrobot.pipeline`` builds the MuJoCo one.
            If it also implements ``GroundTruth`` (a simulator), ``moves`` and ``final``
            come from it and ``succeeded`` is held to the validator's prediction;
            otherwise (a real robot) they are null: the robot's memory is never
            reported as what happened.
        registry: the skill registry (default: the packaged one).
        scene_map_path: write the scene map JSON there after every execution.
        history_path: write the move history (``history.json``) there after every execution.
        max_sim_seconds: safety limit on one execution's simulated time.
    """

    def __init__(
        self,
        scene: SceneSpec,
        *,
        layout: CellLayout = DEFAULT_LAYOUT,
        recovery: bool = True,
        noise_mm: float = 0.0,
        tick_seconds: float = 0.1,
        cell: Cell,
        registry: Registry | None = None,
        scene_map_path: str | Path | None = None,
        history_path: str | Path | None = None,
        max_sim_seconds: float = 3600.0,
    ) -> None:
        if tick_seconds <= 0:
            raise ValueError(f"tick_seconds must be positive, got {tick_seconds}")
        self.cell = cell
        self.truth: GroundTruth | None = cell if isinstance(cell, GroundTruth) else None
        """The cell's ground truth, when it has one (a simulator)."""
        self.scene = scene
        self.layout = layout
        self.registry = registry or load_registry()
        self.recovery = RecoveryPolicy(enabled=recovery)
        self.noise_mm = float(noise_mm)
        self.tick_seconds = float(tick_seconds)
        self.scene_map_path = Path(scene_map_path) if scene_map_path else None
        self.history_path = Path(history_path) if history_path else None
        self.max_sim_seconds = float(max_sim_seconds)
        self.memory = Memory(WorldState.from_scene(scene, layout))
        self.history: list[JSON] = []
        """Every placement of every execution (the thesis's ``history.json``)."""
        self.runs = 0
        self.rng = random.Random(f"{scene.seed}:perception")
        self.last_tree: py_trees.behaviour.Behaviour | None = None
        """The tree of the last execution, with its final node statuses."""
        self.last_tree_text = ""
        """``unicode_tree`` of the last execution as it ended (or was halted)."""
        self.held_at_start: JSON | None = None
        """The cube found on the suction cup when the executor started (``cube``, ``color``,
        ``how``), or None when the cup was empty."""
        if self.cell.holding():
            self._identify_held_cube()

    def _identify_held_cube(self) -> None:
        """The cell starts with a cube on the cup: find out which, and report it.

        The camera cannot see the cup, so the arm moves home (the cube stays on the
        cup) and a scan is merged with the memory: the cube the memory has but no
        longer sees on the table is the held one. When the missing cubes are of more
        than one colour it stays unknown (``cube: null``); a pick then fails with
        "the tool already holds a cube".
        """
        op = self.cell.go_home()
        while not op.advance(self.tick_seconds).done:
            pass
        before = self.memory.state
        ctx = SkillContext(
            cell=self.cell,
            memory=self.memory,
            namespace="",
            registry=self.registry,
            tick_seconds=self.tick_seconds,
            noise_mm=self.noise_mm,
            rng=self.rng,
        )
        try:
            perceive(ctx)
        except LangrobotError as exc:
            log.warning("a cube is on the suction cup; the scan to identify it failed: %s", exc)
            self.held_at_start = {"cube": None, "color": None, "how": f"scan failed: {exc}"}
            return
        state = self.memory.state
        placed = {c for p in state.piles for c in p.cubes}
        missing = sorted(c for c in state.cubes if c not in placed)
        colors = {state.color_of(c) for c in missing}
        if len(colors) == 1:
            cube = missing[0]
            state.held, state.held_from = cube, before.location_of(cube)
            self.held_at_start = {
                "cube": cube,
                "color": state.color_of(cube).value,
                "how": "the one cube of the scene the camera no longer sees on the table",
            }
            log.warning(
                "the cell starts with a cube on the suction cup: %s (%s); plans put it down first",
                cube,
                self.held_at_start["color"],
            )
        else:
            self.held_at_start = {
                "cube": None,
                "color": None,
                "how": f"cubes not seen on the table: {', '.join(missing) or 'none'}",
            }
            log.warning(
                "the cell starts with a cube on the suction cup that cannot be identified (%s)",
                self.held_at_start["how"],
            )

    # --- PlanExecutor -------------------------------------------------------------------

    def reset(self, scene: SceneSpec | None = None) -> None:
        """Start over: the cell back to ``scene`` (default: the executor's), memory and history cleared."""
        scene = scene or self.scene
        self.cell.reset(scene)
        self.scene = scene
        self.memory = Memory(WorldState.from_scene(scene, self.layout))
        self.history = []
        self.runs = 0
        self.rng = random.Random(f"{scene.seed}:perception")

    def scene_map(self) -> JSON:
        """The scene map (perception + memory) in its persisted JSON form.

        ``held_cube`` names the cube on the suction cup (``id``, ``color``, ``picked_from``),
        so that a planner puts it down first.
        """
        data = scene_map_json(self.memory)
        data["version"] = SCENE_MAP_VERSION
        data["discrepancies"] = list(self.memory.discrepancies)
        data["state"] = self.memory.state.to_dict()
        return data

    def execute(
        self,
        plan: JSON | str,
        *,
        instruction: str | None = None,
        planning: PlanResult | None = None,
        hooks: ExecutionHooks | None = None,
        validate: bool = True,
    ) -> JSON:
        """Validate and run ``plan``; return the run record (:class:`langrobot.record.RunRecord`).

        ``validate=False`` skips the validator's dry run (the registry check of
        each step's parameters still applies): only for exercising the skills' own
        failure paths in tests; a plan from a planner is always validated.
        """
        record = self._execute(
            plan, instruction=instruction, planning=planning, hooks=hooks, validate=validate
        )
        return record.to_json()

    def _execute(
        self,
        plan: JSON | str,
        *,
        instruction: str | None,
        planning: PlanResult | None,
        hooks: ExecutionHooks | None,
        validate: bool,
    ) -> RunRecord:
        hooks = hooks or ExecutionHooks()
        run = RunStart(wall0=time.perf_counter(), sim0=self.cell.time(), moves0=self._gt_moves())
        record = RunRecord.new(
            instruction=instruction,
            scene=self._start_scene(),
            plan=plan,
            planner=dict(planning.planner) if planning is not None else None,
            planning=dict(planning.planning) if planning is not None else None,
        )
        self.runs += 1
        emit = Emitter(hooks)
        if self.runs == 1 and self.held_at_start is not None:
            record.execution.held_at_start = self.held_at_start["cube"] or "unknown cube"
            emit({"type": "held_at_start", **self.held_at_start})

        try:
            if not isinstance(plan, dict):
                try:
                    plan = parse_given_plan(plan)
                except ValueError as exc:
                    return self._rejected(record, str(exc), None, run)
                record.plan = plan
            if planning is not None and planning.program is not None:
                record.program = planning.program
            record.validation = None
            if validate or "warning" in plan:
                validation = validate_plan(plan, self.memory.state, self.registry)
                record.validation = validation.to_dict()
                if not validation.ok:
                    return self._rejected(record, validation.message, validation, run)
            self._run(plan, record, hooks, emit, run)
        finally:
            record.events = emit.events
        record.execution.bt_steps = sum(
            1
            for e in emit.events
            if e.get("type") == "step_ended" and e.get("status") in ("success", "failure")
        )
        self._fill_ground_truth(record, run.moves0)
        self._hold_to_prediction(record, emit)
        record.execution.sim_seconds = round(self.cell.time() - run.sim0, 3)
        record.execution.wall_seconds = round(time.perf_counter() - run.wall0, 3)
        self._persist()
        return record

    def _start_scene(self) -> JSON | None:
        """The scene this run starts from: the executor's for its first run, then the
        ground truth's (None without one)."""
        if self.runs == 0:
            return self.scene.to_dict()
        truth = self._gt()
        return scene_of_final(truth.final(), self.scene.seed) if truth is not None else None

    # --- running ----------------------------------------------------------------------

    def _run(
        self, plan: JSON, record: RunRecord, hooks: ExecutionHooks, emit: Emitter, run: RunStart
    ) -> None:
        bb = RunBlackboard(self.registry)
        ctx = SkillContext(
            cell=self.cell,
            memory=self.memory,
            namespace=bb.namespace,
            registry=self.registry,
            tick_seconds=self.tick_seconds,
            recovery=self.recovery,
            noise_mm=self.noise_mm,
            rng=self.rng,
            emit=emit,
        )
        execution = record.execution
        root = None
        try:
            bb.seed(self._blackboard_seed())
            try:
                root = build_tree(plan, ctx)
            except PlanError as exc:
                self._fill_rejected(record, str(exc), None)
                return
            self.last_tree = root
            ticked = self._tick(root, bb, hooks, run)
            execution.ticks = ticked.ticks
            self.last_tree_text = tree_text(root)
            self._conclude(record, root, ticked, len(ctx.stack_history), emit)
        except Exception as exc:  # anything unexpected: report it, keep the executor usable
            log.exception("execution failed")
            emit({"type": "error", "message": f"{type(exc).__name__}: {exc}"})
            record.status = RunStatus.FAILED.value
            execution.failure_reason = FailureReason.INTERRUPTED.value
            record.message = f"execution error: {type(exc).__name__}: {exc}"
            if root is not None:
                root.stop(Status.INVALID)
        finally:
            execution.recoveries = list(ctx.recoveries)
            held = self.memory.state.held
            execution.holding = (
                held if held is not None else ("unknown cube" if self.cell.holding() else None)
            )
            record.history = list(ctx.stack_history)
            for entry in ctx.stack_history:
                self.history.append({"run": self.runs, "instruction": record.instruction, **entry})
            if root is not None:
                shutdown_tree(root)
            bb.close()

    def _tick(
        self,
        root: py_trees.behaviour.Behaviour,
        bb: RunBlackboard,
        hooks: ExecutionHooks,
        run: RunStart,
    ) -> Ticked:
        """Tick ``root`` until it ends, a stop is asked or the simulated time runs out."""
        ticked = Ticked()
        snapshots = TickSnapshots(root, bb, hooks)
        pacer = Pacer(hooks.pace) if hooks.paces else None
        while True:
            if hooks.should_stop():
                ticked.stopped = True
                snapshots.before_stop(ticked.ticks)
                return ticked
            ticked.stopped_before = tick_until_stop(root, hooks)
            ticked.ticks += 1
            if ticked.stopped_before is not None:
                ticked.stopped = True
                snapshots.before_stop(ticked.ticks)
                return ticked
            ended = (
                root.status in (Status.SUCCESS, Status.FAILURE)
                or self.cell.time() - run.sim0 > self.max_sim_seconds
            )
            if hooks.watches_ticks:
                snapshots.after_tick(ticked.ticks, forced=ended)
            if ended:
                return ticked
            if pacer is not None:  # waits only: the same ticks at every speed
                pacer.after_tick(self.cell.time(), hooks.should_stop)

    def _conclude(
        self,
        record: RunRecord,
        root: py_trees.behaviour.Behaviour,
        ticked: Ticked,
        placements: int,
        emit: Emitter,
    ) -> None:
        """The record's status and message from how the tree ended."""
        if root.status == Status.SUCCESS:
            record.status = RunStatus.SUCCEEDED.value
            record.message = placed_message(placements)
        elif ticked.stopped or root.status == Status.RUNNING:
            self._halted(record, root, ticked, emit)
        else:
            record.status = RunStatus.FAILED.value
            failed = next((s for s in skills_of(root) if s.status == Status.FAILURE), None)
            if failed is not None and failed.failure is not None:
                record.execution.failed_behaviour = failed.skill_name
                record.execution.failed_step = failed.index
                record.execution.failure_reason = failed.failure.reason.value
                record.message = (
                    f"step {failed.index} {failed.skill_name} failed: {failed.failure.message}"
                )
            else:  # pragma: no cover - a FAILURE always comes from a skill
                record.message = "the tree ended in FAILURE"

    def _halted(
        self,
        record: RunRecord,
        root: py_trees.behaviour.Behaviour,
        ticked: Ticked,
        emit: Emitter,
    ) -> None:
        """A tree stopped on request or out of simulated time: ``failed``, and halted."""
        execution = record.execution
        skills = skills_of(root)
        running = next((s for s in skills if s.status == Status.RUNNING), None)
        why = FailureReason.STOPPED if ticked.stopped else FailureReason.TIMEOUT
        where = running.name if running is not None else "between steps"
        record.status = RunStatus.FAILED.value
        execution.failure_reason = why.value
        if running is not None:
            execution.failed_behaviour = running.skill_name
            execution.failed_step = running.index
        if ticked.stopped_before is not None:
            execution.failed_step = ticked.stopped_before
            execution.failed_behaviour = skills[ticked.stopped_before - 1].skill_name
            record.message = f"stopped before step {skills[ticked.stopped_before - 1].name}"
        elif ticked.stopped:
            record.message = (
                f"stopped during step {running.name}"
                if running is not None
                else "stopped before the first tick"
            )
        else:
            record.message = (
                f"the run exceeded {self.max_sim_seconds:g} s of simulated time at {where}"
            )
        if self.memory.state.held is not None:
            record.message += f"; {self.memory.state.held} is still on the suction cup"
        root.stop(Status.INVALID)  # halt: the arm stops where it is, the vacuum stays
        emit({"type": "halted", "reason": why.value, "step": execution.failed_step})

    def _hold_to_prediction(self, record: RunRecord, emit: Emitter) -> None:
        """``succeeded`` is a promise: a ground truth unlike the prediction makes the run ``failed``."""
        validation = record.validation or {}
        predicted = validation.get("predicted_final")
        if record.status != RunStatus.SUCCEEDED.value or predicted is None:
            return
        if self.truth is None or record.final is None:
            return  # no ground truth (a real robot): the skills' own checks are all there is
        diff = final_difference(record.final, predicted)
        for cube in record.loose_cubes:
            diff.append(f"{cube.cube} ({cube.color}) is loose over {cube.where}: {cube.reason}")
        if not diff:
            return
        record.status = RunStatus.FAILED.value
        record.execution.failure_reason = FailureReason.RESULT_MISMATCH.value
        record.message = (
            "every step succeeded but the cubes did not end as the plan predicted: "
            + "; ".join(diff)
        )
        log.warning("run %d: %s", self.runs, record.message)
        emit({"type": "result_mismatch", "differences": diff})

    def _blackboard_seed(self) -> JSON:
        sm = scene_map_json(self.memory)
        s = self.memory.state
        return {
            "scene_map": sm["scene_map"],
            "plane_pos": sm["plane_pos"],
            "color_pos_dict": sm["color_pos_dict"],
            "current_color_pos": None,
            "current_color_source": None,
            "stack_target_color": None,
            "stack_pick_required": False,
            "color_order": [c.value for c in s.color_order] if s.color_order else None,
            "in_sequence": s.color_order is not None,
            "stack_index": s.stack_index,
            "stack_target_loc": s.stack_target_loc,
            "picked_up": s.held is not None,
            "pickup_history": [],
            "stack_history": [],
        }

    # --- rejected plans ---------------------------------------------------------------

    def _fill_rejected(
        self, record: RunRecord, message: str, validation: ValidationResult | None
    ) -> None:
        record.status = RunStatus.REJECTED.value
        if validation is not None and validation.refusal is not None:
            record.message = message
            return
        record.message = f"invalid plan: {message}"
        record.execution.failure_reason = FailureReason.INVALID_PLAN.value
        if validation is not None and validation.errors:
            first = validation.errors[0]
            record.execution.failed_behaviour = first.behaviour
            record.execution.failed_step = first.step

    def _rejected(
        self, record: RunRecord, message: str, validation: ValidationResult | None, run: RunStart
    ) -> RunRecord:
        self._fill_rejected(record, message, validation)
        self._fill_ground_truth(record, run.moves0)
        record.execution.wall_seconds = round(time.perf_counter() - run.wall0, 3)
        record.execution.holding = self.memory.state.held
        return record

    # --- ground truth and persistence ---------------------------------------------------

    def _gt(self) -> CellTruth | None:
        return self.truth.truth() if self.truth is not None else None

    def _gt_moves(self) -> list[JSON] | None:
        if self.truth is None:
            return None
        return [m.as_record() for m in self.truth.truth_moves()]

    def _fill_ground_truth(self, record: RunRecord, moves0: list[JSON] | None) -> None:
        """``moves``, ``final`` and ``loose_cubes`` from the cell's ground truth only.

        A cell without ground truth (a real robot) leaves ``moves`` and ``final`` null:
        what the robot's memory believes is never reported as what happened.
        """
        truth = self._gt()
        moves = self._gt_moves()
        if truth is None or moves is None or moves0 is None:
            record.set_ground_truth(moves=None, final=None, loose_cubes=[])
            return
        record.set_ground_truth(
            moves=moves_since(moves0, moves), final=truth.final(), loose_cubes=truth.loose_records()
        )

    def _persist(self) -> None:
        if self.scene_map_path is not None:
            _write_json(self.scene_map_path, self.scene_map())
        if self.history_path is not None:
            _write_json(self.history_path, self.history)


def _write_json(path: Path, data: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(path)
