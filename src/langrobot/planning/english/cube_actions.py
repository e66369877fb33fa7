"""The actions of ``planning/english/phrases.grammar`` for cube phrases: captured values ->
:class:`~langrobot.planning.english.frames.Cubes` (references, determiners, quantities,
adjectives, the head noun, where the cubes lie, exceptions) and the post-modifiers that
name a place ("that was under it", "in the left zone").

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from typing import Any

from langrobot.planning.english.frames import (
    Cubes,
    ExceptedAt,
    Located,
    Place,
    PlaceKind,
    Ref,
    RefKind,
)
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import NOUNS
from langrobot.world.locations import Color, Plate, Zone, plate_for

__all__ = ["ACTIONS"]


def _plural(noun: str) -> bool:
    """A plural noun form ("cubes", "ones"), as :attr:`Token.plural` tells."""
    return NOUNS.get(noun) is not None and noun.endswith("s") and noun != "stack"


def ref_history(m: Match, head: str) -> Cubes:
    """ "the cubes you moved last time": the latest instruction's cubes (``THEM``) or the
    latest move's cube (``IT``), from the cell's move history."""
    kind = RefKind.THEM if _plural(head) else RefKind.IT
    return Cubes(m.text, ref=Ref(kind, past=True))


def ref_recent(m: Match, head: str) -> Cubes:
    """ "the cube you just moved", "the last cube you moved": as :func:`ref_history`, said
    as the latest (an earlier clause of the instruction would be a second antecedent)."""
    kind = RefKind.THEM if _plural(head) else RefKind.IT
    return Cubes(m.text, ref=Ref(kind, past=True, recent=True))


def ref_first(m: Match, head: str) -> Cubes | None:
    """ "the first cube you moved", "the one you moved first": the first move of the latest
    instruction (one cube: "the first cubes you moved" is not read)."""
    if _plural(head):
        return None
    return Cubes(m.text, ref=Ref(RefKind.IT, past=True, first=True))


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


def ref_color(m: Match, color: Color, the: str | None) -> Cubes:
    """ "(return) blue (to blue plane)": a bare colour used as a noun (its word as written);
    ``definite`` when written with "the" ("the blue", which after "the red cubes" shares
    their noun: clause_actions._share_head_forward)."""
    word = m.parser.t[m.parser.i - 1].text
    return Cubes(word, ref=Ref(RefKind.COLOR, color=color), definite=the is not None)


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


def det_another(m: Match) -> str:
    """ "another": one more, a cube no earlier step moved (refused with no step before it:
    other than which?)."""
    return "another"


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


def adj_plate(m: Match, color: Color) -> tuple[str, Any]:
    """ "(the) red plate('s top cube)": the cubes on that plate."""
    return ("plate", color)


def adj_zone_named(m: Match, word: str) -> tuple[str, Any]:
    """ "top (zone)", "bottom": where the cubes lie."""
    return ("zone", Zone(word))


def kernel_colors(m: Match, first: Color, more: list[Color]) -> tuple[str, Any]:
    """ "the reds and the greens": plural colour nouns."""
    return ("colors", (first, *more))


def kernel_head(m: Match, noun: str) -> tuple[str, Any]:
    """ "cube", "cubes", "ones"."""
    return ("head", noun)


def kernel_shared(m: Match, noun: str) -> tuple[str, Any]:
    """ "(the red), then the blue cubes": the head noun of the list's last member, read
    ahead (it consumes no word; the phrase must have named its colour)."""
    return ("shared", noun)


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


def state_lying(
    m: Match, start: int, where: Place, reading: tuple[tuple[Any, ...], int] | None
) -> tuple[str, Any]:
    """ "in the left zone", "of the storage stack": where the cubes lie (from token
    ``start``), and those words read again as prepositional phrases ("in ...", "on ...",
    "at ..." only; None for the others)."""
    return ("lying", (start, where, reading))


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
    elif det == "another":
        st["count"], st["remaining"] = 1, True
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
        elif what == "plate":
            st["source"] = Place(PlaceKind.PLATE, plate=plate_for(value))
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
    st.update(
        colors=[],
        exclude=[],
        exclude_at=None,
        top=False,
        numbered=False,
        anaphoric=False,
        head=None,
    )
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
    if kernel is not None and kernel[0] == "shared":
        # a noun shared from a later member: only after the colour it goes with
        if not st["colors"]:
            return None
        kernel = ("head", kernel[1])
    plural_color = kernel is not None and kernel[0] == "colors"
    if plural_color:
        st["colors"].extend(kernel[1])  # type: ignore[index]
    head = kernel[1] if kernel is not None and kernel[0] == "head" else None
    st["head"] = head
    if kernel is not None and kernel[0] == "one":
        # "the green one", "the right-zone one", "the one in the left zone"
        if not (st["adjectives"] or st["definite"] or st["remaining"]):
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
    exception: tuple[tuple[Color, ...], Place | None] | ExceptedAt | None,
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
    if isinstance(exception, ExceptedAt):
        # "except the green cube in the right zone": those colours, there only
        if st["source"] is not None or st["exclude_at"] is not None:
            return None
        # the colours named stay whole here (the builder takes out those excluded where it
        # can say so)
        st["exclude_at"] = exception
        st["exclude"].extend(exception.colors)
        exception = None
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
    located, place_last = None, False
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
            post, where, reading = value
            if source is not None and source != where:
                return None  # "the bottom cube of the storage stack": two places
            if source is None and reading is not None:
                # where the cubes lie, which a transfer may read as where they go ("put a
                # red cube in the bottom zone": transfer_actions.placed_transfer)
                before = " ".join(tok.text for tok in m.parser.t[m.start : post])
                located = Located(before, reading[0], reading[1], m.parser.i)
            source, place_last = where, True
    exact = st["exact"] and not (st["anaphoric"] or st["top"])
    return Cubes(
        m.text,
        count=st["count"],
        colors=tuple(dict.fromkeys(st["colors"])),
        exclude=tuple(st["exclude"]),
        exclude_at=st["exclude_at"],
        per_color=st["per_color"],
        source=source,
        top=st["top"],
        remaining=remaining,
        exact=exact,
        definite=st["definite"],
        anaphoric=st["anaphoric"],
        unsorted=unsorted,
        located=located,
        place_last=place_last,
    )


def exception_colors(m: Match, colors: tuple[Color, ...]) -> tuple[tuple[Color, ...], None]:
    """ "except the blue cubes": the colours excluded."""
    return colors, None


def exception_colors_at(m: Match, colors: tuple[Color, ...], where: Place) -> ExceptedAt | None:
    """ "except the green cube in the right zone" read as the green cubes there only: a zone
    or a plate."""
    if where.kind == PlaceKind.ZONE and where.zone is not None:
        return ExceptedAt(m.text, colors, where)
    if where.kind == PlaceKind.PLATE and where.plate is not None:
        return ExceptedAt(m.text, colors, where)
    return None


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


ACTIONS = by_name(
    ref_history,
    ref_recent,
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
    det_another,
    ref_first,
    adj_plate,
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
    kernel_shared,
    kernel_one,
    state_unsorted,
    state_on_surface,
    state_remaining,
    state_lying,
    selection,
    exception_colors,
    exception_place,
    exception_colors_at,
    place_under,
    place_beside,
    post_relative,
    post_of,
    post_top_of,
    post_in,
)
"""The cube-phrase actions by the name the grammar uses."""
