"""The compiler's search: depth first over which cube a step moves next, and over the
orders of unordered groups, pruned as soon as an ordering constraint is definitely broken.

:class:`Search` walks the program's :func:`program_items` (steps, and groups with their
units) from a :class:`Node` (a world state, the transfers so far, the context); the
compiler (:mod:`langrobot.planning.compiling.compiler`) starts it and turns what it finds
into a plan. A search that uses up its node budget raises :class:`Budget`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from itertools import permutations
from typing import Any

from langrobot.planning.compiling.begin import begin
from langrobot.planning.compiling.constraints import ConstraintChecker, describe
from langrobot.planning.compiling.steps import (
    Context,
    Run,
    StepRefusal,
    Transfer,
    Unit,
    advance,
    done,
    future,
    options,
)
from langrobot.planning.program import (
    CountGoal,
    GroupStep,
    PlaceHeldStep,
    SortStep,
    TaskProgram,
)
from langrobot.world.effects import SkillFailure, pick, place, targeted_search
from langrobot.world.state import WorldState


@dataclass(frozen=True)
class GroupUnit:
    group: GroupStep
    units: tuple[Unit, ...]


@dataclass(frozen=True)
class EndGroup:
    group: GroupStep
    start: int
    """Index of the group's first transfer."""


Item = Unit | GroupUnit | EndGroup


@dataclass
class Node:
    world: WorldState
    transfers: tuple[Transfer, ...]
    ctx: Context
    items: tuple[Item, ...]
    run: Run | None = None


class Budget(Exception):
    pass


def bind_label(ctx: Context, label: str | None, cubes: list[str]) -> Context:
    if label is None:
        return ctx
    seen: list[str] = []
    for c in cubes:
        if c not in seen:
            seen.append(c)
    return replace(ctx, labels={**ctx.labels, label: tuple(seen)})


def goal_failure(goals: tuple[CountGoal, ...], world: WorldState) -> str | None:
    for g in goals:
        cubes = [c for c in world.stack(g.at) if not g.colors or world.color_of(c) in g.colors]
        if len(cubes) != g.count:
            return f"goal '{g.describe()}' is not met: the plan leaves {len(cubes)} there"
    return None


class Search:
    def __init__(
        self,
        program: TaskProgram,
        checker: ConstraintChecker,
        max_nodes: int,
        alternate: bool = False,
    ) -> None:
        self.program = program
        self.checker = checker
        self.max_nodes = max_nodes
        self.alternate = alternate
        self.nodes = 0
        self.best: tuple[int, str] | None = None
        self.cut_by: dict[int, str] = {}
        """Constraint number -> description, for every constraint that cut a branch."""
        self.sorts_done = 0
        """How many sort steps finished so far (in any branch)."""
        self.constrained = bool(checker.constraints)
        self.failed: set[Any] | None = None if self.constrained else set()
        """States known to fail (only without constraints: then the history does not matter)."""

    def fail(self, depth: int, message: str, constraint: int | None = None) -> None:
        if constraint is not None:
            self.cut_by.setdefault(constraint, describe(self.program.constraints[constraint - 1]))
        if self.best is None or depth > self.best[0]:
            self.best = (depth, message)

    def reason(self) -> str:
        """The refusal text after a failed search."""
        if self.best is None:
            return "the program produces no plan"
        message = self.best[1]
        if message.startswith("constraint ") and self.cut_by:
            cuts = "; ".join(f"constraint {i} ({d})" for i, d in sorted(self.cut_by.items()))
            return (
                "no order of the transfers satisfies the constraints together "
                f"(they cut every order: {cuts}); the furthest attempt: {message}"
            )
        return message

    def _key(self, node: Node) -> Any:
        w = node.world
        piles = tuple(
            sorted(
                (p.location.value, round(p.xy[0], 4), round(p.xy[1], 4), tuple(p.cubes))
                for p in w.piles
                if p.cubes
            )
        )
        labels = tuple(sorted(node.ctx.labels.items()))
        origins = tuple(sorted((k, v.value) for k, v in node.ctx.last_source.items()))
        return (
            piles,
            w.random_placements,
            labels,
            origins,
            node.ctx.moved,
            node.ctx.set_aside,
            node.items,
            node.run,
        )

    def dfs(self, node: Node) -> Node | None:
        self.nodes += 1
        if self.nodes > self.max_nodes:
            raise Budget
        key = None
        if self.failed is not None:
            key = self._key(node)
            if key in self.failed:
                return None
        found = self._expand(node)
        if found is None and key is not None:
            self.failed.add(key)
        return found

    def _expand(self, node: Node) -> Node | None:
        depth = len(node.transfers)
        if node.run is None:
            if not node.items:
                broken = self.checker.final(node.transfers, node.ctx.labels)
                if broken:
                    self.fail(depth, broken.message, broken.index)
                    return None
                missed = goal_failure(self.program.goals, node.world)
                if missed:
                    self.fail(depth, missed)
                    return None
                return node
            item, rest = node.items[0], node.items[1:]
            if isinstance(item, GroupUnit):
                orders = (
                    [item.units]
                    if item.group.ordered
                    else [tuple(p) for p in permutations(item.units)]
                )
                for order in orders:
                    found = self.dfs(
                        replace(node, items=(*order, EndGroup(item.group, depth), *rest))
                    )
                    if found is not None:
                        return found
                return None
            if isinstance(item, EndGroup):
                cubes = [t.cube for t in node.transfers[item.start :]]
                return self.dfs(
                    replace(node, ctx=bind_label(node.ctx, item.group.bind, cubes), items=rest)
                )
            try:
                run = begin(item, node.world, node.ctx)
            except StepRefusal as exc:
                self.fail(depth, str(exc))
                return None
            node = replace(node, items=rest, run=run)
        run = node.run
        assert run is not None
        if done(run, node.world):
            if isinstance(run.unit.step, SortStep):
                self.sorts_done += 1
            ctx = bind_label(node.ctx, run.unit.step.bind, list(run.moved))
            return self.dfs(replace(node, ctx=ctx, run=None))
        try:
            opts = options(run, node.world, node.ctx)
        except StepRefusal as exc:
            self.fail(depth, str(exc))
            return None
        # without constraints, once a sort is finished its order does not matter: every plate
        # ends with the same colours. So when a later step fails, other orders of the sort are
        # not tried; only a failure inside the sort itself makes it try its next option.
        settle = isinstance(run.unit.step, SortStep) and not self.constrained
        if self.alternate and node.transfers:
            last = node.transfers[-1].destination.value
            opts = sorted(opts, key=lambda o: o.target_loc == last)  # stable: others first
        for opt in opts:
            world = node.world.copy()
            try:
                chosen = targeted_search(world, node.world.color_of(opt.cube), opt.zone)
                assert chosen == opt.cube, (chosen, opt)
                source = world.location_of(opt.cube)
                assert source is not None
                pick(world)
                dest = place(world, opt.target_loc)
            except SkillFailure as exc:
                self.fail(depth, f"{run.unit.where}: {exc}")
                continue
            transfer = Transfer(
                cube=opt.cube,
                color=world.color_of(opt.cube),
                source=source,
                zone=opt.zone,
                target_loc=opt.target_loc,
                destination=dest.location,
                step=run.unit.name,
                step_ids=run.unit.step_ids,
            )
            transfers = (*node.transfers, transfer)
            again = opt.cube in run.moved  # this step moved it before: set aside, put back
            ctx = Context(
                labels=node.ctx.labels,
                last_source={**node.ctx.last_source, opt.cube: source},
                moved=node.ctx.moved | {opt.cube},
                set_aside=(node.ctx.set_aside | {opt.cube})
                if again
                else node.ctx.set_aside - {opt.cube},
            )
            run2 = advance(run, opt.cube)
            why = self.checker.partial(transfers, ctx.labels, future(run2, world))
            if why:
                self.fail(depth + 1, why.message, why.index)
                continue
            sorts_before = self.sorts_done
            found = self.dfs(Node(world, transfers, ctx, node.items, run2))
            if found is not None:
                return found
            if settle and self.sorts_done > sorts_before:
                return None
        return None


def program_items(program: TaskProgram) -> tuple[Item, ...]:
    out: list[Item] = []
    for i, step in enumerate(program.steps, start=1):
        if isinstance(step, PlaceHeldStep):
            continue  # the start of the search (see _held_starts)
        if isinstance(step, GroupStep):
            gid = (step.id,) if step.id else ()
            units = tuple(
                Unit(sub, f"{i}.{j}", (*gid, *((sub.id,) if sub.id else ())))
                for j, sub in enumerate(step.steps, start=1)
            )
            out.append(GroupUnit(step, units))
        else:
            out.append(Unit(step, str(i), (step.id,) if step.id else ()))
    return tuple(out)
