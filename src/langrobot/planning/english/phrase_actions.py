"""The actions of ``planning/english/phrases.grammar``: captured values -> places, cube
phrases and transfer items.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.english.frames import Cubes, Place, PlaceKind, Ref, RefKind, Transfer
from langrobot.planning.english.phrases import (
    Addition,
    PhraseParser,
    apply_prepositions,
    distribute,
)
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import NOUNS, Kind
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for

__all__ = ["ACTIONS", "PHRASES", "apply_prepositions", "distribute"]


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


def place_ref_cube(m: Match, color: Color) -> Place:
    """ "that red cube": where the one cube of the latest clause went, which must be red."""
    return Place(PlaceKind.REF, color=color)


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


def sel_everything(m: Match, other: str | None) -> Cubes:
    """ "everything"; "everything else": what "the rest" means."""
    if other:
        return Cubes("everything else", remaining=True)
    return Cubes("everything")


def sel_everything_but(m: Match, exception: tuple[tuple[Color, ...], Place | None]) -> Cubes:
    """ "everything except the blue cubes", "all but the ones in the right zone"."""
    excluded, elsewhere = exception
    return Cubes(m.text, exclude=excluded, source=elsewhere)


def sel_all(m: Match) -> Cubes:
    """ "(sort) all.": every cube."""
    return Cubes("all")


def det_possessive(m: Match) -> str:
    """ "its", "their": one per plate of an antecedent list of stacks."""
    return "possessive"


def det_the(m: Match, only: str | None) -> str:
    """ "the"; "the only": exactly one."""
    return "the_only" if only else "the"


def det_a(m: Match) -> str:
    """ "a", "an": one."""
    return "a"


def quantity(m: Match, what: str, count: int | None = None) -> tuple[str, int | None]:
    """ "at least two" (``least``), "all (three)" (``all``), "both", "two" (``number``),
    "(the) third (one)" (``ordinal``)."""
    return what, count


def of_each(m: Match) -> str:
    """ "of its / of their": one per plate of an antecedent list of stacks."""
    return "each"


def of_the(m: Match) -> str:
    """ "of the": the phrase is definite."""
    return "the"


def adj_cons(
    m: Match, first: tuple[str, Any], more: list[tuple[str, Any]] | None
) -> list[tuple[str, Any]]:
    """An adjective and the ones after it."""
    return [first, *(more or [])]


def adj_spoilt(m: Match) -> list[tuple[str, Any]]:
    """A word that spoils the phrase (a second colour, "non" without a colour)."""
    return [("spoilt", None)]


def adj_number(m: Match, count: int) -> tuple[str, Any]:
    """A number among the adjectives: "the red two cubes"."""
    return ("number", count)


def adj_colors(m: Match, colors: tuple[Color, ...]) -> tuple[str, Any]:
    """ "red", "red and green": the colours."""
    return ("colors", colors)


def adj_non(m: Match, color: Color) -> tuple[str, Any]:
    """ "non-red": every colour but this one."""
    return ("non", color)


def adj(m: Match, what: str) -> tuple[str, Any]:
    """ "top", "remaining" / "other", "storage", "surface"."""
    return (what, None)


def adj_zone(m: Match, zone: Zone) -> tuple[str, Any]:
    """ "center (zone)": where the cubes lie."""
    return ("zone", zone)


def adj_zone_named(m: Match, word: str) -> tuple[str, Any]:
    """ "top (zone)", "bottom": where the cubes lie."""
    return ("zone", Zone(word))


def kernel_colors(m: Match, first: Color, more: list[Color]) -> tuple[str, Any]:
    """ "the reds and the greens": plural colour nouns."""
    return ("colors", (first, *more))


def kernel_head(m: Match, noun: str) -> tuple[str, Any]:
    """ "cube", "cubes", "ones"."""
    return ("head", noun)


def kernel_one(m: Match) -> tuple[str, Any]:
    """ "(the green) one"."""
    return ("one", None)


def state_unsorted(m: Match) -> tuple[str, Any]:
    """ "not yet sorted": the cubes not on their own plate."""
    return ("unsorted", None)


def state_on_surface(m: Match) -> tuple[str, Any]:
    """ "still on the surface": not yet sorted, on the surface."""
    return ("on_surface", None)


def state_remaining(m: Match, where: Place | None) -> tuple[str, Any]:
    """ "that remain (in the right zone)", "left"."""
    return ("remaining", where)


def state_lying(m: Match, start: int, where: Place) -> tuple[str, Any]:
    """ "in the left zone", "of the storage stack": where the cubes lie."""
    return ("lying", (start, where))


def sel_lead(m: Match, det: str | None, quant: tuple[str, int | None] | None) -> dict:
    """What the determiner and the quantity say."""
    return {"det": det, "quant": quant}


def uncounted(m: Match, lead: dict) -> dict | None:
    """A determiner and quantity that give no count ("the", "all", "their"), or None."""
    st = _lead(lead, None)
    return lead if st["count"] is None else None


def _lead(lead: dict, of: str | None) -> dict:
    """What the determiner, the quantity and "of the" say."""
    det, quant = lead["det"], lead["quant"]
    st: dict[str, Any] = dict(
        count=None,
        exact=False,
        definite=False,
        remaining=False,
        quantified=False,
        source=None,
    )
    if det == "possessive":
        st["source"] = Place(PlaceKind.EACH)
    elif det in ("the", "the_only"):
        st["definite"] = True
        if det == "the_only":
            st["count"], st["exact"] = 1, True
    elif det == "a":
        st["count"] = 1
    if quant is not None:
        what, n = quant
        if what == "least":
            st["count"] = n
        elif what == "all":
            st["quantified"] = True
            if n is not None:
                st["count"], st["exact"] = n, True
        elif what == "both":
            st["count"], st["exact"] = 2, True
        elif what == "number":
            st["count"], st["exact"] = n, st["definite"]
        else:  # "the third one": one more of the cubes named before
            st["count"], st["remaining"] = 1, True
    if of == "each":
        st["source"] = Place(PlaceKind.EACH)
    elif of == "the":
        st["definite"] = True
    return st


def _adjectives(st: dict, adjectives: list[tuple[str, Any]]) -> bool:
    """Add the adjectives to the phrase's state; False when they spoil it."""
    for what, value in adjectives:
        if what == "spoilt":
            return False
        if what == "colors":
            st["colors"].extend(value)
        elif what == "non":
            st["exclude"].append(value)
        elif what == "top":
            st["top"] = True
        elif what == "remaining":
            st["remaining"] = True
        elif what == "number":
            if st["count"] is not None or st["numbered"]:
                return False
            st["count"], st["exact"], st["numbered"] = value, st["definite"], True
        elif what == "zone":
            st["source"] = Place(PlaceKind.ZONE, zone=value)
        elif what == "storage":
            st["source"] = Place(PlaceKind.PLATE, plate=Plate.STORAGE)
        elif what == "surface":
            st["source"] = Place(PlaceKind.SURFACE)
    return True


def sel_per_color(m: Match, lead: dict, of: str | None) -> Cubes:
    """ "one cube of each color"."""
    return Cubes(m.text, count=_lead(lead, of)["count"] or 1, per_color=True)


def definite_lead(m: Match, lead: dict) -> dict | None:
    """A lead with "the" (or None)."""
    return lead if lead["det"] in ("the", "the_only") else None


def sel_rest(
    m: Match, lead: dict, of: str | None, adjectives: list[tuple[str, Any]] | None
) -> Cubes | None:
    """ "the rest (of the cubes)", "the others": every cube not named before. A count
    ("two of the rest", "both of the others") is not one this phrase can keep: no match
    (the planner used to drop it and move every remaining cube)."""
    if _lead(lead, of)["count"] is not None:
        return None
    return Cubes(m.text, remaining=True)


def sel_front(
    m: Match, lead: dict, of: str | None, adjectives: list[tuple[str, Any]] | None
) -> dict | None:
    """A cube phrase up to its adjectives (None: the adjectives spoil it)."""
    adjectives = adjectives or []
    st = _lead(lead, of)
    st.update(colors=[], exclude=[], top=False, numbered=False, anaphoric=False, head=None)
    st["adjectives"] = bool(adjectives)
    return st if _adjectives(st, adjectives) else None


def sel_core(
    m: Match,
    st: dict,
    kernel: tuple[str, Any] | None,
    headless_follows: bool | None,
    of_follows: bool | None,
) -> dict | None:
    """A cube phrase up to its head: what it says so far (None: no cube phrase)."""
    plural_color = kernel is not None and kernel[0] == "colors"
    if plural_color:
        st["colors"].extend(kernel[1])  # type: ignore[index]
    head = kernel[1] if kernel is not None and kernel[0] == "head" else None
    st["head"] = head
    if kernel is not None and kernel[0] == "one":
        # "the green one", "the right-zone one", "the one in the left zone"
        if not (st["adjectives"] or st["definite"]):
            return None
        st["anaphoric"] = True
        st["count"] = st["count"] if st["count"] is not None else 1
    elif head == "ones":
        st["anaphoric"] = not st["colors"]
    # headless: "one from green stack", "one red and one green cube"
    headless_ok = st["count"] is not None and (bool(st["colors"]) or bool(headless_follows))
    if head is None and not plural_color and not st["anaphoric"] and not headless_ok:
        return None
    if head is None and not plural_color and not st["colors"] and not of_follows:
        # "the one in the left zone", "... and one to the blue plane": the cube phrase
        # before supplies the noun and its colour
        st["anaphoric"] = True
    return st


def sel_excepted(
    m: Match,
    st: dict,
    on_top: bool | None,
    per_color: bool | None,
    exception: tuple[tuple[Color, ...], Place | None] | None,
) -> dict | None:
    """ "(the one) on top (to ...)", "(one cube) of each color", "per color", "except the
    blue ones" after the head."""
    if on_top:
        st["top"] = True
    st["per_color"] = bool(per_color)
    if per_color:
        st["count"] = st["count"] or 1
    head = st["head"]
    singular = head is not None and not _plural(head)
    if st["count"] is None and singular and not st["exact"] and not st["quantified"]:
        st["count"] = 1
    if exception is not None:
        excluded, elsewhere = exception
        st["exclude"].extend(excluded)
        if st["colors"]:
            st["colors"] = [c for c in st["colors"] if c not in excluded]
            if not st["colors"]:
                return None  # "the red cubes except the red ones": nothing is left
        if elsewhere is not None:
            if st["source"] is not None:
                return None
            st["source"] = elsewhere
    return st


def selection(m: Match, st: dict, state: tuple[str, Any] | None) -> Cubes | None:
    """The cube phrase from its parts: quantity, adjectives, head and post-modifiers."""
    source, remaining, unsorted = st["source"], st["remaining"], False
    if state is not None:
        what, value = state
        if what == "unsorted":
            unsorted = True
        elif what == "on_surface":
            unsorted = True
            source = Place(PlaceKind.SURFACE)
        elif what == "remaining":
            remaining = True
            if value is not None:
                source = value
        else:
            post, where = value
            if source is not None and source != where:
                return None  # "the bottom cube of the storage stack": two places
            if source is None and m.parser.t[post].text in ("in", "on", "at"):
                # where the cubes lie, which PhraseParser.transfer may read as where they
                # go ("put a red cube in the bottom zone")
                m.parser.located = (m.start, post, m.parser.i)
            source = where
    exact = st["exact"] and not (st["anaphoric"] or st["top"])
    return Cubes(
        m.text,
        count=st["count"],
        colors=tuple(dict.fromkeys(st["colors"])),
        exclude=tuple(st["exclude"]),
        per_color=st["per_color"],
        source=source,
        top=st["top"],
        remaining=remaining,
        exact=exact,
        definite=st["definite"],
        anaphoric=st["anaphoric"],
        unsorted=unsorted,
    )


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


def place_beside(m: Match) -> Place:
    """ "(the green cube that was) next to it / beside it": in the zone the latest clause
    took its cube from."""
    return Place(PlaceKind.BESIDE)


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


def transfer_of(m: Match, cubes: Cubes) -> Transfer:
    """A transfer item of these cubes (where from and where to follow)."""
    return Transfer(cubes)


def transfer_top_of(m: Match, where: Place) -> Transfer | None:
    """ "(unstack) the storage stack": the top cube of a plate's stack or of the stacks."""
    if where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS):
        return None
    return Transfer(Cubes(f"all cubes of {where.describe()}"), source=where)


def listed_prepositions(m: Match, items: list[Addition]) -> list[Addition]:
    """The additions of the prepositional phrases, in the order written."""
    return items


def prep_source(m: Match, where: Place) -> Addition:
    """ "from the right zone", "off the storage stack", "out of storage": the source."""
    return ("source", m.start, where)


def prep_each_other(m: Match, each_at: int, where: Place | None) -> Addition:
    """ "on top of each other on the blue plate": the plate (for several cubes)."""
    return ("each_other", m.start, (each_at, where))


def prep_on_top(m: Match) -> Addition:
    """ "on top": on the stack the latest clause built or placed onto."""
    return ("dest", m.start, (Place(PlaceKind.LAST), None))


def prep_dest(m: Match, dest: tuple[Place, Color | None] | None) -> Addition:
    """ "to the red plane", "onto the blue cube": the destination (None: no place follows
    the preposition, which ends the phrases)."""
    return ("dest", m.start, dest)


def dest_appositive(
    m: Match, where: Place, over: Color | bool | None
) -> tuple[Place, Color | None]:
    """A destination and the colour of the cube it lands on (", on top of the green one")."""
    return where, over if isinstance(over, Color) else None


def prep_back(m: Match, where_at: int | None) -> Addition:
    """ "back (where it was)": back where the cubes came from (``where_at``: where the
    words "where it was" start)."""
    return ("back", m.start, where_at)


def back_where(m: Match, where_at: int, where: Place) -> int:
    """ "(back) where it came from": it restates "back"; the value is where it starts."""
    return where_at


def here(m: Match) -> int:
    """The position of the next word."""
    return m.start


def prep_rank(m: Match, word: str) -> Addition:
    """ "first", "second", "last": the item's rank in the clause's order."""
    return ("rank", m.start, {"first": 1, "second": 2, "third": 3, "last": 99}.get(word, 1))


def paren_source(m: Match, where: Place) -> tuple[str, Place]:
    """ "(both from center)": where all the cubes come from."""
    return ("source", where)


def paren_unchanged(m: Match) -> tuple[str, None]:
    """ "(both ..." without "from": the phrase is left as it is."""
    return ("unchanged", None)


def paren_part(m: Match, count: int, additions: list[Addition]) -> Transfer | None:
    """ "one from center": so many cubes and where they come from."""
    sub = Transfer(Cubes(f"{count}", count=count))
    if apply_prepositions(sub, additions) is not None:
        return None
    return sub


def paren_split(m: Match, first: Transfer, more: list[Transfer]) -> tuple[str, list[Transfer]]:
    """ "(one from center and one from right)": the phrase split by source."""
    return ("split", [first, *more])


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


ACTIONS = by_name(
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
    sel_everything,
    sel_everything_but,
    sel_all,
    det_possessive,
    det_the,
    det_a,
    quantity,
    of_each,
    of_the,
    uncounted,
    sel_excepted,
    adj_cons,
    adj_spoilt,
    adj_number,
    sel_per_color,
    definite_lead,
    sel_rest,
    sel_lead,
    sel_front,
    sel_core,
    adj_colors,
    adj_non,
    adj,
    adj_zone,
    adj_zone_named,
    kernel_colors,
    kernel_head,
    kernel_one,
    state_unsorted,
    state_on_surface,
    state_remaining,
    state_lying,
    selection,
    exception_colors,
    exception_place,
    place_under,
    place_ref_cube,
    place_beside,
    post_relative,
    post_of,
    post_top_of,
    post_in,
    appositive_restates,
    transfer_of,
    transfer_top_of,
    listed_prepositions,
    prep_source,
    prep_each_other,
    prep_on_top,
    prep_dest,
    dest_appositive,
    prep_back,
    back_where,
    here,
    prep_rank,
    paren_source,
    paren_unchanged,
    paren_part,
    paren_split,
    order_that,
    order_any,
    order_written,
    order_reverse,
    order_colors,
)
"""The actions by the name the grammar uses."""


def noun_word(p: PhraseParser) -> bool | None:
    """The next word is a noun of the cell (the class of the word, not a lemma)."""
    tok = p.peek()
    return True if tok is not None and tok.kind == Kind.NOUN else None


def verb_word(p: PhraseParser) -> bool | None:
    """The next word is a verb the grammar has a frame for."""
    tok = p.peek()
    return True if tok is not None and tok.kind == Kind.VERB else None


PHRASES: dict[str, Callable[..., Any]] = {"noun_word": noun_word, "verb_word": verb_word}
"""Tests of the next word's class that the file calls as ``$name`` (they consume nothing)."""
