"""Task programs: what an instruction asks for, not how the robot does it.

A :class:`TaskProgram` is a short list of steps (sort, move, stack, unstack,
return) and a list of ordering constraints between the cube transfers those
steps produce. It is the meeting point of the planners: the offline parser
writes programs, an LLM may write them as JSON, and the compiler
(:mod:`langrobot.planning.compiling.compiler`) turns them into skill plans on the world
model. Step order *is* clause order ("first", "then", "finally"); constraints
express everything else ("blue plane first", "right-zone cubes consecutively in
the middle", ...).

The package, one concept per module, each with its own JSON form:

- :mod:`.vocabulary`: sources, targets, orders, picks, positions (enums) and the
  JSON helpers that read them with their synonyms;
- :mod:`.selections`: :class:`CubeSet` (which cubes) and :class:`MoveSet` (which transfers);
- :mod:`.steps`: the steps;
- :mod:`.constraints`: ordering constraints and final-state goals;
- :mod:`.goals`: goal conditions (end states) for the ``goal`` step, planned by the goal
  solver (:mod:`langrobot.planning.compiling.goal_solver`);
- :mod:`.task`: :class:`TaskProgram` and the checks over a whole program;
- :mod:`.schema`: :func:`program_schema`, the JSON Schema generated from the dataclasses
  (published as docs/task-program.schema.json by scripts/export_program_schema.py).

The language is described for people in docs/task-programs.md.

References: a step with ``bind: "it"`` binds the cubes it moves, in the order it
moves them, to the label ``it``; a later :class:`CubeSet` with ``ref: "it"``
means exactly those cubes. Labels are free text chosen by the writer ("it",
"both", "them", "those cubes").
"""

from langrobot.planning.program.constraints import (
    CONSTRAINT_KINDS,
    AlternateConstraint,
    Constraint,
    ContiguousConstraint,
    CountGoal,
    OrderConstraint,
    StartsWithConstraint,
    constraint_from_dict,
    constraint_to_dict,
    describe_constraint,
)
from langrobot.planning.program.goals import (
    ColorCountGoal,
    ContentsGoal,
    Goal,
    GoalCondition,
    KeepGoal,
    OnlyColorsGoal,
    Others,
    SortedGoal,
    StackGoal,
)
from langrobot.planning.program.schema import program_schema
from langrobot.planning.program.selections import CubeSet, MoveSet
from langrobot.planning.program.steps import (
    STEP_OPS,
    GoalStep,
    GroupStep,
    MoveStep,
    PlaceHeldStep,
    ReturnStep,
    SimpleStep,
    SortStep,
    StackStep,
    Step,
    UnstackStep,
    describe_step,
    step_from_dict,
    step_to_dict,
)
from langrobot.planning.program.task import TaskProgram, check_program
from langrobot.planning.program.vocabulary import (
    PROGRAM_VERSION,
    Count,
    HistoryLabel,
    Pick,
    Position,
    ProgramError,
    RefOrder,
    Source,
    Target,
)

__all__ = [
    "ColorCountGoal",
    "ContentsGoal",
    "Goal",
    "GoalCondition",
    "GoalStep",
    "KeepGoal",
    "OnlyColorsGoal",
    "Others",
    "SortedGoal",
    "StackGoal",
    "CONSTRAINT_KINDS",
    "PROGRAM_VERSION",
    "STEP_OPS",
    "AlternateConstraint",
    "Constraint",
    "ContiguousConstraint",
    "Count",
    "CountGoal",
    "CubeSet",
    "GroupStep",
    "MoveSet",
    "MoveStep",
    "OrderConstraint",
    "Pick",
    "PlaceHeldStep",
    "Position",
    "ProgramError",
    "HistoryLabel",
    "RefOrder",
    "ReturnStep",
    "SimpleStep",
    "SortStep",
    "Source",
    "StackStep",
    "StartsWithConstraint",
    "Step",
    "Target",
    "TaskProgram",
    "UnstackStep",
    "check_program",
    "constraint_from_dict",
    "constraint_to_dict",
    "describe_constraint",
    "describe_step",
    "program_schema",
    "step_from_dict",
    "step_to_dict",
]
