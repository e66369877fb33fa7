"""Program values in words a person reads, for refusal reasons: lists as "green and blue"
or "green, then blue", places by their names ("the left zone", "each cube's own plate"),
cube selections without internal labels (issue 23: no field names, ids or reprs)."""

from __future__ import annotations

from collections.abc import Iterable

from langrobot.planning.program.selections import CubeSet
from langrobot.planning.program.vocabulary import HistoryLabel, Source, Target
from langrobot.world.locations import Zone

__all__ = ["at_places_in_words", "cubes_in_words", "in_words", "place_in_words"]

_ZONES = frozenset(z.value for z in Zone)

_SPECIAL_PLACES = {
    Source.SURFACE.value: "the free surface",
    Source.STACKS.value: "the red, green and blue plates",
    Source.PLATES.value: "the plates",
    Target.MATCHING.value: "each cube's own plate",
    Target.RANDOM.value: "a free spot on the table",
    Target.ORIGIN.value: "where each cube was before",
    Target.ON_RED.value: "a red cube",
    Target.ON_GREEN.value: "a green cube",
    Target.ON_BLUE.value: "a blue cube",
}

_HISTORY = {
    HistoryLabel.LAST_MOVE.value: "the cube of the cell's latest move",
    HistoryLabel.LAST_INSTRUCTION.value: "of those the previous instruction moved",
    HistoryLabel.FIRST_MOVE.value: "the first cube the previous instruction moved",
}


def in_words(items: Iterable[str], last: str = "and") -> str:
    """ "green and blue", "red, green or blue"; ``last="then"``: "red, then green, then blue"."""
    words = [str(i) for i in items]
    if last == "then":
        return ", then ".join(words)
    if len(words) <= 1:
        return "".join(words)
    return f"{', '.join(words[:-1])} {last} {words[-1]}"


def place_in_words(place: str) -> str:
    """A source, target, plate or zone by its name: "left" -> "the left zone", "red plane"
    -> "the red plane", "matching" -> "each cube's own plate"."""
    value = str(place)
    if value in _SPECIAL_PLACES:
        return _SPECIAL_PLACES[value]
    if value in _ZONES:
        return f"the {value} zone"
    return f"the {value}"


def at_places_in_words(places: Iterable[str]) -> str:
    """Where cubes lie: "in the left zone", "on the red plane or in the center zone"."""
    return in_words(
        (f"{'in' if str(p) in _ZONES else 'on'} {place_in_words(p)}" for p in places), "or"
    )


def cubes_in_words(cubes: CubeSet) -> str:
    """A cube selection: "green cube from the right zone", "cube from the storage area
    (of those an earlier step moved)"."""
    text = f"{in_words((c.value for c in cubes.colors), 'or')} cube" if cubes.colors else "cube"
    if cubes.sources:
        text += " from " + in_words((place_in_words(s) for s in cubes.sources), "or")
    if cubes.ref:
        text += f" ({_HISTORY.get(cubes.ref, 'of those an earlier step moved')})"
    if cubes.unmoved:
        text += " not yet moved"
    return text
