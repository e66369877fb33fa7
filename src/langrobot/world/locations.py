"""Names of the things in the cell: cube colours, surface zones and plates.

The names are the thesis's and the skill registry's. Synonyms a person may type
("centre", "yellow plate", "storage") are resolved here, in one place.
"""

from __future__ import annotations

from enum import StrEnum

from langrobot.errors import SceneError, choices


class Color(StrEnum):
    """A cube colour. The default cell has exactly these three."""

    RED = "red"
    """Red cubes; their sorting destination is the red plane."""
    GREEN = "green"
    """Green cubes; their sorting destination is the green plane."""
    BLUE = "blue"
    """Blue cubes; their sorting destination is the blue plane."""


class Zone(StrEnum):
    """A surface area of the 3 x 3 work grid that is not a plate."""

    LEFT = "left"
    """Middle row, left column as seen in the overhead image (+y)."""
    RIGHT = "right"
    """Middle row, right column (-y)."""
    TOP = "top"
    """Far row (+x), middle column."""
    BOTTOM = "bottom"
    """Near row (towards the robot), middle column."""
    CENTER = "center"
    """The middle cell of the grid."""


class Plate(StrEnum):
    """A coloured plate on which cubes are stacked."""

    RED = "red plane"
    """Far row, left column."""
    GREEN = "green plane"
    """Far row, right column."""
    BLUE = "blue plane"
    """Near row, right column."""
    STORAGE = "storage area"
    """The yellow plate: near row, left column; a buffer for intermediate stacks."""


Location = Zone | Plate
"""Where a cube can rest: a surface zone or a plate."""

ALL_LOCATIONS: tuple[Location, ...] = (
    Plate.RED,
    Plate.GREEN,
    Plate.BLUE,
    Plate.STORAGE,
    Zone.LEFT,
    Zone.RIGHT,
    Zone.TOP,
    Zone.BOTTOM,
    Zone.CENTER,
)
"""Every location, plates first, in the order the run record lists them."""

COLOR_PLATES: tuple[Plate, ...] = (Plate.RED, Plate.GREEN, Plate.BLUE)
"""The three sorting plates (``zone: stack`` in TargetedSearch)."""


def plate_for(color: Color) -> Plate:
    """The sorting plate of a colour (``sort_planes``)."""
    return Plate(f"{Color(color).value} plane")


_LOCATION_SYNONYMS: dict[str, Location] = {
    "centre": Zone.CENTER,
    "middle": Zone.CENTER,
    "storage": Plate.STORAGE,
    "storage plane": Plate.STORAGE,
    "storage plate": Plate.STORAGE,
    "storage stack": Plate.STORAGE,
    "yellow plane": Plate.STORAGE,
    "yellow plate": Plate.STORAGE,
    "yellow": Plate.STORAGE,
}
for _plate in COLOR_PLATES:
    _c = _plate.value.split()[0]
    _LOCATION_SYNONYMS[f"{_c} plate"] = _plate
    _LOCATION_SYNONYMS[f"{_c} stack"] = _plate


def parse_location(name: str) -> Location:
    """Resolve a location name or synonym (case-insensitive) to a :data:`Location`.

    Raises :class:`SceneError` listing the valid names.
    """
    key = " ".join(str(name).strip().lower().replace("_", " ").split())
    for loc in ALL_LOCATIONS:
        if key == loc.value:
            return loc
    if key in _LOCATION_SYNONYMS:
        return _LOCATION_SYNONYMS[key]
    if key.endswith(" zone") and key[: -len(" zone")] in {z.value for z in Zone}:
        return Zone(key[: -len(" zone")])
    raise SceneError(
        f"unknown location {name!r}; allowed: {choices(loc.value for loc in ALL_LOCATIONS)}"
        " (synonyms: centre, storage, storage plane, yellow plane, '<colour> plate')"
    )


def parse_color(name: str) -> Color:
    """Resolve a colour name (case-insensitive; r/g/b accepted) to a :class:`Color`."""
    key = str(name).strip().lower()
    short = {"r": Color.RED, "g": Color.GREEN, "b": Color.BLUE}
    if key in short:
        return short[key]
    try:
        return Color(key)
    except ValueError:
        raise SceneError(
            f"unknown cube colour {name!r}; allowed: {choices(c.value for c in Color)}"
        ) from None


def is_plate(loc: Location) -> bool:
    """True for the four plates, False for the five surface zones."""
    return isinstance(loc, Plate)
