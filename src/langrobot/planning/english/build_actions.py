"""The actions of ``planning/english/build.grammar``: captured values -> build frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from langrobot.planning.english.frames import (
    BuildClause,
    Cubes,
    MoveClause,
    Place,
    PlaceKind,
    StackSpec,
    Transfer,
)
from langrobot.planning.english.phrases import GrammarError
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import Kind
from langrobot.world.locations import COLOR_PLATES, Color, Plate, plate_for

__all__ = ["ACTIONS"]

_STORAGE = Place(PlaceKind.PLATE, plate=Plate.STORAGE)


@dataclass(frozen=True)
class Head:
    """What the words before "stack" say: "a two-cube red-green-blue storage stack"."""

    storage: bool = False
    """"storage": the stack goes on the storage plate."""
    written: tuple[Color, ...] = ()
    """The colours written before "stack", bottom -> top."""
    every: bool = False
    """One colour alone ("a red stack"): every cube of that colour."""
    size: int | None = None
    """"a two-cube stack", "a stack of three (cubes)"."""


@dataclass(frozen=True)
class Order:
    """The colours of one stack, bottom -> top, and those written as every cube of a colour."""

    colors: tuple[Color, ...]
    plural: tuple[Color, ...] = ()


@dataclass(frozen=True)
class EveryCube:
    """ "of the red (and green) cubes": every cube of those colours, bottom -> top."""

    colors: tuple[Color, ...]


@dataclass(frozen=True)
class OneColour:
    """ "(two stacks of two:) greens on the red plate": the stack's size in one colour."""

    place: Place
    color: Color


def _plural_colours(m: Match) -> tuple[Color, ...]:
    """The colours the matched words name as plural nouns ("reds", "greens"), in order;
    not after a number ("two reds" are two)."""
    t = m.parser.t
    return tuple(
        tok.value  # type: ignore[misc]
        for k, tok in enumerate(m.tokens, m.start)
        if tok.kind == Kind.COLOR and tok.text.endswith("s") and t[k - 1].kind != Kind.NUMBER
    )


def _last_colour_plural(m: Match) -> bool:
    """Whether the last colour word matched is a plural noun ("... and the greens")."""
    colours = [tok for tok in m.tokens if tok.kind == Kind.COLOR]
    return bool(colours) and colours[-1].text.endswith("s")


# --- build clause ------------------------------------------------------------------------


def listed_any_order(m: Match, spec: StackSpec) -> MoveClause | None:
    """ "build red, blue and green on P in any order": one cube of each colour onto P,
    the order left open (at least two colours, none plural)."""
    if len(spec.colors) < 2:
        return None
    return stack_any_order(m, spec)


def _from(spec: StackSpec, source: Place | None) -> StackSpec:
    if source is not None:
        spec.source = source
    return spec


def listed_stack(m: Match, spec: StackSpec, source: Place | None) -> BuildClause | None:
    """ "build red, blue and green on the storage area": one stack, the colours bottom ->
    top (at least two); ``source``: where its cubes come from."""
    return BuildClause([_from(spec, source)]) if len(spec.colors) >= 2 else None


def stack_any_order(m: Match, spec: StackSpec) -> MoveClause | None:
    """ "stack red, green and blue on the storage area in any order": one cube of each
    listed colour onto the plate, the order left open (not after a plural colour)."""
    if spec.plural:
        return None
    items = [
        Transfer(Cubes(f"one {c.value} cube", count=1, colors=(c,)), dest=spec.place)
        for c in spec.colors
    ]
    return MoveClause("stack", items)


def one_stack(m: Match, spec: StackSpec, source: Place | None) -> BuildClause:
    """ "stack the cubes on the green plate with blue at the bottom ...": one stack;
    ``source``: where its cubes come from."""
    return BuildClause([_from(spec, source)])


def one_stack_count(m: Match) -> int:
    """ "a", "an", "the" (stack): one."""
    return 1


def _count(count: int | None) -> int:
    return 1 if count is None else count


def stacks_of_any(
    m: Match,
    count: int | None,
    head: Head,
    places: tuple[list[Place], Place | None, tuple[str, tuple[Color, ...]] | None],
) -> MoveClause | BuildClause | None:
    """ "build two stacks of two cubes: one on the red plate and one on the blue plate":
    ``size`` cubes of any colour onto each plate (the compiler chooses which), as many
    places as stacks. What each holds may follow: a stack order (that stack on each), some
    cubes (those, in any order; as many as the size), or cubes of the plate's own colour."""
    plates, source, holds = places
    n, size = _count(count), head.size
    assert size is not None  # the head is any_colour
    if holds is not None and holds[0] in ("order", "cubes") and len(holds[1]) != size:
        return None
    if len(plates) != n:
        raise GrammarError(
            f"the instruction announces {n} stack(s) of {size} but names {len(plates)} place(s)",
            m.parser.peek(),
        )
    if holds is not None:
        kind, colors = holds
        if kind == "order":
            return BuildClause([StackSpec(where, colors) for where in plates], count=n)
        if kind == "own":
            if any(where.plate not in COLOR_PLATES for where in plates):
                return None
            own = {plate_for(c): c for c in Color}
            return MoveClause(
                "stack",
                [
                    Transfer(
                        Cubes(f"{size} cubes", count=size, colors=(own[where.plate],)),  # type: ignore[index]
                        dest=where,
                    )
                    for where in plates
                ],
            )
        return MoveClause(
            "stack",
            [
                Transfer(Cubes(f"one {c.value} cube", count=1, colors=(c,)), dest=where)
                for where in plates
                for c in colors
            ],
        )
    items = [
        Transfer(Cubes(f"{size} cubes", count=size, source=source), dest=where) for where in plates
    ]
    return MoveClause("stack", items)


def stacks_listed(
    m: Match, count: int | None, head: Head, specs: list[StackSpec | OneColour]
) -> BuildClause:
    """ "build two mixed stacks: first on ...; second on ...": the stacks listed after the
    colon, as many as announced ("greens on the red plate" is the head's size in green)."""
    out = [
        StackSpec(s.place, (s.color,) * head.size, size=head.size)
        if isinstance(s, OneColour) and head.size is not None
        else s
        for s in specs
    ]
    n = _count(count)
    if n != len(out):
        raise GrammarError(
            f"the instruction announces {n} stack(s) but describes {len(out)}",
            m.parser.peek(),
        )
    return BuildClause(out, count=n)  # type: ignore[arg-type]


def stacks_described(
    m: Match,
    count: int | None,
    spec: StackSpec,
    more: list[StackSpec] | None,
    source: Place | None,
) -> BuildClause:
    """ "build one mixed stack on red plane in order ... (, and one on ...)": the stacks
    in the order written. "Build two mixed stacks on the red plane in order ..." (one
    stack described) and "build two stacks ... and one stack ..." (the count is the first
    item's) are refused. ``source``: where the cubes of a stack alone come from."""
    specs = [_from(spec, source), *(more or [])]
    n = _count(count)
    if n > 1 and (n != len(specs) or any(x.counted for x in specs[1:])):
        raise GrammarError(
            f"the instruction announces {n} stacks but describes "
            f"{len(specs)} ({'a count for each' if len(specs) > 1 else 'one'})",
            m.parser.peek(),
        )
    return BuildClause(specs, count=n if n > 1 else None)


# --- the head: the words before "stack" ----------------------------------------------------


def written_colours(m: Match, first: Color, more: list[Color]) -> tuple[tuple[Color, ...], bool]:
    """ "a red-green-blue stack": the colours bottom -> top as written."""
    return ((first, *more), False)


def every_cube_of(m: Match, color: Color) -> tuple[tuple[Color, ...], bool]:
    """ "a red stack": every cube of that colour."""
    return ((color,), True)


def head_size(m: Match, n: int) -> tuple[str, int]:
    """ "a two-cube stack"."""
    return ("size", n)


def storage_head(m: Match) -> tuple[str, bool]:
    """ "a storage stack": on the storage plate."""
    return ("storage", True)


def stack_head(
    m: Match,
    before: list[Any],
    colours: tuple[tuple[Color, ...], bool] | None,
    after: list[Any],
    size: int | None,
) -> Head:
    """The head's modifiers in any order around its colours ("mixed", "new" ... say
    nothing); "of three (cubes)" is the size."""
    mods = [v for v in (*before, *after) if isinstance(v, tuple)]
    sizes = [v[1] for v in mods if v[0] == "size"]
    return Head(
        storage=any(v[0] == "storage" for v in mods),
        written=colours[0] if colours else (),
        every=bool(colours and colours[1]),
        size=size if size is not None else (sizes[-1] if sizes else None),
    )


def head_of_kind(m: Match, head: Head, kind: str) -> Head | None:
    """The head when it is of this kind: ``sized`` (it says how many cubes),
    ``any_colour`` (how many cubes, and no colours), ``complete``
    (colours and the storage plate), ``storage`` (the storage plate, no colours),
    ``coloured`` (colours, no place) or ``plain`` (neither)."""
    if kind == "sized":
        ok = head.size is not None
    elif kind == "any_colour":
        ok = head.size is not None and not head.written
    elif kind == "complete":
        ok = head.storage and bool(head.written)
    elif kind == "storage":
        ok = head.storage and not head.written
    elif kind == "coloured":
        ok = bool(head.written) and not head.storage
    else:
        ok = not head.storage and not head.written
    return head if ok else None


def _described(spec: StackSpec, head: Head) -> StackSpec:
    spec.size = head.size
    if head.every:
        spec.plural = head.written
    return spec


def head_stack(m: Match, head: Head) -> StackSpec:
    """ "a red-green-blue storage stack": the head names the colours and the plate."""
    return _described(StackSpec(_STORAGE, head.written), head)


def storage_stack(m: Match, head: Head, order: Order) -> StackSpec:
    """ "a storage stack in order red, green, blue": the colours follow."""
    return _described(StackSpec(_STORAGE, order.colors, plural=order.plural), head)


def coloured_stack(m: Match, head: Head, where: Place) -> StackSpec | None:
    """ "a red-green-blue stack on the red plate": the plate follows."""
    if where.plate is None:
        return None
    return _described(StackSpec(where, head.written), head)


def plain_stack(m: Match, head: Head, spec: StackSpec) -> StackSpec:
    """ "a mixed stack on the red plane with red then green": plate and colours follow."""
    return _described(spec, head)


# --- stacks of any colour ----------------------------------------------------------------


def any_colour_plate(m: Match, where: Place) -> list[Place] | None:
    """ "on the red plate" (one plate), "on the red and blue plates" (each of them)."""
    if where.kind == PlaceKind.PLATE:
        return [where]
    if where.kind == PlaceKind.STACKS and where.plates:
        return [Place(PlaceKind.PLATE, plate=plate) for plate in where.plates]
    return None


def any_colour_list(m: Match, first: list[Place], more: list[list[Place]]) -> list[Place]:
    """The plates, in the order named."""
    return [p for group in (first, *more) for p in group]


def each_colour_plate(m: Match) -> list[Place]:
    """ "one on each colour plate": the red, green and blue plates."""
    return [Place(PlaceKind.PLATE, plate=p) for p in COLOR_PLATES]


def one_per_plate(m: Match, but: Place | None) -> list[Place] | None:
    """ "one per plate (except the storage area)": every plate but that one."""
    plates = list(Plate)
    if but is not None:
        if but.kind != PlaceKind.PLATE or but.plate is None:
            return None
        plates.remove(but.plate)
    return [Place(PlaceKind.PLATE, plate=p) for p in plates]


def any_colour_places(
    m: Match,
    plates: list[Place],
    source: Place | None,
    holds: tuple[str, tuple[Color, ...]] | None,
) -> tuple[list[Place], Place | None, tuple[str, tuple[Color, ...]] | None]:
    """The plates, where the cubes come from (if said), what each stack holds (if said)."""
    return plates, source, holds


def holds_own(m: Match) -> tuple[str, tuple[Color, ...]]:
    """ "each with cubes of its own colour"."""
    return ("own", ())


def holds_order(m: Match, colors: tuple[Color, ...]) -> tuple[str, tuple[Color, ...]]:
    """ "each with red at the bottom, green in the middle and blue on top"."""
    return ("order", colors)


def holds_cubes(m: Match, first: Color, more: list[Color]) -> tuple[str, tuple[Color, ...]]:
    """ "each with one red cube and one blue cube": those cubes, in any order."""
    return ("cubes", (first, *more))


def stack_source(m: Match, where: Place) -> Place | None:
    """Where a stack's cubes come from: a zone, a plate or the surface."""
    if where.kind not in (PlaceKind.ZONE, PlaceKind.PLATE, PlaceKind.SURFACE):
        return None
    return where


# --- stacks listed, one stack ------------------------------------------------------------


def one_colour_stack(m: Match, color: Color, where: Place) -> OneColour:
    """ "greens on the red plate" (the size comes from the head)."""
    return OneColour(where, color)


def item_counted(m: Match, word: str | None) -> bool:
    """Whether the stack of a list has its own "one" / "another" / "a" ("... and one mixed
    stack on the blue plane"), not an ordinal alone."""
    return word is not None


def stack_item(m: Match, counted: bool, spec: StackSpec) -> StackSpec:
    """A stack of a list."""
    spec.counted = counted
    return spec


def coloured_item(
    m: Match, counted: bool, first: Color, more: list[Color], where: Place
) -> StackSpec | None:
    """ "a red-green one on the storage area": a stack of a list with its colours first."""
    if where.plate is None:
        return None
    return StackSpec(where, (first, *more), counted=counted)


def stack_spec(m: Match, where: Place, order: Order) -> StackSpec | None:
    """One stack: its plate and its colours bottom -> top."""
    if where.plate is None:
        return None
    return StackSpec(where, order.colors, plural=order.plural)


def build_plate(m: Match, where: Place) -> Place | None:
    """A plate (not a zone, nor several plates)."""
    return where if where.kind == PlaceKind.PLATE else None


def listed_order(m: Match, colors: tuple[Color, ...]) -> Order:
    """ "(on the blue plate), red on the bottom, then green": the colours as listed."""
    return Order(colors)


def build_order(m: Match, words: tuple[Color, ...] | EveryCube) -> Order:
    """The colours bottom -> top; every cube of a colour written as a plural noun
    ("with the reds at the bottom") or in "of the red cubes"."""
    if isinstance(words, EveryCube):
        return Order(words.colors, words.colors + _plural_colours(m))
    return Order(words, _plural_colours(m))


def every_cube_listed(m: Match, colors: tuple[Color, ...]) -> EveryCube | None:
    """ "of the red and green cubes": every cube of those colours (not after "the reds",
    whose noun is the colour)."""
    return None if _last_colour_plural(m) else EveryCube(colors)


def colours_of(m: Match, the: str | None, colors: tuple[Color, ...]) -> tuple[Color, ...] | None:
    """ "of red, green and blue", "of the reds": not "of the red" (cubes? which?)."""
    if the is not None and not _last_colour_plural(m):
        return None
    return colors


def two_or_more(m: Match, colors: tuple[Color, ...]) -> tuple[Color, ...] | None:
    """ "red then green (on the green plane)": a list, not one colour."""
    return colors if len(colors) >= 2 else None


def two_or_more_top_down(m: Match, colors: tuple[Color, ...]) -> tuple[Color, ...] | None:
    """ ": from the top, blue, green, red": a list (not one colour) read top first."""
    return tuple(reversed(colors)) if len(colors) >= 2 else None


def top_down(m: Match, colors: tuple[Color, ...]) -> tuple[Color, ...]:
    """ "from the top down: ...": the list read top first."""
    return tuple(reversed(colors))


def direction(m: Match, word: str) -> str:
    """Which way a list is read: ``up`` (bottom first) or ``down`` (top first)."""
    return word


def in_order(
    m: Match, a: str | None, b: str | None, colors: tuple[Color, ...], after: str | None
) -> tuple[Color, ...]:
    """ "in order (top to bottom): ... (, top first)": a direction before the list turns
    it top first; one after it ("..., top first") turns it once more."""
    reverse = "down" in (a, b)
    if after == "down":
        reverse = not reverse
    return tuple(reversed(colors)) if reverse else colors


ACTIONS = by_name(
    listed_any_order,
    listed_stack,
    stack_any_order,
    one_stack,
    one_stack_count,
    stacks_of_any,
    stacks_listed,
    stacks_described,
    written_colours,
    every_cube_of,
    head_size,
    storage_head,
    stack_head,
    head_of_kind,
    head_stack,
    storage_stack,
    coloured_stack,
    plain_stack,
    any_colour_plate,
    any_colour_list,
    each_colour_plate,
    one_per_plate,
    any_colour_places,
    holds_own,
    holds_order,
    holds_cubes,
    stack_source,
    one_colour_stack,
    item_counted,
    stack_item,
    coloured_item,
    stack_spec,
    build_plate,
    listed_order,
    build_order,
    every_cube_listed,
    colours_of,
    two_or_more,
    two_or_more_top_down,
    top_down,
    direction,
    in_order,
)
"""The actions by the name the grammar uses."""
