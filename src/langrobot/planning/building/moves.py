"""Program building for move clauses: items -> steps, bound for later references.

A mixin of :class:`~langrobot.planning.building.builder.ProgramBuilder`. :meth:`MoveRules.move`
runs in named steps: a pick waiting for its put is merged (:meth:`~MoveRules._with_pending_pick`),
the items are expanded (:mod:`langrobot.planning.building.expand`) and checked
(:meth:`~MoveRules._check_items`), each item takes what it refers to from the item before
(:meth:`~MoveRules._chain_items`), becomes one step (:meth:`~MoveRules.transfer_step`), and the
steps are bound under one label (:meth:`~MoveRules._bind_move`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from langrobot.errors import PlanningError
from langrobot.planning.building.state import BuilderState
from langrobot.planning.building.terms import (
    Binding,
    OpenError,
    OpenSlot,
    place_of,
    refuse,
    to_own_plate,
)
from langrobot.planning.english.frames import (
    Cubes,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    Ref,
    RefKind,
    Transfer,
)
from langrobot.planning.program import (
    CountGoal,
    CubeSet,
    GoalStep,
    GroupStep,
    MoveStep,
    RefOrder,
    ReturnStep,
    SimpleStep,
    SortedGoal,
    Source,
    Target,
    UnstackStep,
)
from langrobot.planning.program.phrasing import at_places_in_words, in_words, place_in_words
from langrobot.world.locations import COLOR_PLATES, Color, Plate


class MoveRules(BuilderState):
    """Move clauses (mixed into the program builder, which defines the state and
    ``_add``, ``_label``, ``color_total``, ``at_source``, ``expand`` and the reference
    rules)."""

    def move(self, c: MoveClause) -> None:
        """A move clause -> one step (a group for several items), bound for references."""
        if c.recap:
            self._recap(c)
            return
        if c.pick_only:
            self.pending = c
            return
        c, announced = self._with_pending_pick(c)
        items = self.expand(c)
        self._check_items(items)
        chained = self._chain_items(items)
        if any(it.dest is not None and it.dest.kind == PlaceKind.MISMATCHED for it in items):
            self._add(mismatched_goal(items, self.color_total), None)
            return
        self.last_cubes = items[-1].cubes
        steps, count, colors = self._item_steps(c, items)
        self._check_announced(announced, count)
        self._bind_move(c, items, steps, count, colors, chained)

    def _recap(self, c: MoveClause) -> None:
        """A clause that restates moves already written: it moves nothing, but what it
        refers to must resolve."""
        for it in c.items:
            if it.cubes.ref is not None:
                self.resolve(it.cubes)

    def _with_pending_pick(self, c: MoveClause) -> tuple[MoveClause, Cubes | None]:
        """A put after a pick ("pick up ..., and place ...") merged with it, and the cube
        phrase of the put when it says how many it places ("place all three removed cubes
        ...": checked against the pick's count by :meth:`_check_announced`)."""
        announced: Cubes | None = None
        if c.put_only and self.pending is not None:
            first = c.items[0].cubes
            if first.ref is not None and first.ref.count is not None:
                announced = first
            c = self.merge(self.pending, c)
            self.pending = None
        return c, announced

    def _check_items(self, items: list[Transfer]) -> None:
        """Refuse items that need an antecedent there is not, or name two sources."""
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

    def _chain_items(self, items: list[Transfer]) -> bool:
        """Each item completed from the one before it (in place): the colours of "the other
        one", the plate of "the top one", "on top of it", "the one under it". True when an
        item goes on top of the one before (then the written order holds)."""
        prev = self.last_cubes
        chained = False
        for k, it in enumerate(items):
            it = _with_antecedent_colors(it, prev)
            if k == 0:
                it = _on_last_plate(it, self.last_dest)
            else:
                it, onto = _onto_item_before(it, items[k - 1])
                chained = chained or onto
                it = _under_item_before(it, items[k - 1])
            items[k] = it
            prev = it.cubes
        return chained

    def _item_steps(
        self, c: MoveClause, items: list[Transfer]
    ) -> tuple[list[SimpleStep], int | None, list[Color | None]]:
        """One step per item, the number of cubes they move (None: as many as there are)
        and their colours as far as the text says."""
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
        return steps, count, colors

    @staticmethod
    def _check_announced(announced: Cubes | None, count: int | None) -> None:
        """ "place all three removed cubes": the put must place as many as the pick took."""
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

    def _bind_move(
        self,
        c: MoveClause,
        items: list[Transfer],
        steps: list[SimpleStep],
        count: int | None,
        colors: list[Color | None],
        chained: bool,
    ) -> None:
        """Add the steps (one, or a group) under one label, and remember where they went."""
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
                where = in_words((place_in_words(s) for s in sources), "or")
                if here == 0:
                    places = at_places_in_words(sources)
                    raise refuse(f"{cubes.text!r}: there is no {what}cube {places}")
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
        raise OpenError(
            f"the instruction does not say where {it.cubes.text!r} should go",
            OpenSlot.DESTINATION,
            it.cubes.text,
            it.cubes.colors,
        )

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
                raise OpenError(
                    f"{cubes.text!r} is ambiguous: the scene has {have} such cubes; "
                    "say which one (by zone or stack) or say 'one'",
                    OpenSlot.WHICH_CUBE,
                    cubes.text,
                    colors,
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


def _with_antecedent_colors(it: Transfer, prev: Cubes | None) -> Transfer:
    """ "the other one" with no colour of its own: the colours of the phrase before."""
    if it.cubes.anaphoric and not it.cubes.colors and prev is not None:
        return replace(it, cubes=it.cubes.with_(colors=prev.colors))
    return it


def _on_last_plate(it: Transfer, last: Place | None) -> Transfer:
    """ "stack the blue cubes on the storage area, then move the top one ...": the top one
    of those cubes, on the plate they were just put on (the first item of a clause)."""
    if (
        it.cubes.anaphoric
        and it.cubes.top
        and it.source is None
        and it.cubes.source is None
        and last is not None
        and last.kind == PlaceKind.PLATE
    ):
        return replace(it, source=last)
    return it


def _onto_item_before(it: Transfer, before: Transfer) -> tuple[Transfer, bool]:
    """ "..., and the green one from the center on top of it": where the item before
    went (on its cube, when it went to a zone). True when the item goes onto it."""
    if it.dest is None or it.dest.kind not in (PlaceKind.REF, PlaceKind.LAST):
        return it, False
    named = it.dest.color
    if named is not None and before.cubes.colors != (named,):
        raise refuse(f"'that {named.value} cube': the cube before is not {named.value}")
    dest = before.dest
    one_color = len(before.cubes.colors) == 1
    if dest is not None and dest.kind != PlaceKind.PLATE and one_color:
        dest = Place(PlaceKind.ON_CUBE, color=before.cubes.colors[0])
    return replace(it, dest=dest), True


def _under_item_before(it: Transfer, before: Transfer) -> Transfer:
    """ "the blue cube that was under it": the plate the item before was taken from."""
    if it.source is None or it.source.kind != PlaceKind.UNDER:
        return it
    before_src = before.source or before.cubes.source
    if before_src is not None and before_src.kind == PlaceKind.PLATE:
        return replace(it, source=before_src)
    return it


def mismatched_goal(
    items: list[Transfer], color_total: Callable[[tuple[Color, ...]], int]
) -> GoalStep:
    """ "put the cubes on plates of a different colour": the end state, every selected cube
    on a plate of another colour (a goal step: the solver chooses the plates). Only whole
    colours, or every cube, can be selected so ("the red cube" when the scene has one:
    ``color_total`` counts the scene's cubes of some colours)."""
    colors: list[Color] = []
    for it in items:
        cubes = it.cubes
        if it.dest is None or it.dest.kind != PlaceKind.MISMATCHED:
            raise refuse(
                f"{cubes.text!r} goes to the {it.dest.describe() if it.dest else 'same place'}"
                " in a clause that puts cubes on plates of another colour; say that part in "
                "a sentence of its own"
            )
        if (
            cubes.ref is not None
            or (cubes.count is not None and cubes.count != color_total(cubes.colors))
            or cubes.remaining
            or cubes.top
            or cubes.exclude
            or it.source is not None
            or cubes.source is not None
        ):
            raise refuse(
                f"{cubes.text!r} on a plate of another colour: only every cube, or every "
                "cube of some colours, can be put so (say 'the red cubes', 'every cube')"
            )
        if not cubes.colors:
            return GoalStep((SortedGoal(mismatched=True),))
        colors.extend(col for col in cubes.colors if col not in colors)
    return GoalStep((SortedGoal(colors=tuple(colors), mismatched=True),))
