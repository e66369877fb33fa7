"""The expectation vocabulary of task suites: what a task's outcome must look like.

An expectation is written from the task's text and judged against a run record's
ground truth (``final`` and ``moves``) by :mod:`langrobot.eval.checker`. This
module only parses and validates the YAML form into frozen dataclasses; the
vocabulary is described in docs/suites.md. Every parse error names the task and
the offending key and lists what is allowed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from langrobot.errors import LangrobotError, choices
from langrobot.world.locations import (
    ALL_LOCATIONS,
    Color,
    Location,
    Plate,
    Zone,
    parse_color,
    parse_location,
)


class SuiteError(LangrobotError):
    """A task suite or one of its expectations is malformed."""


class MoveField(StrEnum):
    """A field of a run record's move that a constraint can look at."""

    COLOR = "color"
    """The moved cube's colour."""
    FROM = "from"
    """Where the cube was picked up."""
    TO = "to"
    """Where the cube was released."""


SURFACE = "surface"
"""Selector/final pseudo-location: any of the five surface zones."""
ANY_PLATE = "any plate"
"""Selector pseudo-location: any of the four plates."""

_GROUPS: dict[str, frozenset[Location]] = {
    SURFACE: frozenset(Zone),
    ANY_PLATE: frozenset(Plate),
}


@dataclass(frozen=True)
class Selector:
    """Which moves a constraint talks about. Unset fields match anything."""

    colors: frozenset[Color] | None = None
    """The moved cube's colour is one of these."""
    sources: frozenset[Location] | None = None
    """``from`` is one of these locations."""
    destinations: frozenset[Location] | None = None
    """``to`` is one of these locations."""
    cube: str | None = None
    """The moved cube's id (``red-1``)."""
    index: int | None = None
    """Keep only the n-th of the moves the other fields match (1-based; -1 is the last)."""
    text: str = "any move"
    """How the selector was written, for messages."""

    def matches_fields(self, move: Mapping[str, Any]) -> bool:
        """True when a move matches every set field (``index`` aside)."""
        if self.colors is not None and move.get("color") not in {c.value for c in self.colors}:
            return False
        if self.sources is not None and _loc(move.get("from")) not in self.sources:
            return False
        if self.destinations is not None and _loc(move.get("to")) not in self.destinations:
            return False
        return self.cube is None or move.get("cube") == self.cube

    def positions(self, moves: Sequence[Mapping[str, Any]]) -> list[int]:
        """0-based positions in ``moves`` of the moves this selector matches."""
        hits = [i for i, m in enumerate(moves) if self.matches_fields(m)]
        if self.index is None:
            return hits
        k = self.index - 1 if self.index > 0 else len(hits) + self.index
        return [hits[k]] if 0 <= k < len(hits) else []

    def __str__(self) -> str:
        return self.text


def _loc(name: Any) -> Location | None:
    try:
        return parse_location(str(name))
    except LangrobotError:
        return None


@dataclass(frozen=True)
class Before:
    """Every move matching ``first`` comes before every move matching ``then``; both occur."""

    first: Selector
    then: Selector


@dataclass(frozen=True)
class Edge:
    """The first (or last) moves of the record match these selectors."""

    selectors: tuple[Selector, ...]
    at_end: bool = False
    """False: the opening moves (``first:``); True: the closing moves (``last:``)."""
    any_order: bool = False
    """The moves match the selectors one to one, in some order."""


@dataclass(frozen=True)
class InSequence:
    """The moves matching any of the selectors are exactly one per selector, in this order."""

    selectors: tuple[Selector, ...]


@dataclass(frozen=True)
class Consecutive:
    """The moves matching ``selector`` occur (at least once) as one unbroken run."""

    selector: Selector
    not_first: bool = False
    """The run does not start with the record's first move."""
    not_last: bool = False
    """The run does not end with the record's last move."""


@dataclass(frozen=True)
class NoRepeat:
    """Two consecutive moves share ``field`` no more often than the unavoidable minimum."""

    field: MoveField


@dataclass(frozen=True)
class Count:
    """How many moves match ``selector``."""

    selector: Selector
    minimum: int = 0
    maximum: int | None = None


@dataclass(frozen=True)
class SameCube:
    """``a`` and ``b`` each match exactly one move, and both moves carry the same cube."""

    a: Selector
    b: Selector


@dataclass(frozen=True)
class Nth:
    """The move at ``position`` (1-based; -1 is the last) matches ``selector``."""

    position: int
    selector: Selector


Constraint = Before | Edge | InSequence | Consecutive | NoRepeat | Count | SameCube | Nth
"""One entry of ``order:``."""


@dataclass(frozen=True)
class Expectation:
    """Everything a task's outcome must satisfy. Unset parts are not checked."""

    final: Mapping[Location, tuple[Color, ...]] = field(default_factory=dict)
    """Exact contents of the named locations (plates bottom -> top; zones as multisets)."""
    surface: tuple[Color, ...] | None = None
    """Multiset of colours over all five zones together."""
    unchanged: tuple[Location, ...] = ()
    """Locations that end exactly as the scene started them."""
    moves_min: int | None = None
    """At least this many moves."""
    moves_max: int | None = None
    """At most this many moves."""
    order: tuple[Constraint, ...] = ()
    """Constraints over the move sequence."""
    refused: bool = False
    """The planner must refuse: nothing moves and the warning names the reason."""
    reason_contains: tuple[str, ...] = ()
    """For a refusal: the warning contains at least one of these (case-insensitive)."""


# --- parsing ------------------------------------------------------------------------

EXPECT_KEYS = ("final", "unchanged", "moves", "order", "refused", "reason_contains")
ORDER_KINDS = ("before", "first", "last", "sequence", "consecutive", "no_repeat", "count",
               "same_cube", "nth")  # fmt: skip
SELECTOR_KEYS = ("color", "from", "to", "cube", "index")
_MODIFIERS: dict[str, tuple[str, ...]] = {
    "first": ("any_order",),
    "last": ("any_order",),
    "consecutive": ("not_first", "not_last"),
    "count": ("equals", "min", "max"),
    "nth": ("move",),
}


def _fail(where: str, message: str) -> SuiteError:
    return SuiteError(f"{where}: {message}")


def _names(value: Any) -> list[Any]:
    return list(value) if isinstance(value, list | tuple) else [value]


def _locations(value: Any, where: str) -> frozenset[Location]:
    out: set[Location] = set()
    for name in _names(value):
        key = " ".join(str(name).strip().lower().split())
        if key in _GROUPS:
            out |= _GROUPS[key]
            continue
        try:
            out.add(parse_location(key))
        except LangrobotError as exc:
            raise _fail(where, f"{exc}; or a group: {choices(_GROUPS)}") from None
    return frozenset(out)


def _colors(value: Any, where: str) -> tuple[Color, ...]:
    if not isinstance(value, list | tuple):
        raise _fail(where, f"expected a list of colours, got {value!r}")
    try:
        return tuple(parse_color(c) for c in value)
    except LangrobotError as exc:
        raise _fail(where, str(exc)) from None


def _int(value: Any, where: str, *, minimum: int | None = 0, nonzero: bool = False) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise _fail(where, f"expected an integer, got {value!r}")
    if minimum is not None and value < minimum:
        raise _fail(where, f"must be at least {minimum}, got {value}")
    if nonzero and value == 0:
        raise _fail(where, "must not be 0 (1 is the first, -1 the last)")
    return value


def _selector_text(data: Mapping[str, Any]) -> str:
    parts = []
    for key in SELECTOR_KEYS:
        if key in data:
            v = data[key]
            parts.append(f"{key}: {'/'.join(map(str, v)) if isinstance(v, list) else v}")
    return "{" + ", ".join(parts) + "}" if parts else "{any move}"


def parse_selector(data: Any, where: str) -> Selector:
    """A selector mapping (``{color, from, to, cube, index}``); ``{}`` matches every move."""
    if not isinstance(data, Mapping):
        raise _fail(where, f"a move selector is a mapping with keys {choices(SELECTOR_KEYS)}")
    unknown = sorted(set(map(str, data)) - set(SELECTOR_KEYS))
    if unknown:
        raise _fail(where, f"unknown selector key(s) {unknown}; allowed: {choices(SELECTOR_KEYS)}")
    colors = None
    if "color" in data:
        colors = frozenset(_colors(_names(data["color"]), f"{where}.color"))
    cube = data.get("cube")
    if cube is not None and not isinstance(cube, str):
        raise _fail(f"{where}.cube", f"a cube id is a string like 'red-1', got {cube!r}")
    return Selector(
        colors=colors,
        sources=_locations(data["from"], f"{where}.from") if "from" in data else None,
        destinations=_locations(data["to"], f"{where}.to") if "to" in data else None,
        cube=cube,
        index=(
            _int(data["index"], f"{where}.index", minimum=None, nonzero=True)
            if "index" in data
            else None
        ),
        text=_selector_text(data),
    )


def _selector_list(value: Any, where: str, *, exactly: int | None = None) -> tuple[Selector, ...]:
    if not isinstance(value, list) or not value:
        raise _fail(where, "expected a non-empty list of move selectors")
    if exactly is not None and len(value) != exactly:
        raise _fail(where, f"expected exactly {exactly} selectors, got {len(value)}")
    return tuple(parse_selector(s, f"{where}[{i}]") for i, s in enumerate(value))


def _flag(data: Mapping[str, Any], key: str, where: str) -> bool:
    value = data.get(key, False)
    if not isinstance(value, bool):
        raise _fail(f"{where}.{key}", f"expected true or false, got {value!r}")
    return value


def parse_constraint(data: Any, where: str) -> Constraint:
    """One ``order:`` entry: exactly one kind key, plus that kind's modifiers."""
    if not isinstance(data, Mapping):
        raise _fail(where, f"an order constraint is a mapping with one of {choices(ORDER_KINDS)}")
    kinds = [k for k in data if k in ORDER_KINDS]
    if len(kinds) != 1:
        raise _fail(
            where,
            f"an order constraint has exactly one of {choices(ORDER_KINDS)}; got {sorted(data)}",
        )
    kind = kinds[0]
    allowed = {kind, *_MODIFIERS.get(kind, ())}
    unknown = sorted(set(map(str, data)) - allowed)
    if unknown:
        raise _fail(
            where, f"unknown key(s) {unknown} for '{kind}'; allowed: {choices(sorted(allowed))}"
        )
    value = data[kind]
    here = f"{where}.{kind}"
    if kind == "before":
        a, b = _selector_list(value, here, exactly=2)
        return Before(a, b)
    if kind in ("first", "last"):
        return Edge(
            _selector_list(value, here),
            at_end=kind == "last",
            any_order=_flag(data, "any_order", where),
        )
    if kind == "sequence":
        return InSequence(_selector_list(value, here))
    if kind == "consecutive":
        return Consecutive(
            parse_selector(value, here),
            not_first=_flag(data, "not_first", where),
            not_last=_flag(data, "not_last", where),
        )
    if kind == "no_repeat":
        try:
            return NoRepeat(MoveField(value))
        except ValueError:
            raise _fail(here, f"got {value!r}; allowed: {choices(MoveField)}") from None
    if kind == "count":
        bounds = [k for k in ("equals", "min", "max") if k in data]
        if not bounds or ("equals" in data and len(bounds) > 1):
            raise _fail(where, "'count' needs 'equals', or 'min' and/or 'max'")
        if "equals" in data:
            n = _int(data["equals"], f"{where}.equals")
            return Count(parse_selector(value, here), n, n)
        lo = _int(data["min"], f"{where}.min") if "min" in data else 0
        hi = _int(data["max"], f"{where}.max") if "max" in data else None
        if hi is not None and hi < lo:
            raise _fail(where, f"'max' ({hi}) is below 'min' ({lo})")
        return Count(parse_selector(value, here), lo, hi)
    if kind == "same_cube":
        a, b = _selector_list(value, here, exactly=2)
        return SameCube(a, b)
    # nth
    if "move" not in data:
        raise _fail(where, "'nth' needs 'move': the selector the move at that position matches")
    return Nth(
        _int(value, here, minimum=None, nonzero=True), parse_selector(data["move"], f"{where}.move")
    )


def _parse_moves(value: Any, where: str) -> tuple[int | None, int | None]:
    if isinstance(value, Mapping):
        unknown = sorted(set(map(str, value)) - {"min", "max"})
        if unknown or not value:
            raise _fail(where, "'moves' is an integer or a mapping with 'min' and/or 'max'")
        lo = _int(value["min"], f"{where}.min") if "min" in value else None
        hi = _int(value["max"], f"{where}.max") if "max" in value else None
        if lo is not None and hi is not None and hi < lo:
            raise _fail(where, f"'max' ({hi}) is below 'min' ({lo})")
        return lo, hi
    n = _int(value, where)
    return n, n


def parse_expectation(data: Any, where: str = "expect") -> Expectation:
    """Parse a task's ``expect:`` mapping; raises :class:`SuiteError` naming ``where``."""
    if not isinstance(data, Mapping):
        raise _fail(where, f"'expect' is a mapping with keys {choices(EXPECT_KEYS)}")
    unknown = sorted(set(map(str, data)) - set(EXPECT_KEYS))
    if unknown:
        raise _fail(where, f"unknown key(s) {unknown}; allowed: {choices(EXPECT_KEYS)}")
    refused = _flag(data, "refused", where)
    reasons_raw = data.get("reason_contains")
    reasons: tuple[str, ...] = ()
    if reasons_raw is not None:
        reasons = tuple(str(r) for r in _names(reasons_raw))
        if not all(r.strip() for r in reasons):
            raise _fail(f"{where}.reason_contains", "keywords must be non-empty")
    if refused:
        extra = sorted(set(data) - {"refused", "reason_contains"})
        if extra:
            raise _fail(where, f"a refusal expects nothing else; remove {extra}")
        if not reasons:
            raise _fail(where, "a refusal needs 'reason_contains': a keyword the warning mentions")
        return Expectation(refused=True, reason_contains=reasons)
    if reasons:
        raise _fail(where, "'reason_contains' only goes with 'refused: true'")

    final: dict[Location, tuple[Color, ...]] = {}
    surface = None
    raw_final = data.get("final", {}) or {}
    if not isinstance(raw_final, Mapping):
        raise _fail(f"{where}.final", "expected a mapping of locations to lists of colours")
    for key, value in raw_final.items():
        here = f"{where}.final.{key}"
        if str(key).strip().lower() == SURFACE:
            surface = _colors(value, here)
            continue
        loc = next(iter(_locations(key, here))) if str(key).lower() not in _GROUPS else None
        if loc is None:
            raise _fail(here, f"use '{SURFACE}' or one location name, not a group")
        if loc in final:
            raise _fail(here, f"{loc.value!r} is named twice")
        final[loc] = _colors(value, here)

    unchanged_raw = data.get("unchanged", []) or []
    unchanged = tuple(
        loc for name in _names(unchanged_raw) for loc in _locations(name, f"{where}.unchanged")
    )
    clash = [loc.value for loc in unchanged if loc in final]
    if clash:
        raise _fail(where, f"{clash} appear in both 'final' and 'unchanged'")

    lo = hi = None
    if "moves" in data:
        lo, hi = _parse_moves(data["moves"], f"{where}.moves")
    order_raw = data.get("order", []) or []
    if not isinstance(order_raw, list):
        raise _fail(f"{where}.order", "expected a list of constraints")
    order = tuple(parse_constraint(c, f"{where}.order[{i}]") for i, c in enumerate(order_raw))
    return Expectation(
        final={loc: final[loc] for loc in ALL_LOCATIONS if loc in final},
        surface=surface,
        unchanged=tuple(sorted(set(unchanged), key=ALL_LOCATIONS.index)),
        moves_min=lo,
        moves_max=hi,
        order=order,
    )


def selectors_of(expect: Expectation) -> list[Selector]:
    """Every selector an expectation uses (for checks against a scene)."""
    out: list[Selector] = []
    for c in expect.order:
        if isinstance(c, Before):
            out += [c.first, c.then]
        elif isinstance(c, Edge | InSequence):
            out += list(c.selectors)
        elif isinstance(c, Consecutive | Count | Nth):
            out.append(c.selector)
        elif isinstance(c, SameCube):
            out += [c.a, c.b]
    return out
