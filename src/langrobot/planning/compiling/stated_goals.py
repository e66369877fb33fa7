"""The end state that a procedural program states, when it plainly states one.

The step-by-step compiler plans ``sort``, ``stack`` and the spelt-out composites (reverse a
stack, move a whole stack keeping its order) by their own rules. Where those rules refuse,
or take more moves than needed, the goal solver plans the end state instead
(:func:`langrobot.planning.compiling.compiler.compile_program`). This module reads that end
state off the program: by colours, so that either of two cubes of one colour will do.
"""

from __future__ import annotations

from langrobot.planning.program import (
    MoveStep,
    OrderConstraint,
    ReturnStep,
    SortStep,
    StackStep,
    TaskProgram,
    UnstackStep,
)
from langrobot.planning.program.goals import (
    ContentsGoal,
    Goal,
    GoalCondition,
    OnlyColorsGoal,
    SortedGoal,
    StackGoal,
)
from langrobot.planning.program.selections import MoveSet
from langrobot.planning.program.vocabulary import Pick, RefOrder, Target
from langrobot.world.locations import Color, Plate, plate_for
from langrobot.world.state import WorldState


def goals_of(program: TaskProgram, state: WorldState) -> list[Goal] | None:
    """The end state a one-step procedural program states, when it is plainly a goal.

    ``sort`` (by colour) is "every selected cube on its own plate"; ``stack`` (not on top of
    what is there) is "the plate holds exactly this stack"; a ``move`` of all the cubes of
    some colours to a plate is "the plate holds every cube of those colours" (``count``
    per colour), and to their matching plates the sorted goal. Anything else (references, sources, constraints, several steps): None.
    """
    if program.constraints or program.goals or len(program.steps) != 1:
        return None
    step = program.steps[0]
    if isinstance(step, MoveStep):
        return _moved_all(step, state)
    if isinstance(step, SortStep):
        cubes = step.cubes
        if cubes.sources or cubes.ref is not None or cubes.unmoved:
            return None
        return [Goal((SortedGoal(colors=cubes.colors),))]
    if isinstance(step, StackStep) and not step.on_top and step.bind is None:
        return [Goal((StackGoal(step.at, tuple(c.value for c in step.order)),))]
    return None


def _moved_all(step: MoveStep, state: WorldState) -> list[Goal] | None:
    """ "Put all the red cubes on the red plate": every cube of those colours ends there.
    "Put each cube on its matching plate", "move the red cubes to their own plates": every
    cube of those colours (of every colour, when none is named) on its own plate, the
    sorted goal."""
    cubes = step.cubes
    if step.to == Target.MATCHING and step.count == "all":
        plain = not (cubes.sources or cubes.ref is not None or cubes.unmoved)
        return [Goal((SortedGoal(colors=cubes.colors),))] if plain and step.bind is None else None
    plates = {p.value: p for p in Plate}
    if step.count != "all" or not cubes.colors or step.to.value not in plates:
        return None
    if cubes.sources or cubes.ref is not None or cubes.unmoved or step.bind is not None:
        return None
    to = plates[step.to.value]
    kept = [
        state.color_of(c).value for c in state.stack(to) if state.color_of(c) not in cubes.colors
    ]
    moved = [c.color.value for c in state.cubes.values() if c.color in cubes.colors]
    return [Goal((ContentsGoal(to, tuple(kept + moved)),))]


def _plate_group(group: MoveSet) -> tuple[Plate, ...] | None:
    """The plates of an order group that says only "transfers to these plates"."""
    plain = not (group.colors or group.sources or group.step or group.ref)
    if not plain or group.pick != Pick.ALL or not group.to:
        return None
    if not all(isinstance(loc, Plate) for loc in group.to):
        return None
    return tuple(loc for loc in group.to if isinstance(loc, Plate))


def ordered_sort_goals(program: TaskProgram, state: WorldState) -> list[Goal] | None:
    """A one-step sort with "plate A first, then plate B" (one ``order`` constraint whose
    groups name only destination plates) as goal stages, one per group.

    Stage k: every sorted cube of the colours of the first k groups' plates is on its plate,
    and those plates hold no other cube but the unsorted colours they hold now (so no later
    stage needs to touch them, and nothing is parked there); the
    last stage is the whole sort. The order is then checked on the plan
    (:func:`langrobot.planning.compiling.compiler.compile_program`), and a plan that breaks it
    is refused, never returned. Anything else: None.
    """
    if program.goals or len(program.steps) != 1 or len(program.constraints) != 1:
        return None
    step, order = program.steps[0], program.constraints[0]
    if not isinstance(step, SortStep) or not isinstance(order, OrderConstraint):
        return None
    cubes = step.cubes
    if cubes.sources or cubes.ref is not None or cubes.unmoved:
        return None
    groups = [_plate_group(g) for g in order.groups]
    if any(g is None for g in groups):
        return None
    sorted_colors = cubes.colors or tuple(Color)
    stages: list[Goal] = []
    done: list[Color] = []
    conditions: list[GoalCondition] = []
    for plates in groups:
        for color in sorted_colors:
            if plate_for(color) in (plates or ()) and color not in done:
                done.append(color)
                plate = plate_for(color)
                there = {state.color_of(c) for c in state.stack(plate)}
                kept = tuple(c for c in Color if c in there and c not in sorted_colors)
                conditions.append(OnlyColorsGoal(plate, (color, *kept)))
        if done:
            stages.append(Goal((SortedGoal(colors=tuple(done)), *conditions)))
    stages.append(Goal((SortedGoal(colors=cubes.colors), *conditions)))
    return stages


def _plain_unstack(step: object, to: Target | None = None) -> Plate | None:
    """The one plate a plain ``unstack`` (any colours, to ``to`` or a random spot) takes from."""
    if not isinstance(step, UnstackStep) or step.colors or len(step.sources) != 1:
        return None
    if step.to != (to or Target.RANDOM):
        return None
    return step.sources[0]


def _colors(state: WorldState, plate: Plate) -> tuple[str, ...]:
    return tuple(state.color_of(c).value for c in state.stack(plate))


def composite_goal(program: TaskProgram, state: WorldState) -> list[Goal] | None:
    """The end state of a whole-stack composite, spelt out as the offline planner spells it:

    - reverse P: ``unstack`` all of P to random spots, ``return`` them to P in the order
      they came off: P holds its colours upside down;
    - move P's stack to Q keeping its order: ``unstack`` all but the bottom cube, the bottom
      one to Q, ``return`` the others in reverse: Q holds what it held with P's colours on
      top (bottom to top), and P is empty.

    Anything else, or a cube on the suction cup: None.
    """
    if program.constraints or program.goals or state.held is not None:
        return None
    steps = program.steps
    first = _plain_unstack(steps[0]) if steps else None
    if first is None or steps[0].bind is None:
        return None
    height = len(state.stack(first))
    last = steps[-1]
    if not isinstance(last, ReturnStep) or last.ref != steps[0].bind or last.colors:
        return None
    if len(steps) == 2 and last.order == RefOrder.AS_BOUND and last.to == Target(first.value):
        if steps[0].count != height or height < 2:
            return None
        return [Goal((StackGoal(first, _colors(state, first)[::-1]),))]
    if len(steps) == 3 and last.order == RefOrder.REVERSE:
        plates = {p.value for p in Plate}
        if last.to.value not in plates or last.to == Target(first.value):
            return None
        middle = steps[1]
        if _plain_unstack(middle, last.to) != first or not isinstance(middle, UnstackStep):
            return None
        if middle.count != 1 or steps[0].count != height - 1:
            return None
        to = Plate(last.to.value)
        cubes = _colors(state, to) + _colors(state, first)
        return [Goal((StackGoal(to, cubes), ContentsGoal(first, ())))]
    return None
