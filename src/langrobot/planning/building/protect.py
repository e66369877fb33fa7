"""Protections: cubes or a place an instruction says to leave alone, applied to every step.

"Leave the blue cubes where they are", "do not touch the storage stack", "the right zone
stays as it is" protect something for the whole instruction, whether the note is written
before the clause it limits, after it, or as a sentence of its own. :meth:`Protection.narrow`
narrows one step so that it cannot move what is protected, or refuses when the step names
it (a contradiction) or would be left with nothing to do. A protected place also gets a
goal (it ends with as many cubes as it started with), which, with nothing taken from it,
means nothing is put on it either.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from langrobot.planning.building.terms import refuse
from langrobot.planning.program import (
    GroupStep,
    MoveStep,
    PlaceHeldStep,
    ReturnStep,
    SortStep,
    Source,
    StackStep,
    Step,
    UnstackStep,
)
from langrobot.world.locations import Color, Plate, Zone


@dataclass(frozen=True)
class Protection:
    """Something the instruction keeps where it is."""

    text: str
    """The words that protect it ("the blue cubes", "storage area")."""
    colors: frozenset[Color] = frozenset()
    """Cubes of these colours must not move (empty: no colour is protected)."""
    place: Plate | Zone | None = None
    """Nothing may be taken from or put onto this place."""

    def narrow(self, step: Step) -> Step:
        """``step`` changed so that it leaves the protected cubes alone; raises a refusal
        when it cannot (the step names them, or nothing would be left for it to move)."""
        if isinstance(step, GroupStep):
            subs = tuple(self.narrow(s) for s in step.steps)
            return replace(step, steps=subs)  # type: ignore[arg-type]
        if isinstance(step, PlaceHeldStep):  # the held cube is off its place already
            if self.place is not None and step.to.value == self.place.value:
                raise self._clash(f"puts the held cube on the {self.place.value}")
            return step
        if self.colors:
            return self._narrow_colors(step)
        return self._narrow_place(step)

    def _clash(self, what: str) -> Exception:
        return refuse(
            f"the instruction {what} and also says to leave {self.text!r} where they are: "
            "a contradiction; drop one of the two"
        )

    def _narrow_colors(self, step: Step) -> Step:
        if isinstance(step, SortStep | MoveStep):
            if step.cubes.ref is not None:
                return step  # cubes an earlier (narrowed) step moved
            named = set(step.cubes.colors)
            if named & self.colors:
                raise self._clash(f"moves {'/'.join(sorted(c.value for c in named))} cubes")
            allowed = tuple(c for c in (step.cubes.colors or tuple(Color)) if c not in self.colors)
            if not allowed:
                raise self._clash(f"asks to {step.op} cubes")
            return replace(step, cubes=replace(step.cubes, colors=allowed))
        if isinstance(step, StackStep):
            if set(step.order) & self.colors:
                raise self._clash("builds a stack with them")
            return step
        if isinstance(step, UnstackStep):
            if not step.colors or set(step.colors) & self.colors:
                raise self._clash("takes the tops off stacks that may be them")
            return step
        assert isinstance(step, ReturnStep)
        return step

    def _narrow_place(self, step: Step) -> Step:
        place = self.place
        assert place is not None
        if isinstance(step, SortStep | MoveStep):
            if any(src.covers(place) for src in step.cubes.sources):
                raise self._clash(f"takes cubes from the {place.value}")
            if isinstance(step, MoveStep) and step.to.value == place.value:
                raise self._clash(f"puts cubes on the {place.value}")
            if step.cubes.sources or step.cubes.ref is not None:
                return step
            sources = _sources_except(place)
            return replace(step, cubes=replace(step.cubes, sources=sources))
        if isinstance(step, StackStep):
            if step.at == place or any(src.covers(place) for src in step.sources):
                raise self._clash(f"builds a stack using the {place.value}")
            return step
        if isinstance(step, UnstackStep):
            if place in step.sources or step.to.value == place.value:
                raise self._clash(f"unstacks using the {place.value}")
            return step
        assert isinstance(step, ReturnStep)
        if step.to.value == place.value:
            raise self._clash(f"puts cubes on the {place.value}")
        return step


def _sources_except(place: Plate | Zone) -> tuple[Source, ...]:
    """Every source but ``place``: the other zones (or the surface) and the other plates."""
    if isinstance(place, Zone):
        zones = tuple(Source(z.value) for z in Zone if z != place)
        return zones + tuple(Source(p.value) for p in Plate)
    return (Source.SURFACE,) + tuple(Source(p.value) for p in Plate if p != place)
