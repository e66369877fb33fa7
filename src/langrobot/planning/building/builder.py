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

from langrobot.errors import PlanningError
from langrobot.planning.building.constraints import ConstraintRules
from langrobot.planning.building.protect import Protection
from langrobot.planning.building.terms import (
    Binding,
    place_of,
    refuse,
    source_of,
    target_of,
    to_own_plate,
)
from langrobot.planning.english.frames import (
    BuildClause,
    Clause,
    Composite,
    CompositeClause,
    Cubes,
    DescribeClause,
    HeldClause,
    MoveClause,
    NoteClause,
    OrderClause,
    OrderWord,
    Place,
    PlaceKind,
    Ref,
    RefKind,
    SortClause,
    StackSpec,
    Transfer,
)
from langrobot.planning.program import (
    Constraint,
    CountGoal,
    CubeSet,
    GroupStep,
    HistoryLabel,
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
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for
from langrobot.world.state import WorldState


@dataclass
class ProgramBuilder(ConstraintRules):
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

    # --- references -------------------------------------------------------------------

    def resolve(self, cubes: Cubes) -> Binding:
        ref = cubes.ref
        assert ref is not None
        if ref.past:
            past = self.history_binding(cubes)
            if past is None:
                raise refuse(
                    f"{cubes.text!r} refers to an earlier instruction, but the cell's move "
                    "history is empty or unknown"
                )
            return past
        if not self.bindings:
            past = self.history_binding(cubes)
            if past is not None:
                return past
            raise refuse(
                f"{cubes.text!r} refers to cubes, but no earlier clause moved any"
                + ("" if self.history is None else " and the cell's move history is empty")
            )
        if ref.kind == RefKind.STACK:
            for b in reversed(self.bindings):
                if b.built is not None:
                    return b
            raise refuse(f"{cubes.text!r} refers to a stack, but no earlier clause built one")
        if ref.kind == RefKind.COLOR or (ref.kind == RefKind.IT and ref.color is not None):
            color = ref.color
            assert color is not None
            # a clause known to have moved that colour, else one that may have (not a sort)
            for b in reversed(self.bindings):
                if b.colors is not None and color in b.colors:
                    return b
            for b in reversed(self.bindings):
                if b.may_hold(color) and b.count is not None:
                    return b
            for b in reversed(self.bindings):
                if b.may_hold(color):
                    return b
            raise refuse(f"{cubes.text!r}: no earlier clause moved a {color.value} cube")
        last = self.bindings[-1]
        if ref.kind == RefKind.IT:
            if last.built is not None or last.count == 1:
                return last
            how_many = "an unknown number of" if last.count is None else str(last.count)
            raise refuse(
                f"{cubes.text!r} is ambiguous: the clause before ({last.text!r}) moved "
                f"{how_many} cubes"
            )
        if (
            ref.kind == RefKind.THEM
            and last.count is not None
            and last.built is None
            and (ref.count is None and last.count == 1 or (ref.count or 0) > last.count)
        ):
            union = self.union(ref.count)
            if union is not None:
                return union
        if ref.count is not None and last.count is not None and ref.count != last.count:
            raise refuse(
                f"{cubes.text!r} names {ref.count} cubes, but the clause before "
                f"({last.text!r}) moved {last.count}"
            )
        if ref.count is not None and ref.count == 2 and last.count is None:
            raise refuse(f"{cubes.text!r}: the clause before does not say how many cubes it moved")
        return last

    def history_binding(self, cubes: Cubes) -> Binding | None:
        """ "it" / "them" with no antecedent in this instruction: the latest move / the cubes
        the latest instruction moved, from the cell's move history."""
        ref = cubes.ref
        if self.history is None or self.history.empty or ref is None:
            return None
        if ref.kind == RefKind.IT and ref.color is None:
            label = HistoryLabel.LAST_MOVE
        elif ref.kind == RefKind.THEM and ref.color is None:
            label = HistoryLabel.LAST_INSTRUCTION
        else:
            return None
        colors = self.history.colors_of(label)
        if ref.count is not None and ref.count != len(colors):
            raise refuse(
                f"{cubes.text!r} names {ref.count} cubes, but the last instruction on this cell "
                f"moved {len(colors)}"
            )
        return Binding(label.value, len(colors), colors, text=f"the move history ({label.value})")

    def union(self, want: int | None) -> Binding | None:
        """ "both" after two one-cube clauses: group the latest move steps under one label."""
        total, k = 0, 0
        for b in reversed(self.bindings):
            if b.count is None or b.built is not None:
                break
            total += b.count
            k += 1
            if want is not None and total >= want:
                break
        if k < 2 or (want is not None and total != want):
            return None
        popped = self.steps[-k:]
        bound = self.bindings[-k:]
        del self.steps[-k:]
        del self.bindings[-k:]
        subs: list[SimpleStep] = []
        for step in popped:
            subs.extend(step.steps if isinstance(step, GroupStep) else (step,))
        colors: list[Color | None] = []
        for b in bound:
            colors.extend(b.colors if b.colors is not None else [None] * (b.count or 0))
        label = self._label()
        binding = Binding(label, total, tuple(colors), text=" / ".join(b.text for b in bound))
        if self.last_sort is not None and self.last_sort >= len(self.steps):
            self.last_sort = None
        self._add(GroupStep(tuple(subs), ordered=True), binding)
        return binding

    # --- clauses ------------------------------------------------------------------------

    def clause(self, c: Clause) -> None:
        if self.pending is not None and not (isinstance(c, MoveClause) and c.put_only):
            raise refuse(
                f"the instruction says to pick up {self.pending.items[0].cubes.text!r} "
                "but not where to put it"
            )
        if isinstance(c, HeldClause):
            self.place_held(c)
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
            where = "/".join(s.value for s in sources)
            raise refuse(f"{cubes.text!r}: there is no such cube at {where}")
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

    def check_counts(
        self, cubes: Cubes, colors: tuple[Color, ...], sources: tuple[Source, ...]
    ) -> None:
        """Refuse counts the scene cannot meet ("three blue cubes" with two blue cubes)."""
        if cubes.ref is not None:
            return
        what = f"{'/'.join(c.value for c in colors)} " if colors else ""
        if cubes.per_color:
            for col in colors or tuple(Color):
                have = self.color_total((col,))
                if have < (cubes.count or 1):
                    raise refuse(
                        f"{cubes.text!r}: the scene has {have} {col.value} cube(s), "
                        f"{cubes.count or 1} needed"
                    )
            return
        if cubes.count is None:
            return
        total = self.color_total(colors)
        if cubes.count > total:
            raise refuse(
                f"{cubes.text!r} asks for {cubes.count} {what}cube(s), but the scene has only {total}"
            )
        untouched = not self.steps
        if untouched and sources:
            here = self.at_source(colors, sources)
            if cubes.count > here:
                where = "/".join(s.value for s in sources)
                if here == 0:
                    raise refuse(f"{cubes.text!r}: there is no {what}cube at {where}")
                raise refuse(
                    f"{cubes.text!r} asks for {cubes.count} {what}cube(s) from {where}, "
                    f"but there {'is' if here == 1 else 'are'} only {here} there"
                )
        if cubes.exact and not cubes.remaining:
            have = self.at_source(colors, sources) if (untouched and sources) else total
            if sources and not untouched:
                return
            if have != cubes.count:
                raise refuse(
                    f"{cubes.text!r} means {cubes.count} {what}cube(s), but the scene has {have}"
                )

    def move(self, c: MoveClause) -> None:
        if c.recap:
            for it in c.items:
                if it.cubes.ref is not None:
                    self.resolve(it.cubes)
            return
        if c.pick_only:
            self.pending = c
            return
        announced: Cubes | None = None  # "place all three removed cubes ...": checked below
        if c.put_only and self.pending is not None:
            first = c.items[0].cubes
            if first.ref is not None and first.ref.count is not None:
                announced = first
            c = self.merge(self.pending, c)
            self.pending = None
        items = self.expand(c)
        first = items[0].cubes if items else None
        if (
            first is not None
            and first.remaining
            and first.count is not None
            and not self.steps
            and first.ref is None
        ):
            # "the other cube", "the remaining one" with nothing named before it
            raise refuse(f"{first.text!r}: other than which? No cube was named before it")
        for it in items:
            inner = it.cubes.source
            if (
                it.source is not None
                and inner is not None
                and inner.kind not in (PlaceKind.EACH, PlaceKind.UNDER, PlaceKind.BESIDE)
                and inner != it.source
            ):
                # "one bottom cube from the red stack": two places to take one cube from
                raise refuse(
                    f"{it.cubes.text!r} from the {it.source.describe()} names two places "
                    f"({inner.describe()} and {it.source.describe()}); only the top cube of a "
                    "stack can be taken"
                )
        prev = self.last_cubes
        chained = False  # an item goes on top of the one before: the written order holds
        for k, it in enumerate(items):
            if it.cubes.anaphoric and not it.cubes.colors and prev is not None:
                items[k] = it = replace(it, cubes=it.cubes.with_(colors=prev.colors))
            last = self.last_dest
            if (
                k == 0
                and it.cubes.anaphoric
                and it.cubes.top
                and it.source is None
                and it.cubes.source is None
                and last is not None
                and last.kind == PlaceKind.PLATE
            ):
                # "stack the blue cubes on the storage area, then move the top one ...": the
                # top one of those cubes, on the plate they were just put on
                items[k] = it = replace(it, source=last)
            if k > 0 and it.dest is not None and it.dest.kind in (PlaceKind.REF, PlaceKind.LAST):
                # "..., and the green one from the center on top of it": the item before
                before = items[k - 1]
                chained = True
                named = it.dest.color
                if named is not None and before.cubes.colors != (named,):
                    raise refuse(f"'that {named.value} cube': the cube before is not {named.value}")
                dest = before.dest
                one_color = len(before.cubes.colors) == 1
                if dest is not None and dest.kind != PlaceKind.PLATE and one_color:
                    dest = Place(PlaceKind.ON_CUBE, color=before.cubes.colors[0])
                items[k] = it = replace(it, dest=dest)
            if k > 0 and it.source is not None and it.source.kind == PlaceKind.UNDER:
                before_src = items[k - 1].source or items[k - 1].cubes.source
                if before_src is not None and before_src.kind == PlaceKind.PLATE:
                    items[k] = it = replace(it, source=before_src)
            prev = it.cubes
        self.last_cubes = items[-1].cubes
        steps: list[SimpleStep] = []
        colors: list[Color | None] = []
        count: int | None = 0
        for it in items:
            step, n, cols = self.transfer_step(c, it)
            steps.append(step)
            if n is None or count is None:
                count = None
            else:
                count += n
            colors.extend(cols if cols is not None else [None] * (n or 1))
        if (
            announced is not None
            and announced.ref is not None
            and count is not None
            and announced.ref.count != count
        ):
            raise refuse(
                f"{announced.text!r} names {announced.ref.count} cubes, but the clause "
                f"before picks {count}"
            )
        label = self._label()
        text = " / ".join(it.cubes.text for it in c.items)
        binding = Binding(label, count, tuple(colors) if count is not None else None, text=text)
        binding.dest = place_of(self.target(items[-1].dest)) if items[-1].dest else None
        binding.source = items[-1].source or items[-1].cubes.source
        if len(steps) == 1:
            self._add(steps[0], binding)
        else:
            ordered = (
                c.order is not None or chained or any(it.rank is not None for it in c.items[1:])
            )
            self._add(GroupStep(tuple(steps), ordered=ordered), binding)
        self.last_sorting = all(to_own_plate(it) for it in items)
        self.last_dest = items[-1].dest
        cleared = c.clears
        if cleared is not None and (cleared.plate or cleared.zone) is not None:
            self.goals.append(CountGoal(cleared.plate or cleared.zone, 0))  # type: ignore[arg-type]

    def merge(self, pick: MoveClause, put: MoveClause) -> MoveClause:
        """ "unstack one cube from each stack" + "and place each picked cube on random"."""
        if len(put.items) != 1:
            raise refuse("cannot tell which picked cube goes where")
        dest = put.items[0].dest
        if dest is None:
            raise refuse(f"{put.items[0].cubes.text!r}: no destination")
        items = [replace(it, dest=dest) for it in pick.items]
        order, colors = pick.order, pick.order_colors
        if put.order is not None:
            order, colors = put.order, put.order_colors
        return replace(pick, items=items, pick_only=False, order=order, order_colors=colors)

    def expand(self, c: MoveClause) -> list[Transfer]:
        """Split items by parenthesis, "one of each color", "from each stack", colour orders."""
        out: list[Transfer] = []
        for it in c.items:
            if it.dest is None:
                it = replace(it, dest=self.default_dest(c, it))
            cube_src = it.cubes.source
            if (
                it.source is None
                and cube_src
                and cube_src.kind in (PlaceKind.EACH, PlaceKind.UNDER, PlaceKind.BESIDE)
            ):
                it = replace(it, source=cube_src, cubes=it.cubes.with_(source=None))
            if it.cubes.split:
                for n, src in it.cubes.split:
                    out.append(
                        replace(
                            it,
                            cubes=it.cubes.with_(count=n, split=(), text=f"{n} of {it.cubes.text}"),
                            source=src or it.source,
                        )
                    )
                continue
            if it.source is not None and it.source.kind == PlaceKind.EACH:
                plates = c.each or it.source.plates or COLOR_PLATES
                if c.order == OrderWord.COLORS:
                    ordered = tuple(plate_for(col) for col in c.order_colors)
                    if sorted(ordered) != sorted(plates):
                        raise refuse(
                            "the colour order must name each of the stacks 'each' stands for "
                            f"({', '.join(p.value for p in plates)}) once"
                        )
                    plates = ordered
                for p in plates:
                    out.append(replace(it, source=Place(PlaceKind.PLATE, plate=p)))
                continue
            if it.cubes.per_color:
                cols = it.cubes.colors or tuple(Color)
                if c.order == OrderWord.COLORS:
                    if sorted(c.order_colors) != sorted(cols):
                        raise refuse(
                            f"the colour order must name each colour of {it.cubes.text!r} once"
                        )
                    cols = c.order_colors
                for col in cols:
                    out.append(
                        replace(
                            it,
                            cubes=it.cubes.with_(
                                per_color=False, colors=(col,), count=it.cubes.count or 1
                            ),
                        )
                    )
                continue
            if it.cubes.ref is not None and c.order == OrderWord.COLORS:
                ref = it.cubes.ref
                if ref.kind == RefKind.IT and self.bindings and self.bindings[-1].built:
                    ref = replace(ref, kind=RefKind.STACK)
                named = self.resolve(it.cubes.with_(ref=ref)).colors
                if (
                    named is not None
                    and None not in named
                    and sorted(named) != sorted(c.order_colors)
                ):
                    raise refuse(
                        f"the order {', '.join(col.value for col in c.order_colors)} does not "
                        f"match the cubes {it.cubes.text!r} names "
                        f"({', '.join(col.value for col in named if col)})"
                    )
                for col in c.order_colors:
                    out.append(
                        replace(
                            it,
                            cubes=it.cubes.with_(
                                ref=replace(
                                    it.cubes.ref,
                                    color=col,
                                    kind=RefKind.COLOR
                                    if it.cubes.ref.kind != RefKind.STACK
                                    else RefKind.STACK,
                                )
                            ),
                        )
                    )
                continue
            if c.order == OrderWord.COLORS:
                # "move the cubes to storage in order blue, green, red": every cube of each
                # colour in turn; an order that does not name each colour once is refused
                cols = [
                    col for col in it.cubes.colors or tuple(Color) if col not in it.cubes.exclude
                ]
                if it.cubes.count is not None or sorted(c.order_colors) != sorted(cols):
                    raise refuse(
                        f"the order {', '.join(col.value for col in c.order_colors)} does not "
                        f"name each colour of {it.cubes.text!r} once"
                    )
                for col in c.order_colors:
                    out.append(replace(it, cubes=it.cubes.with_(colors=(col,), exclude=())))
                continue
            out.append(it)
        ranked = [k for k, it in enumerate(out) if it.rank is not None]
        if len(ranked) > 1:
            out.sort(key=lambda it: it.rank if it.rank is not None else 50)
        elif ranked:
            # one item with "first"/"last": it must agree with where it is written
            k, rank = ranked[0], out[ranked[0]].rank
            word = {1: "first", 2: "second", 3: "third", 99: "last"}.get(rank or 0, "first")
            # "first" after the last item can qualify the whole clause ("move one red cube and
            # one green cube to storage first")
            fits = {1: k in (0, len(out) - 1), 2: k == 1, 3: k == 2}.get(
                rank or 0, k == len(out) - 1
            )
            if rank == 99 and k == len(out) - 1:
                self.marked_last = (len(self.steps), f"{out[k].cubes.text} last")
            elif len(out) == 1 and rank in (2, 3) or len(out) > 1 and not fits:
                raise refuse(
                    f"'{out[k].cubes.text} {word}' contradicts the order the items are written in"
                )
        return out

    def default_dest(self, c: MoveClause, it: Transfer) -> Place:
        if c.verb == "stage":
            return Place(PlaceKind.PLATE, plate=Plate.STORAGE)
        if c.verb in ("return", "restore"):
            # back to the plate it was taken from when the text says so, else its own plate
            ref = it.cubes.ref
            if ref is None and it.cubes.definite and len(it.cubes.colors) == 1:
                ref = Ref(RefKind.COLOR, color=it.cubes.colors[0])
            if ref is not None and self.bindings:
                try:
                    b = self.resolve(it.cubes.with_(ref=ref))
                except PlanningError:
                    b = None
                if b is not None and b.source is not None and b.source.kind == PlaceKind.PLATE:
                    return Place(PlaceKind.ORIGIN)
            return Place(PlaceKind.MATCHING)
        if self.sorting or (
            self.last_dest is not None and self.last_dest.kind == PlaceKind.MATCHING
        ):
            return Place(PlaceKind.MATCHING)
        raise refuse(f"the instruction does not say where {it.cubes.text!r} should go")

    def transfer_step(
        self, c: MoveClause, it: Transfer
    ) -> tuple[SimpleStep, int | None, list[Color | None] | None]:
        """One item -> one step, its cube count and colours (as far as the text says)."""
        assert it.dest is not None
        to = self.target(it.dest)
        cubes = it.cubes
        if cubes.ref is not None and cubes.ref.kind == RefKind.COLOR:
            color = cubes.ref.color
            assert color is not None
            if not any(b.may_hold(color) for b in self.bindings if b.selection is None):
                # "then put blue on top": no earlier clause moved a blue cube, so a blue cube;
                # "put the blues on the blue plate": a plural colour noun is every cube of it
                plural = cubes.text.endswith("s")
                cubes = Cubes(cubes.text, count=None if plural else 1, colors=(color,))
        if cubes.ref is not None:
            return self.ref_step(c, it, cubes, to)
        src = it.source or cubes.source
        if src is not None and src.kind == PlaceKind.BUILT:
            b = self.resolve(cubes.with_(ref=Ref(RefKind.STACK)))
            self._built_where_said(src, b)
            if cubes.count is None and not cubes.colors:
                return ReturnStep(b.label, to=to), b.count, None
            cs = CubeSet(colors=cubes.colors, ref=b.label)
            return MoveStep(to, cubes.count or "all", cs), cubes.count, None
        if src is None and cubes.top:
            src = Place(PlaceKind.STACKS, plates=COLOR_PLATES)
        sources = self.sources(src) if src is not None else ()
        colors = cubes.colors or tuple(col for col in Color if col not in cubes.exclude)
        if not cubes.colors and not cubes.exclude:
            colors = ()
        plain = not (cubes.remaining or cubes.top or sources)
        if cubes.anaphoric and not cubes.definite:
            plain = False
        if cubes.definite and cubes.count == 1 and plain:
            if len(colors) == 1 and any(b.may_hold(colors[0]) for b in self.bindings):
                ref = Cubes(cubes.text, ref=Ref(RefKind.COLOR, color=colors[0]))
                return self.ref_step(c, it, ref, to)
            have = self.color_total(colors)
            if have > 1 and not cubes.exact:
                raise refuse(
                    f"{cubes.text!r} is ambiguous: the scene has {have} such cubes; "
                    "say which one (by zone or stack) or say 'one'"
                )
        if colors and self.color_total(colors) == 0:
            raise refuse(
                f"{cubes.text!r}: the scene has no {' or '.join(col.value for col in colors)} cube"
            )
        self.check_counts(cubes, colors, sources)
        self.check_over(it)
        n = cubes.count
        if (
            src is not None
            and src.kind == PlaceKind.PLATE
            and src.plate is not None
            and n == 1
            and len(colors) <= 1
        ):
            return UnstackStep((src.plate,), 1, to, colors), 1, [colors[0] if colors else None]
        cs = CubeSet(colors=colors, sources=sources, unmoved=cubes.remaining)
        step = MoveStep(to, n if n is not None else "all", cs)
        cols: list[Color | None] | None = None
        if n is not None and len(colors) == 1:
            cols = [colors[0]] * n
        return step, n, cols

    def ref_step(
        self, c: MoveClause, it: Transfer, cubes: Cubes, to: Target
    ) -> tuple[SimpleStep, int | None, list[Color | None] | None]:
        """A step moving cubes an earlier clause named ("it", "them", "blue", "those cubes")."""
        ref = cubes.ref
        assert ref is not None
        if ref.kind == RefKind.IT and self.bindings and self.bindings[-1].built:
            cubes = cubes.with_(ref=replace(ref, kind=RefKind.STACK))
        b = self.resolve(cubes)
        colors = (ref.color,) if ref.color else cubes.colors
        n = b.count_of(colors[0]) if len(colors) == 1 else (b.count if not colors else None)
        if ref.count is not None:
            n = ref.count
        src = it.source or cubes.source
        if src is not None and src.kind == PlaceKind.BUILT:
            self._built_where_said(src, b)
            src = None
        if b.selection is not None:
            cs = replace(b.selection, colors=colors or b.selection.colors)
            if src is not None:
                cs = replace(cs, sources=self.sources(src))
            return MoveStep(to, n if n is not None else "all", cs), n, None
        order = RefOrder.ANY
        if c.order == OrderWord.REVERSE:
            order = RefOrder.REVERSE
        elif c.order == OrderWord.IN_THAT_ORDER and len(c.items) == 1:
            order = RefOrder.AS_BOUND
        if src is None:
            step: SimpleStep = ReturnStep(b.label, to=to, order=order, colors=colors)
        else:
            cs = CubeSet(colors=colors, sources=self.sources(src), ref=b.label)
            step = MoveStep(to, n if n is not None else "all", cs, order=order)
        cols: list[Color | None] | None = None
        if n is not None:
            cols = [colors[0] if len(colors) == 1 else None] * n
        return step, n, cols

    def target(self, place: Place) -> Target:
        """A destination phrase -> program target ("onto it" uses the latest clause)."""
        if place.kind == PlaceKind.ON_CUBE and place.definite and place.color is not None:
            place = self._the_cube_to_land_on(place.color)
        if place.kind not in (PlaceKind.REF, PlaceKind.LAST):
            return target_of(place)
        for b in reversed(self.bindings):
            if b.selection is not None:
                continue
            if place.color is not None and (b.count != 1 or b.colors != (place.color,)):
                raise refuse(
                    f"'that {place.color.value} cube': the clause before did not move one "
                    f"{place.color.value} cube"
                )
            if b.built is not None:
                return target_of(Place(PlaceKind.PLATE, plate=b.built))
            dest = b.dest
            if dest is not None and dest.kind == PlaceKind.PLATE:
                return target_of(dest)
            known = {col for col in (b.colors or ()) if col is not None}
            if b.count == 1 and len(known) == 1:
                color = known.pop()
                if dest is not None and dest.kind == PlaceKind.MATCHING:
                    return target_of(Place(PlaceKind.PLATE, plate=plate_for(color)))
                return target_of(Place(PlaceKind.ON_CUBE, color=color))
            break
        raise refuse("cannot tell where 'on top of it' is: the clause before has no single place")

    @staticmethod
    def _built_where_said(place: Place, b: Binding) -> None:
        """ "the mixed stack on the blue plate": refused when that stack stands elsewhere."""
        if place.plate is not None and b.built is not None and place.plate != b.built:
            raise refuse(
                f"'the stack on the {place.plate.value}': the stack this refers to was built "
                f"on the {b.built.value}"
            )

    def _the_cube_to_land_on(self, color: Color) -> Place:
        """ "(onto) the green cube": the green cube an earlier clause moved, if one did (then
        where it went); else the only green cube of the scene. With several and none moved,
        the text does not say which: refused (before, any exposed one was taken)."""
        for b in reversed(self.bindings):
            if b.selection is None and b.count == 1 and b.colors == (color,):
                return Place(PlaceKind.REF, color=color)
        n = self.color_total((color,))
        if n > 1:
            raise refuse(
                f"'the {color.value} cube' to put a cube on is ambiguous: there are {n} "
                f"{color.value} cubes; say which one, or 'a {color.value} cube' for any"
            )
        return Place(PlaceKind.ON_CUBE, color=color)

    def sources(self, place: Place) -> tuple[Source, ...]:
        """A source phrase -> program sources ("that was under it" uses the latest clause)."""
        if place.kind == PlaceKind.UNDER:
            for b in reversed(self.bindings):
                if b.source is not None and b.source.kind == PlaceKind.PLATE:
                    return source_of(b.source)
                break
            raise refuse("'under it' only makes sense after taking a cube off a plate's stack")
        if place.kind == PlaceKind.BESIDE:
            for b in reversed(self.bindings):
                if b.source is not None and b.source.kind == PlaceKind.ZONE:
                    return source_of(b.source)
                break
            raise refuse("'next to it' only makes sense after taking a cube from a zone")
        return source_of(place)

    def check_over(self, it: Transfer) -> None:
        """ "on the blue plane, on top of the green one": checkable while nothing has moved."""
        if it.over is None or it.dest is None or it.dest.plate is None or self.steps:
            return
        stack = self.state.stack(it.dest.plate)
        top = self.state.color_of(stack[-1]) if stack else None
        if top != it.over:
            found = f"a {top.value} cube" if top else "nothing"
            raise refuse(
                f"the {it.dest.plate.value} has {found} on top, not a {it.over.value} cube"
            )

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
                    f"{', '.join(col.value for col in spec.colors)}"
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
        if self.pending is not None:
            raise refuse(
                f"the instruction says to pick up {self.pending.items[0].cubes.text!r} "
                "but not where to put it"
            )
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
