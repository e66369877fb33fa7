"""The goal solver: the shortest sequence of cube moves that reaches a :class:`Goal`.

Exact search first: A* over the abstract states of :mod:`langrobot.planning.compiling.goal_model`
with an admissible bound (cubes that must leave their place, positions still to fill, and
cubes that must move twice because they are needed on the very plate they have to leave).
A* with an admissible bound returns a shortest plan; a plan found so is ``optimal``.

The search has a budget (:data:`DEFAULT_MAX_NODES` expanded states, deterministic: no
clock). Past it, the solver falls back to the classic near-optimal rule for blocks
worlds: put a cube on its final place when one can take it; otherwise set aside (to a
free zone) the misplaced clear cube after whose removal the bound is lowest, i.e. the one
that frees most. Such a plan is ``bounded``: its record gives the lower bound A* had proved,
so that ``len(moves) / bound`` bounds how far from the optimum it can be.

An unreachable goal is refused before any search when a count shows it (more cubes of a
colour than the cell has, more cubes than a plate holds, a cube needed in two places, a
kept cube that would have to move), and otherwise when the search has tried every state.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections import Counter
from dataclasses import dataclass, field
from enum import StrEnum

from langrobot.planning.compiling.goal_model import GoalModel, Move, PlaceKind, State, build_model
from langrobot.planning.program.goals import (
    ColorCountGoal,
    ContentsGoal,
    Goal,
    KeepGoal,
    OnlyColorsGoal,
    PlaceCondition,
    SortedGoal,
    StackGoal,
    is_cube_id,
    item_color,
)
from langrobot.world.locations import Color, Plate
from langrobot.world.scene import MAX_CUBES_PER_ZONE, MAX_STACK_HEIGHT
from langrobot.world.state import WorldState

DEFAULT_MAX_NODES = 2_000
"""States the exact search may expand before the fallback takes over (about 60 ms at most
on the benchmark machine; see docs/goals.md)."""
_MAX_FALLBACK_MOVES = 60
_INF = 1 << 60


class SolveStatus(StrEnum):
    """How good the returned plan is."""

    OPTIMAL = "optimal"
    """Exact search: no shorter plan exists."""
    BOUNDED = "bounded"
    """The fallback's plan; ``bound`` is a proven lower bound on the optimum."""
    REFUSED = "refused"
    """No plan: ``reason`` says why."""


@dataclass
class SolveResult:
    """The solver's answer."""

    status: SolveStatus
    moves: tuple[Move, ...] = ()
    """(label, from place, to place), place indices of :attr:`model`."""
    model: GoalModel | None = None
    bound: int = 0
    """A lower bound on the optimum number of moves (equal to ``len(moves)`` when optimal)."""
    reason: str | None = None
    nodes: int = 0
    """States the exact search expanded."""
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status != SolveStatus.REFUSED


# --- reachability by counting -----------------------------------------------------------------


def _demand(c: object) -> tuple[Counter[Color], int, list[str]]:
    """(cubes per colour, cubes in all, cube ids) a place condition requires."""
    if isinstance(c, StackGoal | ContentsGoal):
        return (
            Counter(item_color(i) for i in c.cubes),
            len(c.cubes),
            [i for i in c.cubes if is_cube_id(i)],
        )
    if isinstance(c, ColorCountGoal):
        return (Counter({c.color: c.count}) if c.color else Counter()), c.count, []
    if isinstance(c, OnlyColorsGoal):
        return Counter(), 1 if c.at_least_one else 0, []
    return Counter(), 0, []


def unreachable(goal: Goal, world: WorldState) -> str | None:
    """Why the goal cannot be reached, when counting shows it; else None."""
    have = Counter(cube.color for cube in world.cubes.values())
    for c in goal.conditions:
        named = c.cubes if isinstance(c, StackGoal | ContentsGoal | SortedGoal | KeepGoal) else ()
        for cid in named:
            if is_cube_id(cid) and cid not in world.cubes:
                known = ", ".join(sorted(world.cubes)) or "none"
                return f"{c.describe()}: the cell has no cube {cid} (its cubes: {known})"
    per_place: dict[object, tuple[Counter[Color], int]] = {}
    where_id: dict[str, object] = {}
    for c in goal.conditions:
        if not isinstance(c, PlaceCondition):
            continue
        colors, total, ids = _demand(c)
        capacity = MAX_STACK_HEIGHT if isinstance(c.at, Plate) else MAX_CUBES_PER_ZONE
        if total > capacity:
            what = "plate" if isinstance(c.at, Plate) else "zone"
            return f"{c.describe()}: a {what} holds at most {capacity} cubes"
        for cid in ids:
            if where_id.setdefault(cid, c.at) != c.at:
                return f"{cid} cannot be on {where_id[cid].value} and on {c.at.value} at once"
        old_colors, old_total = per_place.get(c.at, (Counter(), 0))
        per_place[c.at] = (old_colors | colors, max(old_total, total))
    need: Counter[Color] = Counter()
    for colors, _ in per_place.values():
        need.update(colors)
    for color, n in need.items():
        if n > have[color]:
            places = "; ".join(
                c.describe() for c in goal.conditions if isinstance(c, PlaceCondition)
            )
            return (
                f"the goal needs {n} {color.value} cube(s) in all ({places}), "
                f"but the cell has {have[color]}"
            )
    total = sum(t for _, t in per_place.values())
    if total > len(world.cubes):
        return f"the goal needs {total} cubes on its places, but the cell has {len(world.cubes)}"
    return None


def _kept_conflict(model: GoalModel) -> str | None:
    for i in range(len(model.places)):
        _, leave = model._fine(model.start, i, set())
        moving = [lb for lb in leave if lb in model.kept]
        if moving:
            return (
                f"{moving[0]} must not move (keep), but the goal needs it "
                f"{'moved' if model.specs[i] is None else 'off ' + model.places[i].name}"
            )
    if model.held is not None and model.held in model.kept:
        return f"{model.held} must not move (keep), but it is on the suction cup"
    return None


# --- exact search ----------------------------------------------------------------------------


@dataclass
class _Search:
    model: GoalModel
    max_nodes: int
    nodes: int = 0
    lower: int = 0
    exhausted: bool = False

    def penalty(self, move: Move) -> int:
        """A tie-break among plans of one length: 1 when the move takes a cube off a plate
        no condition names, or sets a cube aside on a plate that a sorted condition names
        for other cubes only; the search prefers plans that leave such places alone."""
        label, src, dst = move
        m = self.model
        out = 1 if src >= 0 and not m.places[src].receives else 0
        if m.places[dst].kind == PlaceKind.PLATE and m.specs[dst] is None:
            allowed = m.allowed.get(label)
            out += 1 if allowed is None or dst not in allowed else 0
        return out

    def run(self) -> list[Move] | None:
        m = self.model
        tie = itertools.count()
        heap: list[tuple[int, int, int, int, int, State, tuple[str, int] | None]] = []
        best: dict[State, int] = {}
        parent: dict[State, tuple[State | None, Move]] = {}
        bounds: dict[State, int] = {}
        if m.held is not None:
            for j in m.destinations(m.start, None):
                move = (m.held, -1, j)
                s = m.apply(m.start, move, held=True)
                if best.get(s, _INF) > 1:
                    best[s] = 1
                    parent[s] = (None, move)
                    h = m.bound(s)
                    heapq.heappush(heap, (1 + h, 0, h, next(tie), 1, s, (m.held, j)))
        else:
            best[m.start] = 0
            h = m.bound(m.start)
            heap.append((h, 0, h, next(tie), 0, m.start, None))
        while heap:
            f, pen, h, _, g, state, last = heapq.heappop(heap)
            if g > best.get(state, _INF):
                continue
            self.lower = max(self.lower, f)
            if h == 0 and m.is_goal(state):  # the bound is 0 at every goal state
                return _path(parent, state)
            if self.nodes >= self.max_nodes:
                return None
            self.nodes += 1
            for move in m.successors(state, last):
                s = m.apply(state, move)
                if g + 1 >= best.get(s, _INF):
                    continue
                best[s] = g + 1
                parent[s] = (state, move)
                h = bounds.get(s)
                if h is None:
                    h = bounds[s] = m.bound(s)
                key = (g + 1 + h, pen + self.penalty(move), h, next(tie))
                heapq.heappush(heap, (*key, g + 1, s, (move[0], move[2])))
        self.exhausted = True
        return None


def _path(parent: dict[State, tuple[State | None, Move]], state: State) -> list[Move]:
    out: list[Move] = []
    cur: State | None = state
    while cur is not None and cur in parent:
        prev, move = parent[cur]
        out.append(move)
        cur = prev
    return out[::-1]


# --- the fallback --------------------------------------------------------------------------


def _fallback(model: GoalModel) -> list[Move] | None:
    """A cube to its final place when it can, else aside (the one that frees most)."""
    m = model
    state = m.start
    moves: list[Move] = []
    if m.held is not None:
        options = [(m.held, -1, j) for j in m.destinations(state, None)]
        if not options:
            return None
        move = min(options, key=lambda mv: m.bound(m.apply(state, mv, held=True)))
        state = m.apply(state, move, held=True)
        moves.append(move)
    seen = {state}
    last: tuple[str, int] | None = None
    while not m.is_goal(state):
        if len(moves) >= _MAX_FALLBACK_MOVES:
            return None
        here = m.bound(state)
        ranked: list[tuple[int, int, int, Move, State]] = []
        for k, move in enumerate(m.successors(state, last)):
            s = m.apply(state, move)
            if s in seen:
                continue
            to_buffer = m.places[move[2]].kind == PlaceKind.BUFFER
            progress = 0 if (m.bound(s) < here and not to_buffer) else 1
            ranked.append((progress, m.bound(s), k, move, s))
        if not ranked:
            return None
        _, _, _, move, state = min(ranked)
        seen.add(state)
        moves.append(move)
        last = (move[0], move[2])
    return moves


# --- entry point -----------------------------------------------------------------------------


def solve(goal: Goal, world: WorldState, *, max_nodes: int = DEFAULT_MAX_NODES) -> SolveResult:
    """A shortest move sequence from ``world`` (not changed) to ``goal``, or a refusal."""
    started = time.perf_counter()
    reason = unreachable(goal, world)
    model = build_model(goal, world) if reason is None else None
    if model is not None:
        reason = _kept_conflict(model)
    if reason is not None or model is None:
        return SolveResult(
            SolveStatus.REFUSED, reason=reason, seconds=time.perf_counter() - started
        )
    search = _Search(model, max_nodes)
    path = search.run()
    if path is not None:
        return SolveResult(
            SolveStatus.OPTIMAL,
            tuple(path),
            model,
            bound=len(path),
            nodes=search.nodes,
            seconds=time.perf_counter() - started,
        )
    if search.exhausted:
        return SolveResult(
            SolveStatus.REFUSED,
            model=model,
            reason=(
                f"no sequence of moves reaches the goal ({goal.describe()}): every reachable "
                "arrangement was tried"
            ),
            nodes=search.nodes,
            seconds=time.perf_counter() - started,
        )
    fallback = _fallback(model)
    if fallback is None:
        return SolveResult(
            SolveStatus.REFUSED,
            model=model,
            reason=(
                f"no plan found within {max_nodes} search states, and the set-aside rule "
                f"found none either ({goal.describe()})"
            ),
            nodes=search.nodes,
            seconds=time.perf_counter() - started,
        )
    return SolveResult(
        SolveStatus.BOUNDED,
        tuple(fallback),
        model,
        bound=min(search.lower, len(fallback)),
        nodes=search.nodes,
        seconds=time.perf_counter() - started,
        notes=[
            f"exact search stopped after {max_nodes} states; the optimum is at least {search.lower}"
        ],
    )


__all__ = [
    "DEFAULT_MAX_NODES",
    "KeepGoal",
    "SolveResult",
    "SolveStatus",
    "SortedGoal",
    "solve",
]
