"""Program building for clauses that constrain rather than move: notes, orders, patterns.

A mixin of :class:`langrobot.planning.building.builder.ProgramBuilder` (it uses the
builder's ``steps``, ``constraints``, ``goals`` and ``bindings``): "stop", "keep",
goals per plate, descriptions ("the red plane holds the wrong cubes"), "X before Y",
"alternate", "consecutively in the middle", and verbless parts (", blue first").
"""

from __future__ import annotations

from dataclasses import replace

from langrobot.planning.building.protect import Protection
from langrobot.planning.building.state import BuilderState
from langrobot.planning.building.terms import (
    Binding,
    refuse,
    source_of,
)
from langrobot.planning.english.frames import (
    DescribeClause,
    MoveSel,
    NoteClause,
    NoteKind,
    OrderClause,
    PatternClause,
    PatternKind,
    PickWord,
    PlaceKind,
    SortClause,
)
from langrobot.planning.program import (
    AlternateConstraint,
    ContiguousConstraint,
    CountGoal,
    CubeSet,
    GoalStep,
    GroupStep,
    KeepGoal,
    MoveSet,
    MoveStep,
    OrderConstraint,
    Pick,
    Position,
    SortStep,
    Source,
    StackStep,
    StartsWithConstraint,
    Step,
    Target,
)
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone

_PLATE_TARGETS = (Target.RED_PLANE, Target.GREEN_PLANE, Target.BLUE_PLANE, Target.STORAGE)
"""The targets that are one plate's stack."""

_WIDE: dict[Source, tuple[Source, ...]] = {
    Source.SURFACE: (Source.LEFT, Source.RIGHT, Source.TOP, Source.BOTTOM, Source.CENTER),
    Source.STACKS: (Source.RED_PLANE, Source.GREEN_PLANE, Source.BLUE_PLANE),
    Source.PLATES: (Source.RED_PLANE, Source.GREEN_PLANE, Source.BLUE_PLANE, Source.STORAGE),
}
CONCRETE_SOURCES = tuple(s for s in Source if s not in _WIDE)
"""The nine places a cube can be picked from."""


def _covered(sources: tuple[Source, ...]) -> set[Source]:
    """The concrete places the sources stand for."""
    return {one for s in sources for one in _WIDE.get(s, (s,))}


class ConstraintRules(BuilderState):
    """Notes, orders and patterns (mixed into the program builder, which defines the
    state and the helpers ``sources``, ``at_source`` and ``resolve``)."""

    def describe(self, c: DescribeClause) -> None:
        """ "The red plane holds the wrong cubes": a later "them" means those cubes."""
        colors = c.cubes.colors
        if c.wrong:
            if c.place.plate is None or c.place.plate == Plate.STORAGE:
                raise refuse(f"'the wrong cubes' on {c.place.describe()}: no colour is right there")
            right = Color(c.place.plate.value.split()[0])
            colors = tuple(col for col in Color if col != right)
        cs = CubeSet(colors=colors, sources=self.sources(c.place))
        have = self.at_source(colors, cs.sources) if not self.steps else None
        if have == 0:
            raise refuse(f"{c.place.describe()} holds no such cubes")
        self.bindings.append(
            Binding(f"described{len(self.bindings)}", have, None, text=c.cubes.text, selection=cs)
        )

    def elliptic(self, c: SortClause) -> bool:
        """A verbless part (", blue first", ", red cubes last") after a clause that is not a
        whole sort: orders the cubes of the step before it (it must name cubes of that step:
        an order word never moves cubes of its own), or after a partial sort with no order
        word (", then the blue ones") sorts these cubes next. Returns True when ``c`` is to be
        a sort step."""
        if not self.steps:
            raise refuse(f"{c.cubes.text!r} has no verb and nothing before it to qualify")
        if c.stack_end:
            self._check_one_stack(c)
        named = self._colors_of_last_step()
        part = set(c.cubes.colors) or set(Color)
        marked = c.first or c.last
        after_sort = self.last_sort == len(self.steps) - 1
        if after_sort and not marked:
            return True
        if not (c.first or c.last) or not part <= named:
            raise refuse(f"cannot tell what {c.cubes.text!r} should do")
        sid = self._step_id(len(self.steps) - 1)
        these = MoveSet(colors=tuple(sorted(part, key=list(Color).index)), step=sid)
        others = MoveSet(colors=tuple(col for col in Color if col not in part), step=sid)
        if c.cubes.source is not None:
            these = MoveSet(sources=self.sources(c.cubes.source), step=sid)
            others = MoveSet(step=sid)
            if c.last:
                raise refuse(f"'{c.cubes.text} last' can only name colours")
        groups = (these, others) if c.first or not c.last else (others, these)
        self.constraints.append(OrderConstraint(groups))
        return False

    def _check_one_stack(self, c: SortClause) -> None:
        """ "X at the bottom / on top": the step before it must put all its cubes on one
        plate. For "at the bottom" that plate is empty and the step is the first, so that the
        cubes moved first are the stack's bottom; for "on top", no later step may put a cube
        on that plate (``finish`` checks)."""
        prev = self.steps[-1]
        subs = prev.steps if isinstance(prev, GroupStep) else (prev,)
        targets = {s.to for s in subs if isinstance(s, MoveStep)}
        plate = next(iter(targets)) if len(targets) == 1 else None
        if len(subs) != sum(isinstance(s, MoveStep) for s in subs) or plate not in _PLATE_TARGETS:
            raise refuse(
                f"{c.cubes.text!r}: the step before it does not put its cubes on one plate, so "
                "they make no stack with a bottom and a top"
            )
        assert plate is not None
        where = Plate(plate.value)
        if c.first and (len(self.steps) != 1 or self.state.stack(where)):
            raise refuse(
                f"{c.cubes.text!r}: the {where.value} may hold cubes before the move, so the "
                "cubes moved first need not be at the bottom of its stack"
            )
        if c.last:
            self.topped = (len(self.steps) - 1, plate, c.cubes.text)

    def _colors_of_last_step(self) -> set[Color]:
        """The colours the last step moves (every colour when one of its parts names none)."""
        prev = self.steps[-1]
        named: set[Color] = set()
        for s in prev.steps if isinstance(prev, GroupStep) else (prev,):
            # only a sort and a move select their cubes by a cube set
            if not isinstance(s, SortStep | MoveStep) or not s.cubes.colors:
                return set(Color)
            named.update(s.cubes.colors)
        return named

    def starting_with(self, c: SortClause) -> None:
        """ ", starting with the one in the centre" after a step: the cubes it names come
        first among that step's transfers (one cube: the step's first transfer). It must
        name cubes of that step; it never becomes a step of its own."""
        named = self._colors_of_last_step()
        part = set(c.cubes.colors) or (named if c.cubes.anaphoric else set(Color))
        if not part <= named or c.cubes.ref is not None or c.cubes.exclude or c.dest:
            raise refuse(f"'starting with {c.cubes.text}' must name cubes the step before it moves")
        sid = self._step_id(len(self.steps) - 1)
        # colours every cube of the step has anyway say nothing more
        colors = () if part == named else tuple(col for col in Color if col in part)
        sources = self.sources(c.cubes.source) if c.cubes.source is not None else ()
        these = MoveSet(colors=colors, sources=sources, step=sid)
        if c.cubes.count == 1:
            self.constraints.append(StartsWithConstraint((these,), within=sid))
            return
        if c.cubes.count is not None or (colors and sources):
            raise refuse(
                f"'starting with {c.cubes.text}': name the cubes that come first by colour "
                "or by place, or one cube"
            )
        if sources:
            rest = tuple(s for s in CONCRETE_SOURCES if s not in _covered(sources))
            others = MoveSet(sources=rest, step=sid)
        else:
            others = MoveSet(colors=tuple(col for col in Color if col not in part), step=sid)
        self.constraints.append(OrderConstraint((these, others)))

    def note(self, c: NoteClause) -> None:
        if c.kind == NoteKind.STOP:
            self.stopped = "stop"
        elif c.kind == NoteKind.KEEP:
            self.keep(c)
        elif c.kind == NoteKind.NOTHING:
            self.forbid_all(c)
        elif c.kind == NoteKind.SORTED:
            self.sorted_said = True
        elif c.kind == NoteKind.GOAL_PER_PLATE:
            assert c.count is not None
            for plate in COLOR_PLATES:
                self.goals.append(CountGoal(plate, c.count))
        elif c.kind == NoteKind.ONE_PER_COLOR:
            for step in self.steps:
                subs = step.steps if isinstance(step, GroupStep) else (step,)
                for s in subs:
                    if isinstance(s, StackStep) and len(set(s.order)) != len(s.order):
                        raise refuse(
                            "the stack lists a colour twice, but the instruction says one cube per colour"
                        )

    def keep(self, c: NoteClause) -> None:
        """ "do not touch the storage stack", "leave the blue cubes where they are", "the blue ones
        stay put": a protection for the whole instruction, wherever it is written. Steps written
        before it and steps written after it are narrowed so that they leave those cubes (or that
        place) alone; a step that names them, or one left with nothing to move, is a contradiction."""
        if c.cubes is not None:
            kept = frozenset(c.cubes.colors or [col for col in Color if col not in c.cubes.exclude])
            if c.cubes.count is not None and c.cubes.count < self.color_total(tuple(kept)):
                raise refuse(
                    f"keeping {c.cubes.text!r} where it is, and not the other "
                    f"{'/'.join(sorted(k.value for k in kept))} cubes, is not supported: "
                    "name the cubes to keep by colour, zone or plate"
                )
            if c.on_table:
                self._check_on_table(c.cubes.text, kept)
            protection = Protection(c.cubes.text, colors=kept)
        else:
            assert c.place is not None
            place = c.place
            if place.kind == PlaceKind.PLATE and place.plate is not None:
                protection = Protection(place.describe(), place=place.plate)
            elif place.kind == PlaceKind.ZONE and place.zones:
                raise refuse(f"keeping {place.describe()!r} is not supported; name one zone")
            elif place.kind == PlaceKind.ZONE and place.zone is not None:
                protection = Protection(place.describe(), place=place.zone)
            else:
                raise refuse(f"the instruction keeps {place.describe()!r}, which is not one place")
        self.protections.append(protection)
        self.steps[:] = [self.protect(step) for step in self.steps]
        if protection.place is not None and not self._has_goal_step():
            self.goals.append(CountGoal(protection.place, self._count_at(protection.place)))

    def _has_goal_step(self) -> bool:
        return any(isinstance(step, GoalStep) for step in self.steps)

    def drop_kept_counts(self) -> None:
        """A goal step keeps a protected place with a ``keep`` condition: the count goal a
        protection added for it (which goal steps do not combine with) is dropped."""
        kept = {p.place for p in self.protections if p.place is not None}
        self.goals[:] = [g for g in self.goals if not (isinstance(g, CountGoal) and g.at in kept)]

    def _check_on_table(self, text: str, kept: frozenset[Color]) -> None:
        """ "leave the blue cubes on the table": every such cube is on the table now."""
        for cube_id, cube in self.state.cubes.items():
            where = self.state.location_of(cube_id)
            if cube.color in kept and not isinstance(where, Zone):
                raise refuse(
                    f"'leave {text} on the table': {cube_id} is on the {where}, not on the table"
                )

    def _count_at(self, place: Plate | Zone) -> int:
        return sum(
            1 for cube in self.state.cubes.values() if self.state.location_of(cube.id) == place
        )

    def protect(self, step: Step) -> Step:
        """``step`` narrowed by every protection so far (raises when it would break one).
        A goal step keeps what is protected as a ``keep`` condition (docs/goals.md): the
        solver never moves those cubes, nor takes from or puts on that place."""
        for p in self.protections:
            step = self._keep_in_goal(step, p) if isinstance(step, GoalStep) else p.narrow(step)
        return step

    def _keep_in_goal(self, step: GoalStep, p: Protection) -> GoalStep:
        cubes = tuple(
            cube_id for cube_id, cube in self.state.cubes.items() if cube.color in p.colors
        )
        places = (p.place,) if p.place is not None else ()
        keep = KeepGoal(cubes=cubes, places=places)
        if keep in step.conditions or not (cubes or places):
            return step
        return replace(step, conditions=(*step.conditions, keep))

    def forbid_all(self, c: NoteClause) -> None:
        """ "do not move any cube": with any step that moves a cube, a contradiction."""
        self.forbidden = c.text or "do not move any cube"
        if self.steps:
            raise refuse(
                f"the instruction asks for moves but also says {self.forbidden!r}: "
                "a contradiction; drop one of the two"
            )

    def _sort_step_id(self) -> str | None:
        if self.last_sort is None:
            return None
        return self._step_id(self.last_sort, "sort")

    def _step_id(self, index: int, name: str = "step") -> str:
        """Give the step at ``index`` an id (for constraints) and return it."""
        step = self.steps[index]
        if step.id is None:
            self.sort_ids += 1
            ident = f"{name}{self.sort_ids}" if self.sort_ids > 1 or name != "sort" else name
            step = replace(step, id=ident)
            self.steps[index] = step
        return step.id  # type: ignore[return-value]

    def move_set(self, sel: MoveSel, plate: Plate | None = None) -> MoveSet:
        to: tuple[Plate | Zone, ...] = ()
        if plate is not None:
            to = (plate,)
        elif sel.dest is not None:
            if sel.dest.kind == PlaceKind.PLATE and sel.dest.plate is not None:
                to = (sel.dest.plate,)
            elif sel.dest.kind == PlaceKind.STACKS:
                to = sel.dest.plates or COLOR_PLATES
        pick = {
            PickWord.ALL: Pick.ALL,
            PickWord.FIRST: Pick.FIRST,
            PickWord.LAST: Pick.LAST,
            PickWord.NTH: Pick.NTH,
        }[sel.pick]
        return MoveSet(
            colors=sel.colors,
            sources=source_of(sel.source) if sel.source else (),
            to=to,
            pick=pick,
            n=sel.n,
        )

    def order(self, c: OrderClause) -> None:
        plates: tuple[Plate | None, ...] = (None,)
        if c.later.dest is not None and c.later.dest.kind == PlaceKind.EACH:
            plates = c.later.dest.plates or COLOR_PLATES
        colors: tuple[Color | None, ...] = tuple(Color) if c.per_color else (None,)
        for color in colors:
            for plate in plates:
                earlier, later = self.move_set(c.earlier), self.move_set(c.later, plate)
                if color is not None:
                    earlier = replace(earlier, colors=(color,))
                    later = replace(later, colors=(color,))
                self.constraints.append(OrderConstraint((earlier, later)))

    def pattern(self, c: PatternClause) -> None:
        within = self._sort_step_id()
        if c.kind == PatternKind.ALTERNATE:
            self.constraints.append(AlternateConstraint(strict=False, within=within))
            return
        position = Position.MIDDLE if c.kind == PatternKind.MIDDLE else Position.ANY
        self.constraints.append(ContiguousConstraint(self.move_set(c.moves), position, within))
