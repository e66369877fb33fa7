"""Stage 4 of the offline parser: clause frames -> task program steps, constraints and goals.

:class:`ProgramBuilder` walks the (refined) clauses in order. It binds every
cube-moving clause to a label so that later references ("it", "them", "both",
"blue", "that mixed stack", "onto it", "the one under it") resolve to it, checks
counts against the scene ("three blue cubes" when there are two is a refusal),
expands "one of each colour", "from each stack" and parenthesised splits, and
emits :mod:`langrobot.planning.program` steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from langrobot.planning.building.constraints import ConstraintRules
from langrobot.planning.building.expand import ExpansionRules
from langrobot.planning.building.goals import GoalRules
from langrobot.planning.building.moves import MoveRules
from langrobot.planning.building.protect import Protection
from langrobot.planning.building.references import ReferenceRules
from langrobot.planning.building.terms import (
    Binding,
    refuse,
)
from langrobot.planning.english.frames import (
    BuildClause,
    Clause,
    Composite,
    CompositeClause,
    Cubes,
    DescribeClause,
    GoalClause,
    HeldClause,
    MoveClause,
    NoteClause,
    OrderClause,
    Place,
    PlaceKind,
    SortClause,
    StackSpec,
)
from langrobot.planning.program import (
    Constraint,
    CountGoal,
    CubeSet,
    GoalStep,
    GroupStep,
    MoveSet,
    MoveStep,
    OrderConstraint,
    PlaceHeldStep,
    RefOrder,
    ReturnStep,
    SimpleStep,
    SortStep,
    Source,
    StackStep,
    Step,
    Target,
    TaskProgram,
    UnstackStep,
)
from langrobot.planning.program.history import MoveHistory
from langrobot.planning.program.phrasing import at_places_in_words, in_words
from langrobot.world.locations import Color, Plate, Zone, plate_for
from langrobot.world.state import WorldState


@dataclass
class ProgramBuilder(MoveRules, ExpansionRules, ReferenceRules, ConstraintRules, GoalRules):
    """Builds one task program from one instruction's clauses (feed :meth:`clause`, then
    call :meth:`finish`)."""

    state: WorldState
    """The scene the instruction is about (counts and places are checked against it)."""
    text: str
    """The instruction (kept in the program)."""
    sorting: bool
    """True when the instruction sorts somewhere (then a missing destination is the matching plate)."""
    steps: list[Step] = field(default_factory=list)
    """The program steps so far."""
    constraints: list[Constraint] = field(default_factory=list)
    """The program's ordering constraints so far."""
    goals: list[CountGoal] = field(default_factory=list)
    """The program's goals so far."""
    bindings: list[Binding] = field(default_factory=list)
    """What earlier clauses moved, latest last (for references)."""
    pending: MoveClause | None = None
    """A pick whose put is still to come ("pick it up ..., and place it ...")."""
    stopped: str | None = None
    """Set by "stop"/"leave the others untouched": no later clause may move cubes."""
    last_dest: Place | None = None
    """Where the latest clause put its cubes (for a missing destination)."""
    sort_ids: int = 0
    """How many step ids were given out (ids are only given to steps constraints name)."""
    last_sort: int | None = None
    """Index in ``steps`` of the latest sort step (for constraints that qualify it)."""
    last_cubes: Cubes | None = None
    """The latest cube phrase (for "the one in the left zone")."""
    last_sorting: bool = False
    """True when the latest clause put every cube on its own colour's plate."""
    protections: list[Protection] = field(default_factory=list)
    """What the instruction keeps where it is (applied to every step, earlier and later)."""
    forbidden: str | None = None
    """Set by "do not move any cube": no step may move a cube at all."""
    marked_last: tuple[int, str] | None = None
    """A step written with "last" (its index and words): nothing may follow it."""
    history: MoveHistory | None = None
    """The cell's move history: what "it" and "them" mean when no earlier clause moved a cube."""
    sorted_said: bool = False
    """Set by "every cube should end up on its own plate": with no step, it is the goal."""
    stated_step: bool = False
    """True when the latest step is the goal of an end state said as a statement ("the
    storage area should be empty"): a statement after it adds its conditions to that step."""
    topped: tuple[int, Target, str] | None = None
    """A move ordered by "X on top" (its index, its plate, the words): no later step may put
    a cube on that plate."""

    # --- bookkeeping ---------------------------------------------------------------

    def _label(self) -> str:
        return f"c{len(self.steps) + 1}"

    def _add(self, step: Step, binding: Binding | None) -> None:
        if self.forbidden is not None:
            raise refuse(
                f"the instruction says {self.forbidden!r} but also asks for moves: "
                "a contradiction; drop one of the two"
            )
        step = self.protect(step)
        if self.stopped is not None:
            raise refuse(
                f"the instruction says {self.stopped!r} but then asks for more moves; "
                "drop one of the two"
            )
        if binding is not None:
            step = replace(step, bind=binding.label)
            self.bindings.append(binding)
        self.steps.append(step)
        self.stated_step = False

    def color_total(self, colors: tuple[Color, ...]) -> int:
        return sum(1 for c in self.state.cubes.values() if not colors or c.color in colors)

    def at_source(self, colors: tuple[Color, ...], sources: tuple[Source, ...]) -> int:
        n = 0
        for cube in self.state.cubes.values():
            if colors and cube.color not in colors:
                continue
            loc = self.state.location_of(cube.id)
            if loc is None:
                continue
            if sources and not any(s.covers(loc) for s in sources):
                continue
            n += 1
        return n

    # --- clauses ------------------------------------------------------------------------

    def clause(self, c: Clause) -> None:
        if self.pending is not None and not (isinstance(c, MoveClause) and c.put_only):
            if self.cleared(self.pending):  # "clear the red plate" and nothing puts its cubes
                self.pending = None
                self.clause(c)
                return
            raise refuse(
                f"the instruction says to pick up {self.pending.items[0].cubes.text!r} "
                "but not where to put it"
            )
        if isinstance(c, HeldClause):
            self.place_held(c)
        elif isinstance(c, GoalClause):
            self.goal(c)
        elif isinstance(c, CompositeClause):
            self.composite(c)
        elif isinstance(c, SortClause):
            self.sort(c)
        elif isinstance(c, MoveClause):
            self.move(c)
        elif isinstance(c, BuildClause):
            self.build(c)
        elif isinstance(c, NoteClause):
            self.note(c)
        elif isinstance(c, OrderClause):
            self.order(c)
        elif isinstance(c, DescribeClause):
            self.describe(c)
        else:
            self.pattern(c)

    def _one_cube(self, cubes: Cubes) -> tuple[Color, Plate | Zone]:
        """The colour and place of the one cube a phrase with a place names (for a swap)."""
        where = cubes.source
        if where is None or where.kind not in (PlaceKind.ZONE, PlaceKind.PLATE):
            raise refuse(f"{cubes.text!r}: say where that cube is (a zone or a plate)")
        loc: Plate | Zone = where.plate if where.kind == PlaceKind.PLATE else where.zone  # type: ignore[assignment]
        here = [self.state.cubes[i] for i in self.state.stack(loc)]
        if isinstance(loc, Plate):
            here = here[-1:]  # only the top of a stack can be taken
        fits = [cube for cube in here if not cubes.colors or cube.color in cubes.colors]
        if len(fits) != 1 or (cubes.count is not None and cubes.count != 1):
            what = "no such cube" if not fits else f"{len(fits)} such cubes"
            raise refuse(
                f"{cubes.text!r}: the {loc.value} has {what} on top or in it; name one cube"
            )
        return fits[0].color, loc

    def swap_cubes(self, first: Cubes, second: Cubes) -> None:
        """Two cubes change places: a cube in a zone goes to a free spot of the other's zone,
        a cube on a plate onto the other's plate (one waits on a free spot when both are on plates)."""
        (ca, la), (cb, lb) = self._one_cube(first), self._one_cube(second)
        if ca == cb:
            raise refuse("the two cubes have the same colour: swapping them changes nothing")
        if la == lb:
            raise refuse(f"both cubes are at the {la.value}: swapping them changes nothing")

        def move(color: Color, at: Plate | Zone, to: Plate | Zone) -> MoveStep:
            return MoveStep(
                Target(to.value), 1, CubeSet(colors=(color,), sources=(Source(at.value),))
            )

        if isinstance(la, Plate) and isinstance(lb, Plate):
            aside = self._label()
            self._add(
                UnstackStep((la,), 1, Target.RANDOM, (ca,)),
                Binding(aside, 1, (ca,), text=first.text),
            )
            self._add(UnstackStep((lb,), 1, Target(la.value), (cb,)), None)
            self._add(ReturnStep(aside, to=Target(lb.value)), None)
        elif isinstance(lb, Plate):  # the plate's top goes first, into the other's zone
            self._add(move(cb, lb, la), None)
            self._add(move(ca, la, lb), None)
        else:
            self._add(move(ca, la, lb), None)
            self._add(move(cb, lb, la), None)
        self.last_dest = None

    def composite(self, c: CompositeClause) -> None:
        """Swaps, reversals and whole-stack moves, spelt out in unstack and return steps."""
        if c.kind == Composite.SWAP_CUBES:
            self.swap_cubes(*c.cubes)
            return
        if c.built_before:
            c = CompositeClause(c.kind, (self._stack_built_before(), *c.plates))
            if c.plates[0] == c.plates[1]:
                raise refuse(f"that stack is on the {c.plates[0].value} already")
        if not c.plates:  # "reverse it": the stack built before
            built = next((b.built for b in reversed(self.bindings) if b.built is not None), None)
            if built is None:
                raise refuse("'reverse it' refers to a stack, but no earlier clause built one")
            c = CompositeClause(c.kind, (built,))
            height = sum(
                len(s.order)
                for s in _walk(self.steps)
                if isinstance(s, StackStep) and s.at == built
            )
            height += len(self.state.stack(built))
        else:
            height = len(self.state.stack(c.plates[0]))
        first = c.plates[0]
        plate_target = {p: Target(p.value) for p in Plate}
        if c.kind == Composite.SWAP_TOPS:
            second = c.plates[1]
            for plate in c.plates:
                if not self.state.stack(plate):
                    raise refuse(f"the {plate.value} is empty: there is no top cube to swap")
            # the first top waits on a free spot while the second top takes its place
            aside = self._label()
            self._add(UnstackStep((first,), 1, Target.RANDOM), Binding(aside, 1, None, text="top"))
            self._add(UnstackStep((second,), 1, plate_target[first]), None)
            self._add(ReturnStep(aside, to=plate_target[second]), None)
        elif height < 2:
            what = "empty" if height == 0 else "a single cube"
            raise refuse(f"the {first.value} holds {what}: there is no stack to move or reverse")
        elif c.kind == Composite.REVERSE:
            # the cubes come off top first and go back in that order: upside down
            label = self._label()
            self._add(
                UnstackStep((first,), height, Target.RANDOM),
                Binding(label, height, None, text=f"the {first.value} stack"),
            )
            self._add(ReturnStep(label, to=plate_target[first], order=RefOrder.AS_BOUND), None)
        elif c.kind == Composite.MOVE_STACK:
            # all but the bottom cube wait on free spots, the bottom one goes straight across,
            # the others follow bottom first: the order is kept (2n - 1 moves)
            label = self._label()
            target = plate_target[c.plates[1]]
            self._add(
                UnstackStep((first,), height - 1, Target.RANDOM),
                Binding(label, height - 1, None, text=f"the {first.value} stack"),
            )
            self._add(UnstackStep((first,), 1, target), None)
            self._add(ReturnStep(label, to=target, order=RefOrder.REVERSE), None)
        else:
            self._add(UnstackStep((first,), height, plate_target[c.plates[1]]), None)
        self.last_dest = None

    def _stack_built_before(self) -> Plate:
        """ "that stack" with no stack built before it here: the plate whose whole stack is
        the cubes the latest instruction moved (the move history), or refused."""
        if any(b.built is not None for b in self.bindings):
            raise refuse("moving a stack built earlier in the same instruction is not supported")
        moved = self.history.labels.get("last_instruction", ()) if self.history else ()
        if not moved:
            raise refuse(
                "'that stack' refers to a stack built before, but the move history is empty"
            )
        where = {self.state.location_of(cube) for cube in moved}
        plate = next(iter(where)) if len(where) == 1 else None
        if not isinstance(plate, Plate) or set(self.state.stack(plate)) != set(moved):
            raise refuse(
                "'that stack': the cubes the last instruction moved are not one whole stack "
                "on a plate now"
            )
        return plate

    def place_held(self, c: HeldClause) -> None:
        """The cube on the suction cup goes down first (``place_held``, the program's first step)."""
        if self.steps:
            raise refuse("the held cube can only be put down before anything else is moved")
        if self.state.held is None:
            raise refuse("the tool holds no cube: there is nothing to put down")
        to = Target.ORIGIN if c.dest is None else self.target(c.dest)
        held = self.state.cubes[self.state.held]
        label = self._label()
        binding = Binding(label, 1, (held.color,), text="the held cube")
        self._add(PlaceHeldStep(to), binding)
        self.last_dest = c.dest

    def sort(self, c: SortClause) -> None:
        if c.recap and any(self._is_sort(s) for s in self.steps):
            return
        if c.last and not c.elliptic:
            self.marked_last = (len(self.steps), f"{c.cubes.text} last")
        if c.elliptic and not self.elliptic(c):
            return
        if c.starting and self.steps:
            self.starting_with(c)
            return
        cubes = c.cubes
        colors = cubes.colors or tuple(col for col in Color if col not in cubes.exclude)
        if not cubes.exclude and not cubes.colors:
            colors = ()
        if c.dest is not None and c.dest.kind != PlaceKind.MATCHING:
            ok = (
                c.dest.kind == PlaceKind.PLATE
                and colors
                and all(plate_for(col) == c.dest.plate for col in colors)
            )
            if not ok:
                raise refuse(
                    f"sorting puts each cube on the plate of its own colour; "
                    f"{c.dest.describe()!r} contradicts that"
                )
        sources = self.sources(cubes.source) if cubes.source else ()
        ref = None
        if cubes.ref is not None:
            ref = self.resolve(cubes).label
        if colors and self.color_total(colors) == 0:
            raise refuse(
                f"{cubes.text!r}: the scene has no {' or '.join(c.value for c in colors)} cube"
            )
        self.check_counts(cubes, colors, sources)
        if sources and not self.steps and ref is None and self.at_source(colors, sources) == 0:
            where = at_places_in_words(sources)
            raise refuse(f"{cubes.text!r}: there is no such cube {where}")
        label = self._label()
        binding = Binding(label, cubes.count, None, text=cubes.text, dest=Place(PlaceKind.MATCHING))
        cs = CubeSet(colors=colors, sources=sources, ref=ref, unmoved=cubes.remaining)
        if cubes.per_color:
            self.per_color_group(cubes, cs, Target.MATCHING, ordered=False, label=label)
        elif cubes.count is not None:
            binding.colors = colors * cubes.count if len(colors) == 1 else None
            self._add(MoveStep(Target.MATCHING, cubes.count, cs), binding)
        else:
            self._add(SortStep(cs), binding)
        self.last_sort = len(self.steps) - 1
        self.last_dest = Place(PlaceKind.MATCHING)
        self.last_sorting = True
        self.last_cubes = cubes
        if c.plate_order:
            sid = self._sort_step_id()
            groups = tuple(MoveSet(to=(plate_for(col),), step=sid) for col in c.plate_order)
            self.constraints.append(OrderConstraint(groups))

    @staticmethod
    def _is_sort(step: Step) -> bool:
        if isinstance(step, SortStep):
            return True
        return isinstance(step, GroupStep) and any(isinstance(s, SortStep) for s in step.steps)

    def per_color_group(
        self, cubes: Cubes, cs: CubeSet, to: Target, ordered: bool, label: str
    ) -> None:
        colors = cubes.colors or tuple(Color)
        n = cubes.count or 1
        subs = tuple(MoveStep(to, n, replace(cs, colors=(col,))) for col in colors)
        binding = Binding(label, n * len(colors), tuple(c for c in colors for _ in range(n)))
        binding.text = cubes.text
        self._add(GroupStep(subs, ordered=ordered), binding)

    def build(self, c: BuildClause) -> None:
        specs = [self._counted(spec) for spec in c.stacks]
        if c.count is not None and c.count != len(specs):
            raise refuse(f"the instruction announces {c.count} stacks but describes {len(specs)}")
        steps = []
        for spec in specs:
            assert spec.place.plate is not None
            if spec.size is not None and spec.size != len(spec.colors):
                raise refuse(
                    f"a {spec.size}-cube stack cannot have the {len(spec.colors)} colours "
                    f"{in_words(col.value for col in spec.colors)}"
                )
            for col in dict.fromkeys(spec.colors):  # in the order written (a set is not)
                need = sum(1 for x in specs for y in x.colors if y == col)
                have = self.color_total((col,))
                if need > have:
                    raise refuse(
                        f"the stacks need {need} {col.value} cube(s), but the scene has {have}"
                    )
            if spec.source is None:
                steps.append(StackStep(spec.place.plate, spec.colors))
            else:
                sources = self.sources(spec.source)
                steps.append(StackStep(spec.place.plate, spec.colors, sources=sources))
        if len(steps) == 1:
            label = self._label()
            spec = specs[0]
            self._add(
                steps[0],
                Binding(
                    label, len(spec.colors), spec.colors, built=spec.place.plate, text="the stack"
                ),
            )
        else:
            label = self._label()
            colors = tuple(col for spec in specs for col in spec.colors)
            self._add(
                GroupStep(tuple(steps), ordered=True),
                Binding(label, len(colors), colors, text="the stacks"),
            )
        self.last_dest = None

    def _counted(self, spec: StackSpec) -> StackSpec:
        """A stack whose order names plural colours ("the reds at the bottom"): each stands
        for every cube of that colour the order does not name otherwise."""
        if not spec.plural:
            return spec
        colors: list[Color] = []
        for col in spec.colors:
            if col in spec.plural:
                singular = sum(1 for x in spec.colors if x == col) - 1
                colors.extend([col] * max(self.color_total((col,)) - singular, 0))
            else:
                colors.append(col)
        return replace(spec, colors=tuple(colors), plural=())

    def finish(self) -> TaskProgram:
        if self.marked_last is not None and self.marked_last[0] != len(self.steps) - 1:
            raise refuse(
                f"'{self.marked_last[1]}' contradicts the steps written after it; "
                "write the last step last"
            )
        if self.pending is not None and self.cleared(self.pending):
            self.pending = None
        if self.pending is not None:
            raise refuse(
                f"the instruction says to pick up {self.pending.items[0].cubes.text!r} "
                "but not where to put it"
            )
        if self.topped is not None:
            index, plate, words = self.topped
            for later in self.steps[index + 1 :]:
                subs = later.steps if isinstance(later, GroupStep) else (later,)
                if any(_puts_on(s, plate) for s in subs):
                    raise refuse(
                        f"{words!r}, but a later step puts cubes on the {plate.value} too; "
                        "say which cubes end on top"
                    )
        if not self.steps and self.sorted_said:
            self.sorted_stated()
        if not self.steps:
            raise refuse("the instruction does not ask to move any cube")
        used = {s.cubes.ref for s in _walk(self.steps) if isinstance(s, SortStep | MoveStep)}
        used |= {s.ref for s in _walk(self.steps) if isinstance(s, ReturnStep)}
        return TaskProgram(
            steps=tuple(_unbind(step, used) for step in self.steps),
            constraints=tuple(self.constraints),
            goals=tuple(self.goals),
            text=self.text,
        )


def _walk(steps: list[Step]) -> list[Step]:
    """Every step, sub-steps of groups included."""
    out: list[Step] = []
    for step in steps:
        out.append(step)
        if isinstance(step, GroupStep):
            out.extend(step.steps)
    return out


def _unbind(step: Step, used: set[str | None]) -> Step:
    """Drop labels no reference uses (the program's JSON stays short)."""
    if isinstance(step, GroupStep):
        subs = tuple(_unbind(s, used) for s in step.steps)
        step = replace(step, steps=subs)  # type: ignore[arg-type]
    if step.bind is not None and step.bind not in used:
        step = replace(step, bind=None)
    return step


def _puts_on(step: SimpleStep | PlaceHeldStep | GoalStep, plate: Target) -> bool:
    """Whether a step may put a cube on ``plate`` (a plate's target): a step whose
    destination is that plate or each cube's own plate, a stack there, or a goal."""
    if isinstance(step, SortStep):
        return True
    if isinstance(step, MoveStep | UnstackStep | ReturnStep | PlaceHeldStep):
        return step.to in (plate, Target.MATCHING, Target.ORIGIN)
    if isinstance(step, StackStep):
        return step.at.value == plate.value
    return isinstance(step, GoalStep)
