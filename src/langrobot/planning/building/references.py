"""Program building: what the words of a clause refer to.

A mixin of :class:`~langrobot.planning.building.builder.ProgramBuilder`: references to
the cubes of earlier clauses ("it", "them", "both", "blue", "that mixed stack") or of the
cell's move history, and places that depend on them ("onto it", "the one under it", "the
green cube" to land on), resolved to bindings, program targets and sources.
"""

from __future__ import annotations

from langrobot.planning.building.state import BuilderState
from langrobot.planning.building.terms import (
    Binding,
    refuse,
    source_of,
    target_of,
)
from langrobot.planning.english.frames import (
    Cubes,
    Place,
    PlaceKind,
    RefKind,
)
from langrobot.planning.program import (
    GroupStep,
    HistoryLabel,
    SimpleStep,
    Source,
    Target,
)
from langrobot.world.locations import Color, Plate, plate_for


class ReferenceRules(BuilderState):
    """References and the places they name (mixed into the program builder, which defines
    the state and ``_add``, ``_label`` and ``color_total``)."""

    def resolve(self, cubes: Cubes) -> Binding:
        ref = cubes.ref
        assert ref is not None
        if ref.past and ref.recent and any(b.selection is None for b in self.bindings):
            raise refuse(
                f"{cubes.text!r}: the cubes an earlier clause of this instruction moved, or "
                "the latest move before this instruction? Say 'it' for the first, or give "
                "the latest move its own instruction"
            )
        if ref.past and ref.first and any(b.selection is None for b in self.bindings):
            raise refuse(
                f"{cubes.text!r}: the first cube this instruction moved, or the first move of "
                "the latest instruction before it? Say which cube"
            )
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
        if ref.first:
            if self.history.instructions > 1:
                raise refuse(
                    f"{cubes.text!r}: the first cube of the latest instruction, or the first "
                    "the cell's move history holds (it holds several instructions)? Say "
                    "which cube"
                )
            label = HistoryLabel.FIRST_MOVE
        elif ref.kind == RefKind.IT and ref.color is None:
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
        if place.color is None and not any(b.selection is None for b in self.bindings):
            return target_of(self._on_history_top())
        raise refuse("cannot tell where 'on top of it' is: the clause before has no single place")

    def _on_history_top(self) -> Place:
        """ "on top of it / them" with no earlier clause: the plate on which the cubes of the
        latest instruction stand, the latest moved on top (the same plate for "it", the
        latest move's cube, and "them", the latest instruction's cubes)."""
        if self.history is None or self.history.empty:
            raise refuse(
                "cannot tell where 'on top of it' is: no earlier clause and no earlier "
                "instruction moved a cube"
            )
        self.history.check_against(self.state, HistoryLabel.LAST_INSTRUCTION.value)
        cubes = self.history.labels.get(HistoryLabel.LAST_INSTRUCTION.value, ())
        last = self.history.labels.get(HistoryLabel.LAST_MOVE.value, ())
        places = {self.state.location_of(c) for c in cubes}
        where = places.pop() if len(places) == 1 else None
        if not isinstance(where, Plate):
            raise refuse(
                "cannot tell where 'on top of it' is: the cubes the latest instruction moved "
                "are not on one plate"
            )
        if self.state.stack(where)[-1:] != list(last):
            raise refuse(
                f"'on top of it': the cube moved last is no longer on top of the {where.value}"
            )
        return Place(PlaceKind.PLATE, plate=where)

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
