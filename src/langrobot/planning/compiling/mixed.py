"""A program that mixes goal steps with procedural steps, compiled part by part.

"Clear the red plate, then put all red cubes on it": a ``goal`` step, then a ``move``. The
program is cut into parts: each goal step is one part, planned by the goal solver, and
each run of procedural steps between them is one part, compiled by the step-by-step
compiler (with its goal rescue). Each part is planned from the state the part before it
ends in, so the end state of a clause is reached before the next clause starts. The parts'
moves make one plan, which the validator checks again from the start; the program's count
goals are checked on its predicted final state.

Not yet: ordering constraints over the whole program, and references that cross a part (a
label bound in one part and used in another; the cell's move history after the first
part).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

from langrobot.planning.compiling.goal_compile import compile_goals
from langrobot.planning.compiling.result import CompileResult, build_plan
from langrobot.planning.compiling.steps import Transfer
from langrobot.planning.program import (
    GoalStep,
    GroupStep,
    HistoryLabel,
    MoveStep,
    ReturnStep,
    SortStep,
    Step,
    TaskProgram,
)
from langrobot.planning.program.history import MoveHistory
from langrobot.plans.registry import Registry, load_registry
from langrobot.plans.validator import validate_plan
from langrobot.world.state import WorldState

Compile = Callable[..., CompileResult]
"""``compile_program(program, state, registry, history=...)``."""


def _parts(steps: Sequence[Step]) -> list[tuple[int, list[Step]]]:
    """(index of the first step, the steps) per part: each goal step alone, each run of
    other steps together."""
    parts: list[tuple[int, list[Step]]] = []
    for i, step in enumerate(steps):
        if isinstance(step, GoalStep) or not parts or isinstance(parts[-1][1][-1], GoalStep):
            parts.append((i, [step]))
        else:
            parts[-1][1].append(step)
    return parts


def _labels(steps: Sequence[Step]) -> tuple[set[str], set[str]]:
    """(labels the steps bind, labels they refer to)."""
    bound: set[str] = set()
    used: set[str] = set()
    for step in steps:
        for sub in step.steps if isinstance(step, GroupStep) else (step,):
            if sub.bind:
                bound.add(sub.bind)
            if isinstance(sub, SortStep | MoveStep) and sub.cubes.ref:
                used.add(sub.cubes.ref)
            elif isinstance(sub, ReturnStep):
                used.add(sub.ref)
        if step.bind:
            bound.add(step.bind)
    return bound, used


def _crossing(parts: list[tuple[int, list[Step]]]) -> str | None:
    """Why a reference crosses a part (None when none does)."""
    history = {h.value for h in HistoryLabel}
    for k, (first, steps) in enumerate(parts):
        bound, used = _labels(steps)
        for label in sorted(used - bound):
            if label in history and k == 0:
                continue
            what = "the move history" if label in history else f"the label {label!r}"
            return (
                f"step {first + 1} refers to {what} across a goal step; a program with goal "
                "steps cannot refer back past one yet (name the cubes instead)"
            )
    return None


def _renumbered(transfers: list[Transfer], first: int, goal: bool) -> list[Transfer]:
    """A part's transfers with the program's step numbers (a part counts from 1)."""
    out = []
    for t in transfers:
        head, _, rest = t.step.partition(".")
        number = str(first + 1) if goal else str(first + int(head))
        out.append(replace(t, step=f"{number}.{rest}" if rest and not goal else number))
    return out


def _count_goals_missed(program: TaskProgram, end: WorldState) -> str | None:
    for g in program.goals:
        n = sum(1 for c in end.stack(g.at) if not g.colors or end.color_of(c) in g.colors)
        if n != g.count:
            what = f" {'/'.join(c.value for c in g.colors)}" if g.colors else ""
            return f"the {g.at.value} would end with {n}{what} cube(s), not {g.count}"
    return None


def compile_mixed(
    program: TaskProgram,
    state: WorldState,
    registry: Registry | None,
    compile_program: Compile,
    *,
    history: Sequence[Any] | MoveHistory | None = None,
) -> CompileResult:
    """Compile ``program`` (goal steps and other steps) part by part, or refuse."""
    started = time.perf_counter()
    if program.constraints:
        return CompileResult.refused(
            state,
            "ordering constraints cannot be combined with goal steps yet (state the order "
            "as the order of the steps)",
            started,
        )
    parts = _parts(program.steps)
    crossing = _crossing(parts)
    if crossing is not None:
        return CompileResult.refused(state, crossing, started)
    world = state
    transfers: list[Transfer] = []
    notes: list[str] = []
    nodes = 0
    for k, (first, steps) in enumerate(parts):
        step = steps[0]
        if isinstance(step, GoalStep):
            name = f"step {first + 1} (goal)"
            part = compile_goals([step.goal], world, registry, names=[name])
            if part.ok and part.status.value == "bounded":
                notes.append(f"{name}: the plan is bounded, not proven shortest")
        else:
            sub = TaskProgram(steps=tuple(steps), text=program.text)
            part = compile_program(sub, world, registry, history=history if k == 0 else None)
            if not part.ok and part.reason is not None and first:
                part.reason = f"from step {first + 1}: {part.reason}"
        nodes += part.nodes
        if not part.ok:
            return CompileResult.refused(state, part.reason or "refused", started, nodes)
        notes += part.notes
        transfers += _renumbered(part.transfers, first, isinstance(step, GoalStep))
        world = part.predicted
    plan = build_plan(transfers)
    verdict = validate_plan(plan, state, registry or load_registry())
    if not verdict.ok or verdict.predicted is None:
        reason = f"internal error: the plan of the parts failed validation: {verdict.message}"
        return CompileResult.refused(state, reason, started, nodes)
    if verdict.predicted.final() != world.final():
        return CompileResult.refused(
            state, "internal error: the parts and the validator disagree", started, nodes
        )
    missed = _count_goals_missed(program, verdict.predicted)
    if missed is not None:
        return CompileResult.refused(state, f"goal not met: {missed}", started, nodes)
    return CompileResult.accepted(plan, verdict.predicted, transfers, started, nodes, notes)
