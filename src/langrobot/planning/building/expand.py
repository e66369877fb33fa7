"""Program building: the items of a move clause expanded into one item per step.

A mixin of :class:`~langrobot.planning.building.builder.ProgramBuilder`.
:meth:`ExpansionRules.expand` gives each item its destination (:meth:`~ExpansionRules._placed`),
splits it (:meth:`~ExpansionRules._expand_item`: a parenthesis, "from each stack", "one of
each colour", a colour order over a reference or over cubes), and checks the ranks
written ("first", "last") against where the items are (:meth:`~ExpansionRules._check_ranks`).
"""

from __future__ import annotations

from dataclasses import replace

from langrobot.planning.building.state import BuilderState
from langrobot.planning.building.terms import (
    refuse,
)
from langrobot.planning.english.frames import (
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    RefKind,
    Transfer,
)
from langrobot.world.locations import COLOR_PLATES, Color, plate_for


class ExpansionRules(BuilderState):
    """The expansion of a move clause's items (mixed into the program builder, which
    defines the state, ``default_dest`` and ``resolve``)."""

    def expand(self, c: MoveClause) -> list[Transfer]:
        """Split items by parenthesis, "one of each color", "from each stack", colour orders."""
        out: list[Transfer] = []
        for it in c.items:
            out.extend(self._expand_item(c, self._placed(c, it)))
        self._check_ranks(out)
        return out

    def _placed(self, c: MoveClause, it: Transfer) -> Transfer:
        """The item with a destination (the clause's default when none is written), and
        with a source of "each", "under it" or "next to it" taken out of its cube phrase."""
        if it.dest is None:
            it = replace(it, dest=self.default_dest(c, it))
        cube_src = it.cubes.source
        if (
            it.source is None
            and cube_src
            and cube_src.kind in (PlaceKind.EACH, PlaceKind.UNDER, PlaceKind.BESIDE)
        ):
            it = replace(it, source=cube_src, cubes=it.cubes.with_(source=None))
        return it

    def _expand_item(self, c: MoveClause, it: Transfer) -> list[Transfer]:
        """The items one item stands for (the first way of splitting it that applies)."""
        if it.cubes.split:
            return split_by_parenthesis(it)
        if it.source is not None and it.source.kind == PlaceKind.EACH:
            return from_each_stack(c, it)
        if it.cubes.per_color:
            return one_of_each_color(c, it)
        if it.cubes.ref is not None and c.order == OrderWord.COLORS:
            return self._reference_by_color(c, it)
        if c.order == OrderWord.COLORS:
            return by_color_order(c, it)
        return [it]

    def _reference_by_color(self, c: MoveClause, it: Transfer) -> list[Transfer]:
        """ "put them on the blue plate in order red, green": the cubes referred to, one
        colour after the other; the order must name the colours they are."""
        assert it.cubes.ref is not None
        ref = it.cubes.ref
        if ref.kind == RefKind.IT and self.bindings and self.bindings[-1].built:
            ref = replace(ref, kind=RefKind.STACK)
        named = self.resolve(it.cubes.with_(ref=ref)).colors
        if named is not None and None not in named and sorted(named) != sorted(c.order_colors):
            raise refuse(
                f"the order {', '.join(col.value for col in c.order_colors)} does not "
                f"match the cubes {it.cubes.text!r} names "
                f"({', '.join(col.value for col in named if col)})"
            )
        kind = RefKind.COLOR if it.cubes.ref.kind != RefKind.STACK else RefKind.STACK
        return [
            replace(it, cubes=it.cubes.with_(ref=replace(it.cubes.ref, color=col, kind=kind)))
            for col in c.order_colors
        ]

    def _check_ranks(self, out: list[Transfer]) -> None:
        """Items with ranks ("first", "second", "last") in the order they give (in place);
        one ranked item must agree with where it is written."""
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


def split_by_parenthesis(it: Transfer) -> list[Transfer]:
    """ "two red cubes (one from center and one from right)": one item per part."""
    return [
        replace(
            it,
            cubes=it.cubes.with_(count=n, split=(), text=f"{n} of {it.cubes.text}"),
            source=src or it.source,
        )
        for n, src in it.cubes.split
    ]


def from_each_stack(c: MoveClause, it: Transfer) -> list[Transfer]:
    """ "one cube from each stack": one item per plate, in the colour order if one is given
    (it must name each of those stacks once)."""
    assert it.source is not None
    plates = c.each or it.source.plates or COLOR_PLATES
    if c.order == OrderWord.COLORS:
        ordered = tuple(plate_for(col) for col in c.order_colors)
        if sorted(ordered) != sorted(plates):
            raise refuse(
                "the colour order must name each of the stacks 'each' stands for "
                f"({', '.join(p.value for p in plates)}) once"
            )
        plates = ordered
    return [replace(it, source=Place(PlaceKind.PLATE, plate=p)) for p in plates]


def one_of_each_color(c: MoveClause, it: Transfer) -> list[Transfer]:
    """ "one cube of each colour": one item per colour, in the colour order if one is given
    (it must name each colour once)."""
    cols = it.cubes.colors or tuple(Color)
    if c.order == OrderWord.COLORS:
        if sorted(c.order_colors) != sorted(cols):
            raise refuse(f"the colour order must name each colour of {it.cubes.text!r} once")
        cols = c.order_colors
    return [
        replace(
            it,
            cubes=it.cubes.with_(per_color=False, colors=(col,), count=it.cubes.count or 1),
        )
        for col in cols
    ]


def by_color_order(c: MoveClause, it: Transfer) -> list[Transfer]:
    """ "move the cubes to storage in order blue, green, red": every cube of each colour in
    turn; an order that does not name each colour once is refused."""
    cols = [col for col in it.cubes.colors or tuple(Color) if col not in it.cubes.exclude]
    if it.cubes.count is not None or sorted(c.order_colors) != sorted(cols):
        raise refuse(
            f"the order {', '.join(col.value for col in c.order_colors)} does not "
            f"name each colour of {it.cubes.text!r} once"
        )
    return [replace(it, cubes=it.cubes.with_(colors=(col,), exclude=())) for col in c.order_colors]
