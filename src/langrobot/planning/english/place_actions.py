"""The actions of ``planning/english/phrases.grammar`` for places: captured values ->
:class:`~langrobot.planning.english.frames.Place` (plates, zones, stacks, "their matching
planes", "where it was") and colour lists.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from langrobot.planning.english.frames import Place, PlaceKind
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import ColorCategory
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for

__all__ = ["ACTIONS"]


def place_top_of(m: Match, inner: Place) -> Place | None:
    """ "(on) top of the red plate / of the stacks / of it": the place itself; "top of"
    anything else (a zone, the surface) names no stack."""
    ok = (PlaceKind.PLATE, PlaceKind.STACKS, PlaceKind.REF)
    return inner if inner.kind in ok else None


def place_stack_on(m: Match, inner: Place) -> Place | None:
    """ "the stack on the storage plate": that plate (its stack); nothing else has one."""
    return inner if inner.kind == PlaceKind.PLATE else None


def place_ref(m: Match) -> Place:
    """ "it", "them", "that": where the cube(s) of the latest clause were put."""
    return Place(PlaceKind.REF)


def place_ref_cube(m: Match, color: Color) -> Place:
    """ "that red cube": where the one cube of the latest clause went, which must be red."""
    return Place(PlaceKind.REF, color=color)


def place_origin(m: Match) -> Place:
    """ "where it was", "where they came from": back where the cubes came from."""
    return Place(PlaceKind.ORIGIN)


def place_matching(m: Match) -> Place:
    """ "their planes", "the plane of its own color": each cube's own colour plate."""
    return Place(PlaceKind.MATCHING)


def place_mismatched(m: Match) -> Place:
    """ "a plate of a different colour", "the wrong plates": a plate of another colour than
    each cube's own."""
    return Place(PlaceKind.MISMATCHED)


def place_random(m: Match) -> Place:
    """ "a random free position", "a free spot": a random free surface spot."""
    return Place(PlaceKind.RANDOM)


def place_surface(m: Match) -> Place:
    """ "the surface", "the table", "a surface position": any surface zone."""
    return Place(PlaceKind.SURFACE)


def place_storage(m: Match) -> Place:
    """ "storage", "the storage stack", "the yellow plate": the storage plate."""
    return Place(PlaceKind.PLATE, plate=Plate.STORAGE)


def place_on_cube(m: Match, determiner: str | None, color: Color) -> Place:
    """ "(onto) a red cube": on top of an exposed cube of that colour; "the red cube" names
    one cube (``definite``: it must be the only one, or the one the instruction moved)."""
    return Place(PlaceKind.ON_CUBE, color=color, definite=determiner == "the")


def place_plates(m: Match, colors: tuple[Color, ...]) -> Place:
    """ "the red plane" (one plate), "the red and blue stacks" (those stacks)."""
    plates = tuple(plate_for(c) for c in colors)
    if len(plates) == 1:
        return Place(PlaceKind.PLATE, plate=plates[0])
    return Place(PlaceKind.STACKS, plates=plates)


def place_zone(m: Match, zone: Zone) -> Place:
    """ "the right zone", "the left side (of the table)"."""
    return Place(PlaceKind.ZONE, zone=zone)


def place_zone_named(m: Match, word: str) -> Place:
    """ "the top zone", "(from) the bottom": the zone named by "top" or "bottom"."""
    return Place(PlaceKind.ZONE, zone=Zone.TOP if word == "top" else Zone.BOTTOM)


def place_any_plate(m: Match) -> Place:
    """ "a plate", "the plates": any of the four plates."""
    return Place(PlaceKind.STACKS, plates=tuple(Plate))


def place_each(m: Match) -> Place:
    """ "each (stack)", "every color plane": one per plate of an antecedent list."""
    return Place(PlaceKind.EACH)


def place_built(m: Match, where: Place | None) -> Place | None:
    """ "the mixed stack (on the red plate)": the stack an earlier clause built. The plate
    after it restates where that stack stands, and the builder checks that it does; any
    other place (a zone) is no place for a stack."""
    if where is None:
        return Place(PlaceKind.BUILT)
    if where.kind != PlaceKind.PLATE or where.plate is None:
        return None
    return Place(PlaceKind.BUILT, plate=where.plate)


def place_color_stacks(m: Match, count: int | None = None) -> Place | None:
    """ "the stacks", "all three stacks", "the color stacks": the three colour stacks (a
    count other than three names stacks the cell does not have)."""
    if count is not None and count != 3:
        return None
    return Place(PlaceKind.STACKS, plates=COLOR_PLATES)


def zone_named(m: Match, word: str) -> Zone:
    """ "top" / "bottom" as a zone."""
    return Zone(word)


def zone_list(m: Match, first: Zone, more: list[Zone]) -> Place | None:
    """ "the left and right zones": several zones at once (at least two)."""
    if not more:
        return None
    return Place(PlaceKind.ZONE, zones=(first, *more))


def colors_of(m: Match, word: Color | ColorCategory) -> tuple[Color, ...]:
    """ "red" (or "red-colored"): that colour; "cool": the category's colours."""
    return word.colors if isinstance(word, ColorCategory) else (word,)


def color_list(
    m: Match, first: tuple[Color, ...], more: list[tuple[Color, ...]]
) -> tuple[Color, ...]:
    """ "red, green and blue", "warm and green": the colours in the order written."""
    return tuple(c for part in (first, *more) for c in part)


def color_order(m: Match, first: Color, more: list[Color]) -> tuple[Color, ...]:
    """ "red, then green, then blue": the colours in the order written."""
    return (first, *more)


# --- cube phrases ------------------------------------------------------------------------


ACTIONS = by_name(
    place_top_of,
    place_stack_on,
    place_ref,
    place_origin,
    place_matching,
    place_mismatched,
    place_random,
    place_surface,
    place_storage,
    place_on_cube,
    place_plates,
    place_zone,
    place_zone_named,
    place_any_plate,
    place_each,
    place_built,
    place_color_stacks,
    zone_named,
    zone_list,
    color_list,
    color_order,
    colors_of,
    place_ref_cube,
)
"""The place actions by the name the grammar uses."""
