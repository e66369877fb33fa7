"""The task program: steps in clause order, constraints and goals; checks over the whole program."""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from langrobot.errors import choices
from langrobot.planning.program.constraints import (
    Constraint,
    CountGoal,
    OrderConstraint,
    StartsWithConstraint,
    constraint_from_dict,
    constraint_to_dict,
    describe_constraint,
)
from langrobot.planning.program.selections import MoveSet
from langrobot.planning.program.steps import (
    GroupStep,
    MoveStep,
    PlaceHeldStep,
    ReturnStep,
    SortStep,
    Step,
    describe_step,
    step_from_dict,
    step_to_dict,
)
from langrobot.planning.program.vocabulary import (
    PROGRAM_VERSION,
    HistoryLabel,
    ProgramError,
    RefOrder,
    json_field,
    object_keys,
)


@dataclass(frozen=True)
class TaskProgram:
    """What an instruction asks for: steps in clause order, and ordering constraints."""

    steps: tuple[Step, ...] = json_field(min_items=1)
    """The steps, executed in this order."""
    constraints: tuple[Constraint, ...] = ()
    """Ordering constraints over all transfers of the program."""
    goals: tuple[CountGoal, ...] = ()
    """Conditions on the final state the plan must meet (checked by the compiler)."""
    text: str | None = json_field(default=None, min_length=0)
    """The instruction the program was made from (informational)."""

    def __post_init__(self) -> None:
        check_program(self)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"version": PROGRAM_VERSION}
        if self.text is not None:
            out["text"] = self.text
        out["steps"] = [step_to_dict(s) for s in self.steps]
        if self.constraints:
            out["constraints"] = [constraint_to_dict(c) for c in self.constraints]
        if self.goals:
            out["goals"] = [g.to_dict() for g in self.goals]
        return out

    def describe(self) -> str:
        """What the program asks, one line per step, constraint and goal (for people)."""
        lines = [f"{i}. {describe_step(s)}" for i, s in enumerate(self.steps, start=1)]
        lines += [f"constraint: {describe_constraint(c)}" for c in self.constraints]
        lines += [f"goal: {g.describe()}" for g in self.goals]
        return "\n".join(lines)

    def to_json(self, indent: int | None = None) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_dict(cls, data: Any) -> TaskProgram:
        """Parse the JSON form; raises :class:`ProgramError` with an actionable message."""
        data = object_keys(data, {"version", "text", "steps", "constraints", "goals"}, "program")
        version = data.get("version", PROGRAM_VERSION)
        if version != PROGRAM_VERSION:
            raise ProgramError(
                f"program version {version!r} is not supported; use {PROGRAM_VERSION}"
            )
        steps = data.get("steps")
        if not isinstance(steps, list) or not steps:
            raise ProgramError("program: 'steps' must be a non-empty list of steps")
        constraints = data.get("constraints") or []
        if not isinstance(constraints, list):
            raise ProgramError("program: 'constraints' must be a list")
        goals = data.get("goals") or []
        if not isinstance(goals, list):
            raise ProgramError("program: 'goals' must be a list")
        text = data.get("text")
        if text is not None and not isinstance(text, str):
            raise ProgramError("program: 'text' must be a string")
        return cls(
            steps=tuple(step_from_dict(s, f"steps[{i}]") for i, s in enumerate(steps)),
            constraints=tuple(
                constraint_from_dict(c, f"constraints[{i}]") for i, c in enumerate(constraints)
            ),
            goals=tuple(CountGoal.from_dict(g, f"goals[{i}]") for i, g in enumerate(goals)),
            text=text,
        )

    @classmethod
    def from_json(cls, text: str | bytes) -> TaskProgram:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ProgramError(
                f"the task program is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
            ) from None
        return cls.from_dict(data)


def _walk(steps: tuple[Step, ...]) -> Iterator[tuple[int, Step, str]]:
    """(1-based index, step, name) for every step, sub-steps of groups after their group."""
    for i, step in enumerate(steps, start=1):
        if isinstance(step, GroupStep):
            for j, sub in enumerate(step.steps, start=1):
                yield i, sub, f"step {i}.{j} ({sub.op})"
        yield i, step, f"step {i} ({step.op})"


def check_program(program: TaskProgram) -> None:
    """Checks that need the whole program: ids unique, references bound before use.

    Raises :class:`ProgramError`. (World-dependent checks, such as whether enough
    cubes exist, are the compiler's.)
    """
    if not program.steps:
        raise ProgramError("a task program needs at least one step")
    ids: set[str] = set()
    labels: set[str] = {h.value for h in HistoryLabel}  # bound by the move history
    group_labels: set[str] = set()
    group_at = 0
    for i, step, where in _walk(program.steps):
        if isinstance(step, PlaceHeldStep) and i != 1:
            raise ProgramError(f"{where}: place_held can only be the first step")
        if i != group_at:
            group_at, group_labels = i, set()
        refs = []
        if isinstance(step, (SortStep, MoveStep)):
            refs.append(step.cubes.ref)
        if isinstance(step, ReturnStep):
            refs.append(step.ref)
        for ref in refs:
            if ref is not None and ref not in labels:
                known = choices(sorted(labels)) if labels else "none yet"
                raise ProgramError(
                    f"{where}: reference {ref!r} is not bound by an earlier step "
                    f'(give that step "bind": {ref!r}); bound labels: {known}'
                )
            if ref is not None and ref in group_labels:
                raise ProgramError(
                    f"{where}: reference {ref!r} is bound inside the same unordered group; "
                    "put the binding step before the group, or make the group ordered"
                )
        if isinstance(step, MoveStep) and step.order != RefOrder.ANY and step.cubes.ref is None:
            raise ProgramError(f"{where}: 'order' {step.order.value!r} needs cubes.ref")
        if step.id is not None:
            if step.id in ids:
                raise ProgramError(f"{where}: duplicate step id {step.id!r}")
            ids.add(step.id)
        if step.bind is not None:
            if step.bind in {h.value for h in HistoryLabel}:
                raise ProgramError(
                    f"{where}: {step.bind!r} names the move history and cannot be bound by a "
                    f"step; history labels: {choices(h.value for h in HistoryLabel)}"
                )
            labels.add(step.bind)
            parent = program.steps[i - 1]
            if isinstance(parent, GroupStep) and not parent.ordered and step is not parent:
                group_labels.add(step.bind)
    for j, c in enumerate(program.constraints, start=1):
        sets: list[MoveSet] = []
        if isinstance(c, OrderConstraint):
            sets.extend(c.groups)
        elif isinstance(c, StartsWithConstraint):
            sets.extend(c.moves)
        else:
            sets.append(c.moves)
        within = None if isinstance(c, OrderConstraint) else c.within
        for name in [m.step for m in sets] + [within]:
            if name is not None and name not in ids:
                raise ProgramError(
                    f"constraint {j} ({c.kind}): no step has id {name!r}; "
                    f"step ids: {choices(sorted(ids)) if ids else 'none (give steps an id)'}"
                )
        for m in sets:
            if m.ref is not None and m.ref not in labels:
                raise ProgramError(
                    f"constraint {j} ({c.kind}): reference {m.ref!r} is not bound by any step"
                )
