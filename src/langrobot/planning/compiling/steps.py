"""What each task program step may do next: the compiler's step semantics.

A step is started with :func:`~langrobot.planning.compiling.begin.begin` (which fixes what
the step works on, or refuses), then asked repeatedly for its :func:`options` (the transfers it may
make next, each one a cube that a ``TargetedSearch`` will really select) until
:func:`done`. The search in :mod:`langrobot.planning.compiling.compiler` chooses among the
options; everything here is a pure function of the world state and the
:class:`Context` (labels, origins, cubes moved so far).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from langrobot.planning.compiling.constraints import Outline
from langrobot.planning.program import (
    CubeSet,
    MoveStep,
    ReturnStep,
    SimpleStep,
    SortStep,
    StackStep,
    Target,
    UnstackStep,
)
from langrobot.planning.program.phrasing import cubes_in_words, in_words, place_in_words
from langrobot.world.effects import (
    SEARCH_ORDER,
    SearchZone,
    describe_exposed,
    select_target,
)
from langrobot.world.locations import COLOR_PLATES, Color, Location, Plate, Zone, plate_for
from langrobot.world.state import WorldState


class StepRefusal(Exception):
    """A step cannot go on from this state; the message says why (for the refusal text)."""


@dataclass(frozen=True)
class Transfer:
    """One cube moved by the compiled plan: TargetedSearch -> PickUpCube -> PlaceCube."""

    cube: str
    """Cube id (``red-1``)."""
    color: Color
    """Its colour (the TargetedSearch ``target_color``)."""
    source: Location
    """Where it is picked."""
    zone: SearchZone | None
    """The TargetedSearch ``zone`` that selects exactly this cube; None for the cube that
    was already on the suction cup (no search, no pick: only its PlaceCube)."""
    target_loc: str
    """The PlaceCube ``target_loc``."""
    destination: Location
    """Where the world model puts it."""
    step: str
    """The program step that makes it, as people count ("3", or "3.2" inside a group)."""
    step_ids: tuple[str, ...] = ()
    """Ids of that step and of its group, for constraints."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "cube": self.cube,
            "color": self.color.value,
            "from": self.source.value,
            "zone": self.zone.value if self.zone is not None else None,
            "target_loc": self.target_loc,
            "to": self.destination.value,
            "step": self.step,
        }


@dataclass(frozen=True)
class Unit:
    """A simple step in its place in the program."""

    step: SimpleStep
    """The step."""
    name: str
    """"3" or "3.2" (1-based, as people count)."""
    step_ids: tuple[str, ...]
    """Its id and its group's id."""

    @property
    def where(self) -> str:
        s = self.step
        extra = ""
        if isinstance(s, StackStep):
            extra = f" on {place_in_words(s.at)}"
        elif isinstance(s, (MoveStep, ReturnStep, UnstackStep)):
            extra = f" to {place_in_words(s.to)}"
        return f"step {self.name} ({s.op}{extra})"


@dataclass(frozen=True)
class Context:
    """What the program has done so far, beyond the world state."""

    labels: Mapping[str, tuple[str, ...]]
    """Label -> bound cube ids, in binding order."""
    last_source: Mapping[str, Location]
    """Cube id -> where its latest transfer picked it (for ``origin``)."""
    moved: frozenset[str]
    """Every cube the program moved so far."""
    set_aside: frozenset[str] = frozenset()
    """Cubes that the latest step to move them moved more than once (set aside to reach
    another cube and put back): their latest pick-up spot is not where they were before
    that step, so ``origin`` cannot send them back."""


@dataclass(frozen=True)
class Run:
    """A started step and its progress."""

    unit: Unit
    """The step."""
    pending: tuple[str, ...] | None = None
    """Cubes it still has to move (fixed when it started), if it works on a fixed set."""
    sequence: tuple[Any, ...] | None = None
    """Ordered items, one per transfer: cube ids, stack colours or plates to unstack from."""
    count: int | None = None
    """How many cubes it moves when it takes "any n matching cubes"."""
    moved: tuple[str, ...] = ()
    """Cubes it moved so far, in order."""
    expected: tuple[Color | None, ...] = ()
    """Unstack: expected colour per removal (None: any)."""


@dataclass(frozen=True)
class Option:
    """A transfer a step may make next."""

    cube: str
    """The cube."""
    zone: SearchZone
    """The search zone that selects it."""
    target_loc: str
    """Where it goes."""


# --- helpers -----------------------------------------------------------------------

_RANK = {loc: i for i, loc in enumerate(SEARCH_ORDER)}


def search_zone_for(loc: Location) -> SearchZone:
    """The narrowest TargetedSearch zone covering a location."""
    if isinstance(loc, Zone):
        return SearchZone(loc.value)
    if loc in COLOR_PLATES:
        return SearchZone.STACK
    return SearchZone.STORAGE


def _exposed(world: WorldState) -> set[str]:
    return {cube for cube, _ in world.exposed()}


def matches(cs: CubeSet, cube: str, world: WorldState, ctx: Context) -> bool:
    loc = world.location_of(cube)
    if loc is None:
        return False
    if cs.colors and world.color_of(cube) not in cs.colors:
        return False
    if cs.sources and not any(s.covers(loc) for s in cs.sources):
        return False
    if cs.ref is not None and cube not in ctx.labels.get(cs.ref, ()):
        return False
    return not (cs.unmoved and cube in ctx.moved)


def target_loc_for(to: Target, cube: str, world: WorldState, ctx: Context, where: str) -> str:
    """The PlaceCube ``target_loc`` that sends ``cube`` to ``to``; refuses when none can."""
    if to == Target.MATCHING:
        return plate_for(world.color_of(cube)).value
    if to == Target.ORIGIN:
        origin = ctx.last_source.get(cube)
        if cube in ctx.set_aside:
            raise StepRefusal(
                f"{where}: {cube} was moved more than once by the step before (set aside "
                "and put back), so 'back where it was' does not say where it goes; name the "
                "destination (a plate, its own colour's plate, or a free spot)"
            )
        if origin is None:
            raise StepRefusal(
                f"{where}: {cube} has not been moved by this program, so it has no origin to "
                "return to; name the destination (a plate, its own colour's plate, or a free spot)"
            )
        return origin.value  # a plate, or a zone (a free spot in that zone)
    return to.value


def fixed_destination(target_loc: str) -> Plate | None:
    for plate in Plate:
        if plate.value == target_loc:
            return plate
    return None


def _fixed_location(target_loc: str) -> Location | None:
    """The location a fixed ``target_loc`` sends a cube to: a plate or a zone."""
    for zone in Zone:
        if zone.value == target_loc:
            return zone
    return fixed_destination(target_loc)


def is_eligible(step: MoveStep, cube: str, world: WorldState, ctx: Context, where: str) -> bool:
    if not matches(step.cubes, cube, world, ctx):
        return False
    try:
        dest = fixed_destination(target_loc_for(step.to, cube, world, ctx, where))
    except StepRefusal:
        return True  # it qualifies; placing it will refuse with the reason
    return dest is None or world.location_of(cube) != dest


def as_move(step: ReturnStep) -> MoveStep:
    """A return is a move of all the reference's cubes."""
    return MoveStep(
        to=step.to,
        count="all",
        cubes=CubeSet(colors=step.colors, ref=step.ref),
        order=step.order,
        id=step.id,
        bind=step.bind,
    )


def unsettled(cubes: set[str] | frozenset[str] | tuple[str, ...], world: WorldState) -> list[str]:
    """Which of a sort's cubes are not yet where the sort leaves them.

    A cube is settled when it is on its own colour's plate with no unsettled cube of the
    sort below it; a cube on its plate above an unsettled one must come off and go back.
    """
    chosen = set(cubes)
    out: list[str] = []
    for pile in world.piles:
        own = pile.location if pile.location in COLOR_PLATES else None
        ok = True
        for c in pile.cubes:
            if c not in chosen:
                continue
            if ok and own is not None and plate_for(world.color_of(c)) == own:
                continue
            ok = False
            out.append(c)
    return out


# --- options -----------------------------------------------------------------------


def done(run: Run, world: WorldState) -> bool:
    """Whether the step has nothing left to do."""
    if isinstance(run.unit.step, SortStep):
        return not unsettled(run.pending or (), world)
    if run.sequence is not None:
        return len(run.moved) >= len(run.sequence)
    if run.pending is not None:
        return not run.pending
    return run.count is not None and len(run.moved) >= run.count


def advance(run: Run, cube: str) -> Run:
    """The run after the step moved ``cube``."""
    pending = run.pending
    if pending is not None and not isinstance(run.unit.step, SortStep):
        pending = tuple(c for c in pending if c != cube)
    return replace(run, pending=pending, moved=(*run.moved, cube))


def _step_as_move(run: Run) -> MoveStep | None:
    step = run.unit.step
    if isinstance(step, ReturnStep):
        return as_move(step)
    return step if isinstance(step, MoveStep) else None


def _covered_note(world: WorldState, cube: str) -> str:
    pile = world.pile_of(cube)
    if pile is None:
        return f"{cube} is held"
    above = pile.cubes[pile.cubes.index(cube) + 1 :]
    shown = ", ".join(f"{c} ({world.color_of(c).value})" for c in above)
    return f"{cube} ({world.color_of(cube).value}) at {pile.location.value} is covered by {shown}"


def options(run: Run, world: WorldState, ctx: Context) -> list[Option]:
    """The transfers the step may make next, best first; refuses when there is none."""
    step = run.unit.step
    where = run.unit.where
    exposed = _exposed(world)
    wanted: list[tuple[str, str, int]] = []  # (cube, target_loc, priority: lower first)
    move = _step_as_move(run)
    if isinstance(step, SortStep):
        wanted = _sort_options(run, world, exposed, where)
    elif move is not None:
        if run.sequence is not None:
            cube = run.sequence[len(run.moved)]
            if cube not in exposed:
                raise StepRefusal(
                    f"{where}: in the requested order {cube} comes next, but "
                    f"{_covered_note(world, cube)}; only the top of a stack can be picked"
                )
            cands = [cube]
        elif run.pending is not None:
            cands = [c for c in run.pending if c in exposed]
            if not cands:
                notes = "; ".join(_covered_note(world, c) for c in run.pending)
                raise StepRefusal(f"{where}: no remaining cube can be picked: {notes}")
        else:
            cands = [
                c
                for c in sorted(exposed)
                if c not in run.moved and is_eligible(move, c, world, ctx, where)
            ]
            if not cands:
                what = cubes_in_words(move.cubes)
                covered = [
                    _covered_note(world, c)
                    for c in sorted(world.cubes)
                    if c not in run.moved and is_eligible(move, c, world, ctx, where)
                ]
                notes = f"; {'; '.join(covered)}" if covered else ""
                raise StepRefusal(
                    f"{where}: needs {run.count - len(run.moved)} more {what}, but none is exposed"
                    f"{notes} (exposed cubes: {describe_exposed(world, None)})"
                )
        wanted = [(c, target_loc_for(move.to, c, world, ctx, where), 0) for c in cands]
    elif isinstance(step, StackStep):
        assert run.sequence is not None
        color = run.sequence[len(run.moved)]
        cands = [
            c
            for c in sorted(exposed)
            if world.color_of(c) == color
            and c not in run.moved
            and (loc := world.location_of(c)) is not None
            and loc != step.at
            and any(s.covers(loc) for s in step.sources)
        ]
        if not cands:
            src = in_words((place_in_words(s) for s in step.sources), "or")
            raise StepRefusal(
                f"{where}: level {len(run.moved) + 1} needs a {color.value} cube from {src}, "
                f"but none is exposed there (exposed {color.value} cubes: "
                f"{describe_exposed(world, color)})"
            )
        wanted = [(c, step.at.value, 0) for c in cands]
    else:
        assert isinstance(step, UnstackStep) and run.sequence is not None
        k = len(run.moved)
        plate: Plate = run.sequence[k]
        pile = world.plate_pile(plate)
        if pile is None or not pile.cubes:
            raise StepRefusal(f"{where}: the {plate.value} is empty; there is nothing to unstack")
        top = pile.cubes[-1]
        expect = run.expected[k] if k < len(run.expected) else None
        if expect is not None and world.color_of(top) != expect:
            raise StepRefusal(
                f"{where}: the top of the {plate.value} is {world.color_of(top).value} ({top}), "
                f"not {expect.value}; only the top cube can be taken"
            )
        wanted = [(top, target_loc_for(step.to, top, world, ctx, where), 0)]
    return _targetable(wanted, world, where)


def _sort_options(
    run: Run, world: WorldState, exposed: set[str], where: str
) -> list[tuple[str, str, int]]:
    """A sort's next transfers: straight to a plate that buries nothing still to sort (first);
    a cube on its plate above one still to sort, to a free spot (it comes back later); a cube
    on another colour's plate that no direct move can free, to a free spot (last resort)."""
    todo = unsettled(run.pending or (), world)
    cands = [c for c in todo if c in exposed]
    if not cands:
        notes = "; ".join(_covered_note(world, c) for c in todo)
        raise StepRefusal(
            f"{where}: no cube left to sort can be picked: {notes}; "
            "the covering cubes are not part of this sort"
        )
    blocked_plates = {p for p in COLOR_PLATES if any(c in todo for c in world.stack(p))}
    plate_rank = {p: i for i, p in enumerate(COLOR_PLATES)}

    def hides_another(c: str, own: Plate) -> bool:
        # once a cube of this colour tops its plate, TargetedSearch(colour, stack) always
        # selects it first, so same-coloured cubes on later plates could never be picked
        color = world.color_of(c)
        return any(
            x != c
            and world.color_of(x) == color
            and (loc := world.location_of(x)) in COLOR_PLATES
            and plate_rank[loc] > plate_rank[own]
            for x in todo
        )

    out: list[tuple[str, str, int]] = []
    for c in cands:
        own = plate_for(world.color_of(c))
        loc = world.location_of(c)
        if loc == own:
            out.append((c, "random", 1))
        elif own not in blocked_plates and not hides_another(c, own):
            out.append((c, own.value, 0))
        elif loc in COLOR_PLATES:
            out.append((c, "random", 2))
    if not out:
        notes = "; ".join(
            f"{c} cannot go onto the {plate_for(world.color_of(c)).value}, which holds "
            + ", ".join(x for x in world.stack(plate_for(world.color_of(c))) if x in todo)
            for c in cands
        )
        raise StepRefusal(f"{where}: {notes}")
    return out


def _targetable(wanted: list[tuple[str, str, int]], world: WorldState, where: str) -> list[Option]:
    """Keep the candidates a TargetedSearch singles out; order them by priority, then by the
    search order."""
    allowed = {c for c, _, _ in wanted}
    target = {c: t for c, t, _ in wanted}
    priority = {c: p for c, _, p in wanted}
    out: list[Option] = []
    seen: set[str] = set()
    blocked: list[str] = []

    def rank(cube: str) -> tuple[int, int, str]:
        loc = world.location_of(cube)
        return (priority[cube], _RANK[loc] if loc is not None else 99, cube)

    for cube in sorted(allowed, key=rank):
        loc = world.location_of(cube)
        assert loc is not None
        zone = search_zone_for(loc)
        color = world.color_of(cube)
        chosen = select_target(world, color, zone)
        if chosen not in allowed and isinstance(loc, Plate):
            # the thesis's 'stack' takes the first matching plate top; the plate's own
            # name (langrobot's addition to the registry) singles this one out
            zone = SearchZone(loc.value)
            chosen = select_target(world, color, zone)
        if chosen not in allowed:
            blocked.append(
                f"{cube} cannot be singled out: TargetedSearch({color.value}, {zone.value}) "
                f"selects {chosen} at {world.location_of(chosen).value} first"
            )
            continue
        if chosen not in seen:
            seen.add(chosen)
            out.append(Option(chosen, zone, target[chosen]))
    if not out:
        raise StepRefusal(f"{where}: " + "; ".join(blocked))
    return out


def future(run: Run, world: WorldState) -> list[Outline]:
    """Transfers the step will certainly still make (fixed set, fixed destination)."""
    step = run.unit.step
    if run.pending is None or not run.pending:
        return []
    move = _step_as_move(run)
    out = []
    if isinstance(step, SortStep):
        # a surface or storage cube goes straight to its plate: source and destination are
        # certain; a cube on a colour plate may take a detour, so its source is not
        for cube in unsettled(run.pending, world):
            loc = world.location_of(cube)
            if loc is not None and loc not in COLOR_PLATES:
                color = world.color_of(cube)
                out.append(Outline(cube, color, loc, plate_for(color), run.unit.step_ids))
        return out
    for cube in run.pending:
        loc = world.location_of(cube)
        if loc is None:
            continue
        color = world.color_of(cube)
        if move is not None and move.to == Target.MATCHING:
            dest: Location | None = plate_for(color)
        elif move is not None:
            dest = _fixed_location(move.to.value)
        else:
            dest = None
        if dest is not None:
            out.append(Outline(cube, color, loc, dest, run.unit.step_ids))
    return out
