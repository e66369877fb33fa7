"""The end state that a procedural program states, when it plainly states one.

The step-by-step compiler plans ``sort``, ``stack`` and the spelt-out composites (reverse a
stack, move a whole stack keeping its order) by their own rules. Where those rules refuse,
or take more moves than needed, the goal solver plans the end state instead
(:func:`langrobot.planning.compiling.compiler.compile_program`). This module reads that end
state off the program: by colours, so that either of two cubes of one colour will do.
"""

from __future__ import annotations

from langrobot.planning.program import ReturnStep, SortStep, StackStep, TaskProgram, UnstackStep
from langrobot.planning.program.goals import ContentsGoal, Goal, SortedGoal, StackGoal
from langrobot.planning.program.vocabulary import RefOrder, Target
from langrobot.world.locations import Plate
from langrobot.world.state import WorldState


def goals_of(program: TaskProgram) -> list[Goal] | None:
    """The end state a one-step procedural program states, when it is plainly a goal.

    ``sort`` (by colour) is "every selected cube on its own plate"; ``stack`` (not on top of
    what is there) is "the plate holds exactly this stack". Anything else (references,
    sources, constraints, several steps): None.
    """
    if program.constraints or program.goals or len(program.steps) != 1:
        return None
    step = program.steps[0]
    if isinstance(step, SortStep):
        cubes = step.cubes
        if cubes.sources or cubes.ref is not None or cubes.unmoved:
            return None
        return [Goal((SortedGoal(colors=cubes.colors),))]
    if isinstance(step, StackStep) and not step.on_top and step.bind is None:
        return [Goal((StackGoal(step.at, tuple(c.value for c in step.order)),))]
    return None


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
    if len(steps) == 3 and last.order == RefOrder.REVERSE and steps[1].count == 1:
        plates = {p.value for p in Plate}
        if last.to.value not in plates or last.to == Target(first.value):
            return None
        if _plain_unstack(steps[1], last.to) != first or steps[0].count != height - 1:
            return None
        to = Plate(last.to.value)
        cubes = _colors(state, to) + _colors(state, first)
        return [Goal((StackGoal(to, cubes), ContentsGoal(first, ())))]
    return None
