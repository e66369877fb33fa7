"""The actions of ``planning/english/phrases.grammar``: captured values -> places, cube
phrases and transfer items.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.frames import Cubes, Place, PlaceKind, Ref, RefKind
from langrobot.planning.grammar_file import Match
from langrobot.planning.lexicon import NOUNS
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for

__all__ = ["ACTIONS"]


# --- places ------------------------------------------------------------------------------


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


def place_origin(m: Match) -> Place:
    """ "where it was", "where they came from": back where the cubes came from."""
    return Place(PlaceKind.ORIGIN)


def place_matching(m: Match) -> Place:
    """ "their planes", "the plane of its own color": each cube's own colour plate."""
    return Place(PlaceKind.MATCHING)


def place_random(m: Match) -> Place:
    """ "a random free position", "a free spot": a random free surface spot."""
    return Place(PlaceKind.RANDOM)


def place_surface(m: Match) -> Place:
    """ "the surface", "the table", "a surface position": any surface zone."""
    return Place(PlaceKind.SURFACE)


def place_storage(m: Match) -> Place:
    """ "storage", "the storage stack", "the yellow plate": the storage plate."""
    return Place(PlaceKind.PLATE, plate=Plate.STORAGE)


def place_on_cube(m: Match, color: Color) -> Place:
    """ "(onto) the red cube": on top of an exposed cube of that colour."""
    return Place(PlaceKind.ON_CUBE, color=color)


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


def place_built(m: Match, where: Place | None) -> Place:
    """ "the mixed stack (on the red plate)": the stack an earlier clause built; where it
    stands is already known from that clause, so the place after it only restates it."""
    return Place(PlaceKind.BUILT)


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


def color_list(m: Match, first: Color, more: list[Color]) -> tuple[Color, ...]:
    """ "red, green and blue": the colours in the order written."""
    return (first, *more)


# --- cube phrases ------------------------------------------------------------------------


def _plural(noun: str) -> bool:
    """A plural noun form ("cubes", "ones"), as :attr:`Token.plural` tells."""
    return NOUNS.get(noun) is not None and noun.endswith("s") and noun != "stack"


def ref_history(m: Match, head: str) -> Cubes:
    """ "the cubes you moved last time": the latest instruction's cubes (``THEM``) or the
    latest move's cube (``IT``), from the cell's move history."""
    kind = RefKind.THEM if _plural(head) else RefKind.IT
    return Cubes(m.text, ref=Ref(kind, past=True))


def ref_it(m: Match) -> Cubes:
    """ "it": the cube of the latest clause."""
    return Cubes(m.text, ref=Ref(RefKind.IT))


def ref_both(m: Match) -> Cubes:
    """ "both", "them both", "both of them": the two cubes of the latest clause."""
    return Cubes(m.text, ref=Ref(RefKind.THEM, count=2))


def ref_them(m: Match, count: int | None = None) -> Cubes:
    """ "them", "all of them", "all three (of them)", "the picked cubes": the cubes of the
    latest clause (so many, when a number is given)."""
    return Cubes(m.text, ref=Ref(RefKind.THEM, count=count))


def ref_that(
    m: Match,
    det: str,
    same: str | None,
    count: int | None,
    color: Color | None,
    storage: str | None,
    head: str,
) -> Cubes:
    """ "that cube", "those two red cubes", "the same cube", "this storage cube": one or
    more cubes of the latest clause (of that colour, from storage)."""
    plural = det in ("those", "these") or _plural(head) or (count or 1) > 1
    source = Place(PlaceKind.PLATE, plate=Plate.STORAGE) if storage else None
    return Cubes(
        m.text,
        ref=Ref(RefKind.THEM if plural else RefKind.IT, color=color, count=count),
        source=source,
    )


def ref_color(m: Match, color: Color) -> Cubes:
    """ "(return) blue (to blue plane)": a bare colour used as a noun (its word as written)."""
    word = m.parser.t[m.parser.i - 1].text
    return Cubes(word, ref=Ref(RefKind.COLOR, color=color))


def exception_colors(m: Match, colors: tuple[Color, ...]) -> tuple[tuple[Color, ...], None]:
    """ "except the blue cubes": the colours excluded."""
    return colors, None


def exception_place(m: Match, where: Place) -> tuple[tuple[Color, ...], Place] | None:
    """ "except the ones in the right zone / on the storage area": every cube but those of
    that zone or plate."""
    if where.kind == PlaceKind.PLATE:
        return (), Place(PlaceKind.ELSEWHERE, plate=where.plate)
    if where.kind != PlaceKind.ZONE or where.zone is None:
        return None
    return (), Place(PlaceKind.ELSEWHERE, zone=where.zone)


def place_under(m: Match) -> Place:
    """ "(the blue cube that was) under it": where the latest clause took its cube from."""
    return Place(PlaceKind.UNDER)


def post_relative(m: Match, where: Place) -> Place | None:
    """ "that is on a plate", "that are in the left zone": a zone, the surface or plates."""
    kinds = (PlaceKind.ZONE, PlaceKind.SURFACE, PlaceKind.PLATE, PlaceKind.STACKS)
    return where if where.kind in kinds else None


def post_of(m: Match, where: Place) -> Place | None:
    """ "of the storage stack", "of each stack", "of the right zone"."""
    kinds = (PlaceKind.PLATE, PlaceKind.STACKS, PlaceKind.EACH, PlaceKind.ZONE)
    return where if where.kind in kinds else None


def post_top_of(m: Match, where: Place) -> Place | None:
    """ "on top of the storage stack (to ...)": a plate or stacks."""
    return where if where.kind in (PlaceKind.PLATE, PlaceKind.STACKS) else None


def post_in(m: Match, where: Place, goes_on: bool | None) -> Place | None:
    """ "in the left zone", "on the table"; a plate only when the phrase goes on ("the
    cube on the red plane to ..."), so that "stage one red cube in storage area" keeps
    its destination."""
    if where.kind in (PlaceKind.ZONE, PlaceKind.SURFACE):
        return where
    if where.kind == PlaceKind.PLATE and goes_on:
        return where
    return None


# --- transfer items ----------------------------------------------------------------------


def appositive_restates(m: Match) -> bool:
    """ ", one on top of the other": what putting several cubes on one plate does anyway."""
    return True


def order_that(m: Match) -> tuple[str]:
    """ "in that order", "respectively": the order written."""
    return ("that",)


def order_any(m: Match) -> tuple[str]:
    """ "in any order": the order is left open."""
    return ("any",)


def order_written(m: Match) -> tuple[str]:
    """ "one by one", "one after another": the order written, unless one was given."""
    return ("written",)


def order_reverse(m: Match) -> tuple[str]:
    """ "in reverse order"."""
    return ("reverse",)


def order_colors(m: Match, colors: tuple[Color, ...]) -> tuple[str, tuple[Color, ...]] | None:
    """ "in order blue, green, red": the colours in that order (at least two)."""
    if len(colors) < 2:
        return None
    return ("colors", colors)


ACTIONS: dict[str, Callable[..., Any]] = {
    fn.__name__: fn
    for fn in (
        place_top_of,
        place_stack_on,
        place_ref,
        place_origin,
        place_matching,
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
        ref_history,
        ref_it,
        ref_both,
        ref_them,
        ref_that,
        ref_color,
        exception_colors,
        exception_place,
        place_under,
        post_relative,
        post_of,
        post_top_of,
        post_in,
        appositive_restates,
        order_that,
        order_any,
        order_written,
        order_reverse,
        order_colors,
    )
}
"""The actions by the name the grammar uses."""
