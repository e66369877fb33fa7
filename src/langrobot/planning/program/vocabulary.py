"""The task-program vocabulary: sources, targets and the other enumerations, and how JSON names them.

Every name has one canonical JSON spelling (the enum value); :func:`parse_enum` also
accepts the synonyms people and language models write ("centre", "sort_planes",
"yellow plate", "back").
"""

from __future__ import annotations

from dataclasses import MISSING, field
from enum import StrEnum
from typing import Any, Literal

from langrobot.errors import LangrobotError, PlanningError, choices
from langrobot.world.locations import (
    COLOR_PLATES,
    Color,
    Location,
    Plate,
    Zone,
    parse_color,
    parse_location,
)

PROGRAM_VERSION = 1
"""Version of the JSON form; ``from_dict`` accepts this version (or none)."""


class ProgramError(PlanningError):
    """A task program is malformed (the message says what is allowed)."""


class Source(StrEnum):
    """Where cubes are taken from (a :class:`CubeSet`'s ``from``; a transfer's pick location)."""

    LEFT = "left"
    """The left surface zone."""
    RIGHT = "right"
    """The right surface zone."""
    TOP = "top"
    """The top surface zone."""
    BOTTOM = "bottom"
    """The bottom surface zone."""
    CENTER = "center"
    """The center surface zone."""
    SURFACE = "surface"
    """Any of the five surface zones (a cube that lies on the table, not on a plate)."""
    RED_PLANE = "red plane"
    """The red plate's stack."""
    GREEN_PLANE = "green plane"
    """The green plate's stack."""
    BLUE_PLANE = "blue plane"
    """The blue plate's stack."""
    STORAGE = "storage area"
    """The storage (yellow) plate's stack."""
    STACKS = "stacks"
    """Any of the red, green and blue plate stacks."""
    PLATES = "plates"
    """Any of the four plate stacks, storage included."""

    def covers(self, loc: Location) -> bool:
        """True when a cube resting at ``loc`` is taken from this source."""
        if self == Source.SURFACE:
            return isinstance(loc, Zone)
        if self == Source.STACKS:
            return loc in COLOR_PLATES
        if self == Source.PLATES:
            return isinstance(loc, Plate)
        return loc.value == self.value


class Target(StrEnum):
    """Where a step puts cubes (``to``)."""

    RED_PLANE = "red plane"
    """On the red plate's stack."""
    GREEN_PLANE = "green plane"
    """On the green plate's stack."""
    BLUE_PLANE = "blue plane"
    """On the blue plate's stack."""
    STORAGE = "storage area"
    """On the storage (yellow) plate's stack."""
    MATCHING = "matching"
    """The plate of the cube's own colour (red cube -> red plane)."""
    RANDOM = "random"
    """A free spot on the surface, chosen by the cell (``PlaceCube(random)``)."""
    ON_RED = "red cube"
    """On top of an exposed red cube."""
    ON_GREEN = "green cube"
    """On top of an exposed green cube."""
    ON_BLUE = "blue cube"
    """On top of an exposed blue cube."""
    ORIGIN = "origin"
    """Back where the cube was before this program last moved it (a plate, or a free spot
    in the zone it came from)."""
    LEFT = "left"
    """A free spot in the left zone (``PlaceCube(left)``, seeded like ``random``)."""
    RIGHT = "right"
    """A free spot in the right zone."""
    TOP = "top"
    """A free spot in the top zone."""
    BOTTOM = "bottom"
    """A free spot in the bottom zone."""
    CENTER = "center"
    """A free spot in the center zone."""


class HistoryLabel(StrEnum):
    """Labels bound before the first step, from the cell's move history (earlier
    instructions on the same cell); a step may refer to them but not bind them."""

    LAST_MOVE = "last_move"
    """The cube of the cell's latest move ("put it back")."""
    LAST_INSTRUCTION = "last_instruction"
    """Every cube the latest earlier instruction moved, in the order it first moved them
    ("undo that", "the cubes you moved last time")."""
    FIRST_MOVE = "first_move"
    """The first cube the latest earlier instruction moved ("the one you moved first")."""


class RefOrder(StrEnum):
    """In which order a step moves the cubes of a reference."""

    ANY = "any"
    """Whatever order the compiler finds (exposed tops first; constraints decide)."""
    AS_BOUND = "as_bound"
    """The order in which the reference's cubes were bound ("in that order")."""
    REVERSE = "reverse"
    """The reverse of that order ("in reverse order")."""


class Pick(StrEnum):
    """Which of the transfers a :class:`MoveSet` matches."""

    ALL = "all"
    """Every matching transfer."""
    FIRST = "first"
    """The first matching transfer."""
    LAST = "last"
    """The last matching transfer ("the final placement on each plate")."""
    NTH = "nth"
    """The n-th matching transfer (1-based; ``n`` says which): "the second red"."""


class Position(StrEnum):
    """Where a contiguous block of transfers must sit in the sequence."""

    ANY = "any"
    """Anywhere, as long as the block is unbroken."""
    START = "start"
    """The block opens the sequence."""
    MIDDLE = "middle"
    """Neither the first nor the last transfer is in the block."""
    END = "end"
    """The block closes the sequence."""


Count = int | Literal["all"]
"""How many cubes a move takes: a positive number or ``"all"`` of the matching cubes."""


_SYNONYMS: dict[type[StrEnum], dict[str, StrEnum]] = {
    Target: {
        "sort planes": Target.MATCHING,  # the registry's PlaceCube value
        "matching plate": Target.MATCHING,
        "matching plane": Target.MATCHING,
        "own plate": Target.MATCHING,
        "surface": Target.RANDOM,
        "random surface": Target.RANDOM,
        "free spot": Target.RANDOM,
        "back": Target.ORIGIN,
    },
    Source: {
        "any": Source.SURFACE,  # the registry's TargetedSearch zone "any"
        "table": Source.SURFACE,
        "stack": Source.STACKS,
    },
}
"""Other words accepted on input (JSON written by people or an LLM); output is canonical."""


def parse_enum(cls: type[StrEnum], value: Any, what: str) -> Any:
    key = " ".join(str(value).strip().lower().replace("_", " ").split())
    for member in cls:
        if key == member.value.replace("_", " "):
            return member
    if key in _SYNONYMS.get(cls, {}):
        return _SYNONYMS[cls][key]
    if cls is Source or cls is Target:
        try:
            loc: Location | None = parse_location(key)
        except LangrobotError:  # not a location name
            loc = None
        if loc is not None and loc.value in {m.value for m in cls}:
            return cls(loc.value)
    raise ProgramError(f"{what}: unknown value {value!r}; allowed: {choices(m.value for m in cls)}")


def parse_colors(value: Any, what: str) -> tuple[Color, ...]:
    if value is None:
        return ()
    items = [value] if isinstance(value, str) else list(value)
    out = []
    for item in items:
        try:
            out.append(parse_color(item))
        except LangrobotError:
            raise ProgramError(
                f"{what}: unknown colour {item!r}; allowed: {choices(c.value for c in Color)}"
            ) from None
    return tuple(out)


def parse_sources(value: Any, what: str) -> tuple[Source, ...]:
    if value is None:
        return ()
    items = [value] if isinstance(value, str) else list(value)
    return tuple(parse_enum(Source, item, what) for item in items)


def parse_plate(value: Any, what: str) -> Plate:
    try:
        loc: Location | None = parse_location(value)
    except LangrobotError:
        loc = None
    if not isinstance(loc, Plate):
        raise ProgramError(
            f"{what}: {value!r} is not a plate; allowed: {choices(p.value for p in Plate)}"
        )
    return loc


def object_keys(data: Any, allowed: set[str], what: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ProgramError(f"{what} must be a JSON object, got {type(data).__name__}")
    extra = sorted(set(data) - allowed)
    if extra:
        raise ProgramError(f"{what}: unknown key(s) {extra}; allowed: {choices(sorted(allowed))}")
    return data


def parse_label(value: Any, what: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or not value.strip():
        raise ProgramError(f"{what} must be a non-empty string")
    return value.strip()


def parse_count(value: Any, what: str) -> Count:
    if value == "all":
        return "all"
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ProgramError(f"{what} must be a positive integer or 'all', got {value!r}")
    return value


def drop_empty(d: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in d.items() if v not in (None, [], ())}


def json_field(
    *,
    name: str | None = None,
    min_items: int | None = None,
    minimum: int | None = None,
    min_length: int | None = None,
    default: Any = MISSING,
    default_factory: Any = MISSING,
) -> Any:
    """A dataclass field with what its JSON form adds to the Python type.

    ``name`` is the JSON key when it differs from the attribute ("from" for ``sources``);
    ``min_items``, ``minimum`` and ``min_length`` bound arrays, integers and strings in
    the generated JSON Schema (:mod:`langrobot.planning.program.schema`).
    """
    meta = {
        key: value
        for key, value in (
            ("json", name),
            ("min_items", min_items),
            ("minimum", minimum),
            ("min_length", min_length),
        )
        if value is not None
    }
    return field(default=default, default_factory=default_factory, metadata=meta)
