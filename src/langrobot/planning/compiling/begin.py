"""Starting a task program step: what it works on is fixed, or the step is refused.

:func:`begin` is the first of the compiler's step semantics (:mod:`langrobot.planning.compiling.steps`
gives the rest): one function per kind of step, each of which checks the scene can give
the step what it asks (the colours it sorts, the cubes it moves, the cubes of a stack's
order, the removals of an unstack) and that no plate ends over its height, and returns the
:class:`~langrobot.planning.compiling.steps.Run` the options are drawn from.
"""

from __future__ import annotations

from langrobot.planning.compiling.steps import (
    Context,
    Run,
    StepRefusal,
    Unit,
    as_move,
    fixed_destination,
    is_eligible,
    matches,
    target_loc_for,
    unsettled,
)
from langrobot.planning.program import (
    MoveStep,
    RefOrder,
    ReturnStep,
    SortStep,
    StackStep,
    Target,
    UnstackStep,
)
from langrobot.planning.program.phrasing import cubes_in_words, in_words, place_in_words
from langrobot.world.effects import describe_exposed
from langrobot.world.locations import COLOR_PLATES, Plate, plate_for
from langrobot.world.scene import MAX_STACK_HEIGHT
from langrobot.world.state import WorldState

__all__ = ["begin"]


def begin(unit: Unit, world: WorldState, ctx: Context) -> Run:
    """Start a step: fix what it works on, or refuse."""
    step = unit.step
    if isinstance(step, SortStep):
        return begin_sort(unit, step, world, ctx)
    if isinstance(step, ReturnStep):
        if not ctx.labels.get(step.ref):
            raise StepRefusal(
                f"{unit.where}: there is nothing to return (the earlier step it refers to "
                "moved no cube)"
            )
        step = as_move(step)
    if isinstance(step, MoveStep):
        return begin_move(unit, step, world, ctx)
    if isinstance(step, StackStep):
        return begin_stack(unit, step, world)
    assert isinstance(step, UnstackStep)
    return begin_unstack(unit, step)


def begin_sort(unit: Unit, step: SortStep, world: WorldState, ctx: Context) -> Run:
    """A sort: its colours must be in the scene, and no plate may end over its height; it
    works on the cubes of its selection not yet settled."""
    where = unit.where
    missing = [c for c in step.cubes.colors if c not in {world.color_of(x) for x in world.cubes}]
    if missing and len(missing) == len(step.cubes.colors):
        have = sorted({world.color_of(x).value for x in world.cubes})
        raise StepRefusal(
            f"{where}: there is no {'/'.join(c.value for c in missing)} cube in the scene "
            f"(colours present: {', '.join(have) or 'none'})"
        )
    selected = {c for c in world.cubes if matches(step.cubes, c, world, ctx)}
    pending = tuple(sorted(unsettled(selected, world)))
    for plate in COLOR_PLATES:
        kept = [c for c in world.stack(plate) if c not in pending]
        coming = [c for c in pending if plate_for(world.color_of(c)) == plate]
        if len(kept) + len(coming) > MAX_STACK_HEIGHT:
            raise StepRefusal(
                f"{where}: the {plate.value} would end with {len(kept) + len(coming)} cubes; "
                f"a plate stack holds at most {MAX_STACK_HEIGHT}"
            )
    return Run(unit, pending=pending)


def begin_move(unit: Unit, step: MoveStep, world: WorldState, ctx: Context) -> Run:
    """A move (or a return, as a move): enough eligible cubes, in the order of the reference
    when it keeps one, and room on the plates they go to."""
    where = unit.where
    eligible = [c for c in sorted(world.cubes) if is_eligible(step, c, world, ctx, where)]
    wanted = len(eligible) if step.count == "all" else step.count
    if not eligible and step.count == "all" and step.cubes.ref is not None:
        named = [c for c in world.cubes if matches(step.cubes, c, world, ctx)]
        if named:  # the reference's cubes are all there already: nothing to do
            return Run(unit, pending=())
    if not eligible or len(eligible) < wanted:
        what = cubes_in_words(step.cubes)
        have = ", ".join(f"{c} at {world.location_of(c).value}" for c in eligible) or "none"
        raise StepRefusal(
            f"{where}: needs {'at least one' if step.count == 'all' else wanted} {what}"
            f" not already there, but {len(eligible)} match ({have}); "
            f"exposed cubes: {describe_exposed(world, None)}"
        )
    sequence = _bound_sequence(step, eligible, wanted, ctx)
    if step.count == "all" or step.to not in (Target.MATCHING, Target.ORIGIN):
        chosen = eligible if step.count == "all" else eligible[:wanted]
        try:
            locs = [target_loc_for(step.to, c, world, ctx, where) for c in chosen]
        except StepRefusal:
            locs = []
        if locs:
            _check_capacity(world, _incoming(world, chosen, locs), where)
    if step.count == "all":
        return Run(unit, pending=tuple(eligible), sequence=sequence)
    return Run(unit, sequence=sequence, count=wanted)


def _bound_sequence(
    step: MoveStep, eligible: list[str], wanted: int, ctx: Context
) -> tuple[str, ...] | None:
    """The cubes a reference keeps the order of (as bound, or reversed), or None."""
    if step.order == RefOrder.ANY or step.cubes.ref is None:
        return None
    bound = [c for c in ctx.labels.get(step.cubes.ref, ()) if c in eligible]
    if step.order == RefOrder.REVERSE:
        bound.reverse()
    return tuple(bound[:wanted])


def begin_stack(unit: Unit, step: StackStep, world: WorldState) -> Run:
    """A stack in a colour order: an empty plate (unless on top), room for the order, and
    enough cubes of each colour at the sources."""
    where = unit.where
    pile = world.plate_pile(step.at)
    if pile is not None and pile.cubes and not step.on_top:
        raise StepRefusal(
            f"{where}: the {step.at.value} already holds {len(pile.cubes)} cube(s) "
            f"({', '.join(world.color_of(c).value for c in pile.cubes)}, bottom -> top); "
            f"build on an empty plate, or clear the {step.at.value} first"
        )
    _check_capacity(world, {step.at: len(step.order)}, where)
    for color in sorted(set(step.order)):
        need = step.order.count(color)
        have = [
            c
            for c in world.cubes
            if world.color_of(c) == color
            and (loc := world.location_of(c)) is not None
            and loc != step.at
            and any(s.covers(loc) for s in step.sources)
        ]
        if len(have) < need:
            src = in_words((place_in_words(s) for s in step.sources), "or")
            order = in_words((c.value for c in step.order), "then")
            raise StepRefusal(
                f"{where}: stacking {order} needs {need} {color.value} "
                f"cube(s) from {src}, but only {len(have)} are there "
                f"(exposed {color.value} cubes: {describe_exposed(world, color)})"
            )
    return Run(unit, sequence=tuple(step.order))


def begin_unstack(unit: Unit, step: UnstackStep) -> Run:
    """Removals from the tops of plates: one colour for all, or one per removal."""
    plates = tuple(p for p in step.sources for _ in range(step.count))
    if step.colors and len(step.colors) not in (1, len(plates)):
        raise StepRefusal(
            f"{unit.where}: colors lists {len(step.colors)} colours for {len(plates)} removals; "
            "give one colour (for all) or one per removal"
        )
    expected = (
        tuple(step.colors[0] for _ in plates)
        if len(step.colors) == 1
        else tuple(step.colors)
        if step.colors
        else tuple(None for _ in plates)
    )
    return Run(unit, sequence=plates, expected=expected)


def _check_capacity(world: WorldState, incoming: dict[Plate, int], where: str) -> None:
    """Refuse early when a step would put more cubes on a plate than it holds."""
    for plate, n in incoming.items():
        pile = world.plate_pile(plate)
        height = len(pile.cubes) if pile else 0
        if n and height + n > MAX_STACK_HEIGHT:
            raise StepRefusal(
                f"{where}: the {plate.value} would hold {height + n} cubes ({height} now, {n} more); "
                f"a plate stack holds at most {MAX_STACK_HEIGHT}"
            )


def _incoming(world: WorldState, cubes: list[str], target_locs: list[str]) -> dict[Plate, int]:
    out: dict[Plate, int] = {}
    for cube, loc in zip(cubes, target_locs, strict=True):
        plate = fixed_destination(loc)
        if plate is not None and world.location_of(cube) != plate:
            out[plate] = out.get(plate, 0) + 1
    return out
