"""A goal -> a checked skill plan: solve it, write the moves as skills, validate the plan.

The solver (:mod:`langrobot.planning.compiling.goal_solver`) gives moves between the model's places
by label. This module replays them on a copy of the world state with the world model's
own effects, choosing for each move the cube and the ``TargetedSearch`` zone that the
selection rule really picks, and for each set-aside move a free surface zone (one with
no exposed cube of the same colour first, so that a later search cannot take the wrong
cube). The plan is then validated (:func:`langrobot.plans.validator.validate_plan`), and
the validator's predicted state must meet the goal; otherwise nothing is returned but a
refusal.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from langrobot.planning.compiling.goal_model import GoalModel, PlaceKind, build_model
from langrobot.planning.compiling.goal_solver import (
    DEFAULT_MAX_NODES,
    SolveResult,
    SolveStatus,
    solve,
)
from langrobot.planning.compiling.result import CompileResult, build_plan
from langrobot.planning.compiling.steps import Transfer
from langrobot.planning.program.goals import Goal, GoalOrder, KeepGoal, PlaceCondition
from langrobot.plans.registry import Registry, load_registry
from langrobot.plans.validator import validate_plan
from langrobot.world.effects import SearchZone, SkillFailure, pick, place, select_target
from langrobot.world.effects import targeted_search as search
from langrobot.world.locations import Location, Plate, Zone
from langrobot.world.state import WorldState


@dataclass
class GoalResult(CompileResult):
    """A compiled goal: the plan and prediction, and how good the plan is."""

    status: SolveStatus = SolveStatus.REFUSED
    """``optimal``, ``bounded`` or ``refused``."""
    bound: int = 0
    """A proven lower bound on the number of moves."""

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        out.update(status=self.status.value, bound=self.bound, moves=len(self.transfers))
        return out


class _WriteError(Exception):
    """A solver move cannot be written as skills on this world (the message says why)."""


def goal_met(goal: Goal, start: WorldState, end: WorldState) -> str | None:
    """Why ``end`` does not meet ``goal`` (reached from ``start``), or None when it does."""
    model = build_model(goal, start)
    probe = build_model(goal, end)
    if probe.held is not None:
        return f"{end.held} is still on the suction cup"
    if not model.is_goal(probe.start):
        return f"the final state does not meet the goal ({goal.describe()})"
    moved = {m.cube for m in end.moves[len(start.moves) :]}
    for c in goal.conditions:
        if not isinstance(c, KeepGoal):
            continue
        for cube in c.cubes:
            if cube in moved:
                return f"{cube} was to be kept, but it moved"
        for loc in c.places:
            if start.stack(loc) != end.stack(loc):
                return f"{loc.value} was to be kept, but it changed"
    return None


def _pick_spot(
    model: GoalModel, world: WorldState, index: int, label: str
) -> tuple[str, Zone, str | None]:
    """(cube, zone, None): the cube with this label at the place and the zone whose search
    selects it; or (cube, zone, blocker) when the search there takes ``blocker`` first."""
    color = model.colors[label]
    blocked: tuple[str, Zone, str] | None = None
    for zone in model.places[index].zones:
        here = [c for c, p in world.exposed() if p.location == zone]
        mine = [c for c in here if model.label_of[c] == label]
        if not mine:
            continue
        chosen = select_target(world, color, SearchZone(zone.value))
        if model.label_of[chosen] == label:
            return chosen, zone, None
        blocked = blocked or (mine[0], zone, chosen)
    if blocked is None:
        raise _WriteError(f"no {label} cube is exposed at {model.places[index].name}")
    return blocked


def _transfer(world: WorldState, cube: str, source: Location, dest: Location) -> Transfer:
    zone = SearchZone(source.value)
    return Transfer(cube, world.color_of(cube), source, zone, dest.value, dest, step="1")


def _clear_the_way(model: GoalModel, world: WorldState, blocker: str, zone: Zone) -> Transfer:
    """Move ``blocker`` (a same-coloured cube the search would take first) to another free
    zone, so that the next search in ``zone`` selects the intended cube. Only a cube the
    goal does not name, lying in a free zone, is moved so."""
    place_index = model.index_of(zone)
    if model.places[place_index].kind != PlaceKind.BUFFER or model.label_of[blocker] != (
        world.color_of(blocker).value
    ):
        raise _WriteError(
            f"a cube in the {zone.value} zone cannot be singled out: the search selects "
            f"{blocker} there first"
        )
    search(world, world.color_of(blocker), SearchZone(zone.value))
    pick(world)
    others = [z for z in model.places[place_index].zones if z != zone]
    for dest in sorted(others, key=lambda z: len(world.stack(z))):
        try:
            place(world, dest.value)
        except SkillFailure:
            continue
        return _transfer(world, blocker, zone, dest)
    raise _WriteError(f"no free zone is left to move {blocker} out of the way")


def _set_aside(model: GoalModel, world: WorldState, index: int, color: str) -> Zone:
    """Put the held cube in a free zone of the buffer; returns the zone."""
    zones = model.places[index].zones

    def rank(zone: Zone) -> tuple[int, int, int]:
        same = any(p.location == zone and world.color_of(c) == color for c, p in world.exposed())
        return (int(same), len(world.stack(zone)), zones.index(zone))

    for zone in sorted(zones, key=rank):
        try:
            place(world, zone.value)
        except SkillFailure:
            continue
        return zone
    raise _WriteError("no free spot is left in any free surface zone")


def write_moves(
    model: GoalModel, moves: tuple, state: WorldState
) -> tuple[list[Transfer], WorldState]:
    """Replay the solver's moves on a copy of ``state``; the transfers and the end state."""
    world = state.copy()
    world.selected = None
    out: list[Transfer] = []
    for label, src, dst in moves:
        if src == -1:
            cube, source, zone = world.held, world.held_from, None
        else:
            where = model.places[src]
            if where.kind == PlaceKind.PLATE:
                assert isinstance(where.location, Plate)
                cube = world.stack(where.location)[-1]
                source, zone = where.location, SearchZone(where.location.value)
            else:
                cube, z, blocker = _pick_spot(model, world, src, label)
                if blocker is not None:
                    out.append(_clear_the_way(model, world, blocker, z))
                source, zone = z, SearchZone(z.value)
            search(world, world.color_of(cube), zone)
            pick(world)
        assert cube is not None and source is not None
        target = model.places[dst]
        if target.kind == PlaceKind.BUFFER:
            dest = _set_aside(model, world, dst, model.colors[label])
        else:
            assert target.location is not None
            dest = target.location
            place(world, dest.value)
        out.append(Transfer(cube, world.color_of(cube), source, zone, dest.value, dest, step="1"))
    return out, world


_ORDER_KEPT = {
    GoalOrder.ANY: "in any order: the solver chose the order",
    GoalOrder.ONE_AT_A_TIME: (
        "one at a time: each cube is searched, picked and placed on its own, as the single "
        "arm always moves; the order costs no move"
    ),
}
"""The note for an order that every plan keeps."""


def _top_first(
    goal: Goal, world: WorldState, max_nodes: int
) -> tuple[list[Transfer], WorldState, SolveResult, str] | str:
    """ "Top cube first": the first move takes the top cube of the plate the goal's first
    condition names, and the rest is a shortest plan from there; of every place that top
    cube may go to first, the one with the fewest moves in all. (transfers, the end state,
    the solver's answer for the rest, the note of what the order costs), or why not."""
    first = goal.conditions[0]
    plate = first.at if isinstance(first, PlaceCondition) else None
    if not isinstance(plate, Plate) or not world.stack(plate):
        what = plate.value if plate is not None else "the goal"
        return f"'top cube first': {what} has no stack whose top could go first"
    if world.held is not None:
        return f"'top cube first': the tool holds {world.held}, which must be put down first"
    free = solve(goal, world, max_nodes=max_nodes)
    model = build_model(goal, world)
    top = world.stack(plate)[-1]
    color = world.color_of(top)
    best: tuple[list[Transfer], WorldState, SolveResult] | None = None
    for j, spot in enumerate(model.places):
        if spot.location == plate or not spot.receives:
            continue
        after = world.copy()
        after.selected = None
        search(after, color, SearchZone(plate.value))
        pick(after)
        try:
            if spot.kind == PlaceKind.BUFFER:
                dest: Location = _set_aside(model, after, j, color.value)
            else:
                assert spot.location is not None
                dest = spot.location
                place(after, dest.value)
            rest = solve(goal, after, max_nodes=max_nodes)
            if not rest.ok or rest.model is None:
                continue
            more, end = write_moves(rest.model, rest.moves, after)
        except (_WriteError, SkillFailure):
            continue
        moved = Transfer(top, color, plate, SearchZone(plate.value), dest.value, dest, step="1")
        if best is None or len(more) + 1 < len(best[0]):
            best = ([moved, *more], end, rest)
    if best is None:
        return f"'top cube first': no plan that starts with the top of the {plate.value} meets the goal"
    transfers, end, rest = best
    optimum = len(free.moves) if free.ok else None
    if optimum is not None and optimum < len(transfers):
        said = (
            f"top cube first: the order costs {len(transfers) - optimum} move(s) over the "
            f"optimum ({len(transfers)} against {optimum})"
        )
    else:
        said = "top cube first: the order costs no move over the optimum"
    return transfers, end, rest, said


def compile_goal(
    goal: Goal,
    state: WorldState,
    registry: Registry | None = None,
    *,
    max_nodes: int = DEFAULT_MAX_NODES,
) -> GoalResult:
    """Plan ``goal`` from ``state`` (not changed) into a validated skill plan, or refuse."""
    return compile_goals([goal], state, registry, max_nodes=max_nodes)


def _replay(state: WorldState, transfers: list[Transfer]) -> WorldState:
    world = state.copy()
    world.selected = None
    for t in transfers:
        if t.zone is not None:
            search(world, t.color, t.zone)
            pick(world)
        place(world, t.target_loc)
    return world


def compile_goals(
    goals: list[Goal],
    state: WorldState,
    registry: Registry | None = None,
    *,
    max_nodes: int = DEFAULT_MAX_NODES,
    names: list[str] | None = None,
) -> GoalResult:
    """Reach the goals one after the other (the end state of the first before the second),
    each by a shortest plan from where the one before ended; one validated plan, or refuse.

    The result is ``optimal`` only when every stage is; ``bound`` is the sum of the stages'
    bounds. ``names`` ("step 2 (goal)") prefix a stage's refusal reason.
    """
    started = time.perf_counter()
    world = state.copy()
    world.selected = None
    transfers: list[Transfer] = []
    status, bound, nodes, notes = SolveStatus.OPTIMAL, 0, 0, []
    stages: list[tuple[Goal, int, int]] = []
    for k, goal in enumerate(goals):
        where = f"{names[k]}: " if names else ""
        if goal.order == GoalOrder.TOP_FIRST:
            first = _top_first(goal, world, max_nodes)
            if isinstance(first, str):
                return GoalResult.refused(state, where + first, started, nodes)
            more, world, solved, said = first
            notes.append(where + said)
        else:
            solved = solve(goal, world, max_nodes=max_nodes)
            nodes += solved.nodes
            if not solved.ok or solved.model is None:
                reason = where + (solved.reason or "refused")
                return GoalResult.refused(state, reason, started, nodes)
            try:
                more, world = write_moves(solved.model, solved.moves, world)
            except (_WriteError, SkillFailure) as exc:
                reason = f"{where}the plan cannot be written as skills: {exc}"
                return GoalResult.refused(state, reason, started, nodes)
            if goal.order is not None:
                notes.append(where + _ORDER_KEPT[goal.order])
        if len(more) > len(solved.moves) + (goal.order == GoalOrder.TOP_FIRST):
            status = SolveStatus.BOUNDED
            notes.append(
                f"{where}{len(more) - len(solved.moves)} move(s) added so that a search "
                "singles out the intended cube"
            )
        stages.append((goal, len(transfers), len(transfers) + len(more)))
        transfers += more
        bound += solved.bound + (goal.order == GoalOrder.TOP_FIRST)
        notes += [where + n for n in solved.notes]
        if solved.status == SolveStatus.BOUNDED:
            status = SolveStatus.BOUNDED
    plan = build_plan(transfers)
    verdict = validate_plan(plan, state, registry or load_registry())
    if not verdict.ok or verdict.predicted is None:
        reason = f"internal error: the goal plan failed validation: {verdict.message}"
        return GoalResult.refused(state, reason, started, nodes)
    # each stage's goal holds where that stage ends, replayed from the start
    for goal, begin, end in stages:
        miss = goal_met(goal, _replay(state, transfers[:begin]), _replay(state, transfers[:end]))
        if miss is not None:
            return GoalResult.refused(
                state, f"internal error: the plan misses the goal: {miss}", started
            )
    if verdict.predicted.final() != world.final():
        return GoalResult.refused(
            state, "internal error: the validator and the solver disagree", started
        )
    return GoalResult.accepted(
        plan, verdict.predicted, transfers, started, nodes, notes, status=status, bound=bound
    )
