"""The task program compiler: a :class:`TaskProgram` and a world state -> a checked skill plan.

The compiler plans on the world model (:mod:`langrobot.world.effects`). It walks
the program's steps in order and, within them, searches depth-first over which
cube to move next (and over the orders of unordered groups), pruning as soon as
an ordering constraint is definitely broken. Every transfer becomes
``TargetedSearch(target_color, zone) -> PickUpCube -> PlaceCube(target_loc)``
after one ``ScanSearchArea``; the zone is the narrowest one that makes the
selection rule pick exactly the intended cube (checked with ``select_target``).
The finished plan is run through :func:`validate_plan`; a plan that does not
validate is never returned.

The result is deterministic (same program and state -> same plan). A program
that cannot be compiled gives a refusal whose reason names the step or the
constraint and what would be allowed, so that a person or an LLM can fix it.

**A cube already on the suction cup** (a stop left it there) is put down first:
the plan starts ``ScanSearchArea -> PlaceCube(target_loc)``, with no search or
pick for it. A leading ``place_held`` step says where; without one, the compiler
tries back where it was picked up, the plate of its colour, every plate and
every zone, compiles the rest of the program after each, and keeps the shortest
plan (ties: that order). A sort thus starts by putting the held cube on its
plate. Putting it down anywhere but where it came from is a transfer like any
other for the ordering constraints.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from langrobot.errors import PlanningError
from langrobot.planning.compiling.constraints import ConstraintChecker
from langrobot.planning.compiling.goal_compile import compile_goals
from langrobot.planning.compiling.mixed import compile_mixed
from langrobot.planning.compiling.result import CompileResult, build_plan
from langrobot.planning.compiling.search import Budget, Node, Search, program_items
from langrobot.planning.compiling.stated_goals import (
    composite_goal,
    goals_of,
    ordered_sort_goals,
)
from langrobot.planning.compiling.steps import (
    Context,
    StepRefusal,
    Transfer,
    target_loc_for,
)
from langrobot.planning.program import (
    AlternateConstraint,
    GoalStep,
    GroupStep,
    HistoryLabel,
    MoveStep,
    OrderConstraint,
    PlaceHeldStep,
    ProgramError,
    ReturnStep,
    SortStep,
    StartsWithConstraint,
    Target,
    TaskProgram,
)
from langrobot.planning.program.goals import Goal
from langrobot.planning.program.history import MoveHistory, read_history
from langrobot.plans.registry import Registry, load_registry
from langrobot.plans.validator import validate_plan
from langrobot.world.effects import SkillFailure, place
from langrobot.world.locations import Plate, Zone, plate_for
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_MAX_NODES",
    "CompileResult",
    "Transfer",
    "build_plan",
    "compile_json",
    "compile_program",
]

DEFAULT_MAX_NODES = 5_000
"""How many partial plans the search may try in all before it gives up (a refusal)."""


def _history_refs(program: TaskProgram) -> set[str]:
    """The history labels (``last_move``, ``last_instruction``) the program refers to."""
    refs: list[str | None] = []
    for step in program.steps:
        for sub in step.steps if isinstance(step, GroupStep) else (step,):
            if isinstance(sub, SortStep | MoveStep):
                refs.append(sub.cubes.ref)
            elif isinstance(sub, ReturnStep):
                refs.append(sub.ref)
    for c in program.constraints:
        if isinstance(c, OrderConstraint):
            refs.extend(m.ref for m in c.groups)
        elif isinstance(c, StartsWithConstraint):
            refs.extend(m.ref for m in c.moves)
        else:
            refs.append(c.moves.ref)
    names = {h.value for h in HistoryLabel}
    return {r for r in refs if r in names}


def _budget_reason(max_nodes: int, search: Search) -> str:
    why = " (the constraints may contradict each other)" if search.constrained else ""
    best = f"; the furthest attempt failed with: {search.best[1]}" if search.best else ""
    return f"no plan found within {max_nodes} search steps{why}{best}"


@dataclass(frozen=True)
class _Start:
    """Where the search starts: the world, and the held cube's transfer if one was put down."""

    world: WorldState
    ctx: Context
    held: Transfer | None = None
    """The PlaceCube of the cube that was on the cup (None: the tool was empty)."""
    counts: bool = False
    """Whether ``held`` is a transfer for the constraints (it is not when put back where it
    was picked up)."""


def _held_starts(
    program: TaskProgram, state: WorldState, base: Context
) -> tuple[list[_Start], list[str]]:
    """The ways to put the held cube down first, in the order they are preferred."""
    held = state.held
    assert held is not None
    lead = program.steps[0] if isinstance(program.steps[0], PlaceHeldStep) else None
    origin = state.held_from
    color = state.color_of(held)
    ctx0 = replace(base, last_source={**base.last_source, **({held: origin} if origin else {})})
    if lead is not None:
        try:
            targets = [target_loc_for(lead.to, held, state, ctx0, "step 1 (place_held)")]
        except StepRefusal as exc:
            return [], [str(exc)]
    else:
        targets = [origin.value] if origin else []
        targets += [plate_for(color).value, *(p.value for p in Plate), *(z.value for z in Zone)]
        targets = list(dict.fromkeys(targets))
    starts: list[_Start] = []
    reasons: list[str] = []
    for target in targets:
        world = state.copy()
        world.selected = None
        try:
            dest = place(world, target)
        except SkillFailure as exc:
            reasons.append(f"the held {held} cannot be put on {target}: {exc}")
            continue
        transfer = Transfer(
            cube=held,
            color=color,
            source=origin or dest.location,
            zone=None,
            target_loc=target,
            destination=dest.location,
            step="1" if lead is not None else "0",
            step_ids=(lead.id,) if lead is not None and lead.id else (),
        )
        counts = dest.location != origin
        labels = {lead.bind: (held,)} if lead is not None and lead.bind else {}
        ctx = Context(
            labels={**base.labels, **labels},
            last_source={**base.last_source, held: transfer.source},
            moved=frozenset({held}) if counts else frozenset(),
        )
        starts.append(_Start(world, ctx, transfer, counts))
    return starts, reasons


def compile_program(
    program: TaskProgram,
    state: WorldState,
    registry: Registry | None = None,
    *,
    max_nodes: int = DEFAULT_MAX_NODES,
    history: Sequence[Any] | MoveHistory | None = None,
) -> CompileResult:
    """Compile a task program on ``state`` (not changed) into a validated plan, or refuse.

    A one-step ``sort`` or ``stack`` program that the procedural search refuses (a plate
    already occupied, a cube under another, a cube lying on a plate) is planned once more
    as the goal it states, by the goal solver; its plan is returned when that succeeds.
    A whole-stack composite (reverse a stack, move it keeping its order) is always planned
    as its goal too, and the goal's plan is taken when the procedural one is refused or
    longer (:mod:`langrobot.planning.compiling.stated_goals`).
    """
    result = _compile_procedural(program, state, registry, max_nodes=max_nodes, history=history)
    composite = composite_goal(program, state)
    if result.ok and composite is None:
        return result
    if not result.ok and state.held is None:
        ordered = ordered_sort_goals(program, state)
        if ordered is not None:
            return _ordered_rescue(program, ordered, state, registry, result)
    goals = composite or goals_of(program, state)
    if goals is None or state.held is not None:
        return result  # a cube on the tool: the step-by-step compiler's answer stands
    rescued = compile_goals(goals, state, registry)
    if not rescued.ok or not rescued.transfers:
        return result  # nothing to do is no answer to "sort the yellow cubes"
    if result.ok:
        if len(rescued.transfers) >= len(result.transfers):
            return result
        rescued.notes.insert(
            0,
            f"planned as a goal: {len(rescued.transfers)} moves where the step-by-step "
            f"compiler took {len(result.transfers)}",
        )
        return rescued
    rescued.notes.insert(0, f"planned as a goal; the step-by-step compiler said: {result.reason}")
    log.info("program planned as a goal after a refusal: %s", result.reason)
    return rescued


def _ordered_rescue(
    program: TaskProgram,
    stages: list[Goal],
    state: WorldState,
    registry: Registry | None,
    refused: CompileResult,
) -> CompileResult:
    """A refused sort with a plate order, planned as goal stages that keep the order; the
    plan is checked against the order and refused when it breaks it (the order is never
    dropped). The notes say what the order costs against the unordered optimum."""
    planned = compile_goals(stages, state, registry)
    if not planned.ok or not planned.transfers:
        return refused
    broken = ConstraintChecker(program.constraints).final(planned.transfers, {})
    if broken is not None:
        log.info("the goal plan breaks the stated order: %s", broken.message)
        return refused
    free = compile_goals(stages[-1:], state, registry)
    if free.ok and len(free.transfers) < len(planned.transfers):
        extra = len(planned.transfers) - len(free.transfers)
        planned.notes.insert(
            0,
            f"the order costs {extra} move(s) over the optimum "
            f"({len(planned.transfers)} against {len(free.transfers)})",
        )
    else:
        planned.notes.insert(0, "the order costs no move over the optimum")
    planned.notes.insert(0, f"planned as a goal; the step-by-step compiler said: {refused.reason}")
    return planned


def _compile_procedural(
    program: TaskProgram,
    state: WorldState,
    registry: Registry | None = None,
    *,
    max_nodes: int = DEFAULT_MAX_NODES,
    history: Sequence[Any] | MoveHistory | None = None,
) -> CompileResult:
    """The step-by-step compiler (everything but the goal rescue of :func:`compile_program`).

    ``history`` is the cell's move history (``InstructionPlanner.plan``): it binds the
    labels ``last_move`` and ``last_instruction`` and gives the cubes it moved their
    ``origin``. A cube on the suction cup (``state.held``) is put down first (module
    docstring).
    """
    started = time.perf_counter()
    if any(isinstance(step, GoalStep) for step in program.steps):
        if all(isinstance(step, GoalStep) for step in program.steps):
            return _compile_goals(program, state, registry, started)
        return compile_mixed(program, state, registry, compile_program, history=history)
    try:
        past = history if isinstance(history, MoveHistory) else read_history(history)
        used = _history_refs(program)
        for label in used:
            if not past.labels.get(label):
                raise PlanningError(
                    f"the program refers to {label!r}, the move history, but no earlier "
                    "instruction on this cell moved a cube"
                )
            past.check_against(state, label)
        for step in program.steps:
            if isinstance(step, ReturnStep) and step.to == Target.ORIGIN and step.ref in used:
                again = [c for c in past.labels.get(step.ref, ()) if c in past.set_aside]
                if again:
                    raise PlanningError(
                        f"{', '.join(again)} {'was' if len(again) == 1 else 'were'} moved more "
                        "than once by the last instruction (set aside and put back), so "
                        "returning each cube to where it came from would not restore that "
                        "layout; say where the cubes go"
                    )
    except PlanningError as exc:
        return CompileResult.refused(state, str(exc), started, 0)
    base = Context(
        labels={k: v for k, v in past.labels.items() if k in used},
        last_source=dict(past.origins),
        moved=frozenset(),
        set_aside=past.set_aside,
    )
    if state.held is None:
        if isinstance(program.steps[0], PlaceHeldStep):
            return CompileResult.refused(
                state,
                "step 1 (place_held): the tool holds no cube; "
                "name the cube to move instead (a move step)",
                started,
                0,
            )
        world = state.copy()
        world.selected = None
        return _compile(program, state, registry, max_nodes, started, _Start(world, base))
    if state.pile_of(state.held) is not None:
        return CompileResult.refused(
            state,
            f"the world state is inconsistent: {state.held} is on the tool and also in a pile",
            started,
            0,
        )
    starts, reasons = _held_starts(program, state, base)
    best: CompileResult | None = None
    nodes = 0
    for start in starts:
        result = _compile(program, state, registry, max_nodes, started, start)
        nodes += result.nodes
        if not result.ok:
            reasons.append(
                f"with {start.held.cube} put on {start.held.target_loc}: {result.reason}"
            )
            continue
        if best is None or len(result.plan["children"]) < len(best.plan["children"]):
            best = result
    if best is not None:
        best.nodes = nodes
        best.seconds = time.perf_counter() - started
        return best
    first = reasons[0] if reasons else "no place to put it"
    return CompileResult.refused(
        state,
        f"the tool holds {state.held}, and it cannot be put down first: {first}",
        started,
        nodes,
    )


def _compile_goals(
    program: TaskProgram, state: WorldState, registry: Registry | None, started: float
) -> CompileResult:
    """A program of goal steps: the goal solver plans each from where the one before ends."""
    if program.constraints or program.goals:
        what = "ordering constraints" if program.constraints else "count goals"
        return CompileResult.refused(
            state,
            f"{what} cannot be combined with goal steps yet (state the whole end state as "
            "goal conditions)",
            started,
            0,
        )
    goals = [s.goal for s in program.steps if isinstance(s, GoalStep)]
    names = [f"step {i} (goal)" for i in range(1, len(goals) + 1)]
    return compile_goals(goals, state, registry, names=names)


def _compile(
    program: TaskProgram,
    state: WorldState,
    registry: Registry | None,
    max_nodes: int,
    started: float,
    begin_at: _Start,
) -> CompileResult:
    """The search from one start, then the plan, validated on ``state``."""
    alternates = [c for c in program.constraints if isinstance(c, AlternateConstraint)]
    soft = any(not c.strict for c in alternates)
    held = begin_at.held
    start = Node(
        world=begin_at.world,
        transfers=(held,) if held is not None and begin_at.counts else (),
        ctx=begin_at.ctx,
        items=program_items(program),
    )
    nodes = 0
    if program.constraints:
        # first without the constraints: a program the world cannot do at all is refused
        # with the world's reason, without searching every order the constraints allow
        relaxed = Search(program, ConstraintChecker(()), max_nodes)
        try:
            feasible = relaxed.dfs(start)
        except Budget:
            return CompileResult.refused(
                state, _budget_reason(max_nodes, relaxed), started, relaxed.nodes
            )
        nodes += relaxed.nodes
        if feasible is None:
            return CompileResult.refused(state, relaxed.reason(), started, nodes)
    found: Node | None = None
    search: Search | None = None
    # a non-strict alternation is relaxed step by step: fewest repeats first
    for repeats in range(0, 13 if soft else 1):
        checker = ConstraintChecker(program.constraints, alternate_repeats=repeats)
        search = Search(program, checker, max_nodes - nodes, alternate=bool(alternates))
        try:
            found = search.dfs(start)
        except Budget:
            return CompileResult.refused(
                state, _budget_reason(max_nodes, search), started, nodes + search.nodes
            )
        nodes += search.nodes
        if found is not None or not soft:
            break
        if search.best and "alternate" not in search.best[1]:
            break  # the failure is not the alternation's: relaxing it will not help
    if found is None:
        assert search is not None
        return CompileResult.refused(state, search.reason(), started, nodes)
    transfers = list(found.transfers)
    if held is not None and not begin_at.counts:
        transfers.insert(0, held)
    plan = build_plan(transfers)
    verdict = validate_plan(plan, state, registry or load_registry())
    if not verdict.ok or verdict.predicted is None:
        log.error("compiled plan failed validation: %s", verdict.message)
        return CompileResult.refused(
            state,
            f"internal error: the compiled plan failed validation: {verdict.message}",
            started,
            nodes,
        )
    if verdict.predicted.final() != found.world.final():  # pragma: no cover - defensive
        log.error("compiler and validator disagree on the final state")
        return CompileResult.refused(
            state, "internal error: compiler and validator disagree", started, nodes
        )
    return CompileResult.accepted(plan, verdict.predicted, transfers, started, nodes)


def compile_json(
    data: str | bytes | dict[str, Any],
    state: WorldState,
    registry: Registry | None = None,
    *,
    max_nodes: int = DEFAULT_MAX_NODES,
    history: Sequence[Any] | MoveHistory | None = None,
) -> CompileResult:
    """Parse a task program's JSON (text or dict) and compile it; a malformed program is a refusal.

    This is the entry point for programs written by an LLM: it never raises on bad
    input, and the refusal reason says what was wrong and what is allowed.
    """
    started = time.perf_counter()
    try:
        program = (
            TaskProgram.from_dict(data) if isinstance(data, dict) else TaskProgram.from_json(data)
        )
    except ProgramError as exc:
        return CompileResult.refused(state, f"invalid task program: {exc}", started, 0)
    return compile_program(program, state, registry, max_nodes=max_nodes, history=history)
