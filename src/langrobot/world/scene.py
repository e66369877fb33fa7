"""Scene files: which cubes start where, and the seed (docs/architecture.md "Scene files").

A scene is YAML or JSON::

    seed: 7
    cubes:
      center: [red, red, green, blue]
      right: [green, blue]
      storage area: [blue, red]   # plates list bottom -> top

Cube ids are ``<colour>-<n>``, numbered per colour in the order the scene lists them.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from langrobot.errors import SceneError, choices
from langrobot.files import FileTooLargeError, read_limited
from langrobot.world.locations import (
    ALL_LOCATIONS,
    Color,
    Location,
    Plate,
    parse_color,
    parse_location,
)

MAX_CUBES_PER_ZONE = 6
"""A surface zone holds at most this many cubes side by side."""
MAX_STACK_HEIGHT = 6
"""A plate stack holds at most this many cubes."""


MAX_SCENE_FILE_BYTES = 1 << 20
"""A scene file larger than this (1 MiB) is refused after reading one byte more."""


def check_seed(seed: object) -> int:
    """The one rule for a seed, in a scene file and on the command line (``--seed``):
    a non-negative integer. Raises :class:`SceneError`."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SceneError(f"a seed must be a non-negative integer, got {seed!r}")
    return seed


@dataclass(frozen=True)
class CubeSpec:
    """One cube of a scene: its stable id, colour and starting location."""

    id: str
    color: Color
    location: Location
    level: int
    """Position in the starting stack (plates) or index in the zone (surface)."""


@dataclass(frozen=True)
class SceneSpec:
    """What a scene file says: the seed and the cubes per location."""

    seed: int = 0
    cubes: Mapping[Location, tuple[Color, ...]] = field(default_factory=dict)

    def cube_specs(self) -> list[CubeSpec]:
        """Every cube with its id, in scene order."""
        counts: dict[Color, int] = {}
        out: list[CubeSpec] = []
        for loc, colors in self.cubes.items():
            for level, color in enumerate(colors):
                counts[color] = counts.get(color, 0) + 1
                out.append(CubeSpec(f"{color.value}-{counts[color]}", color, loc, level))
        return out

    def to_dict(self) -> dict[str, Any]:
        """The JSON form used in the run record (``scene``)."""
        return {
            "seed": self.seed,
            "cubes": {loc.value: [c.value for c in colors] for loc, colors in self.cubes.items()},
        }

    def with_seed(self, seed: int) -> SceneSpec:
        """The same cubes with another seed (:func:`check_seed`: the scene file's rule)."""
        return SceneSpec(seed=check_seed(seed), cubes=dict(self.cubes))

    def color_counts(self) -> dict[Color, int]:
        """How many cubes of each colour the scene has."""
        out = {c: 0 for c in Color}
        for colors in self.cubes.values():
            for c in colors:
                out[c] += 1
        return out


DEFAULT_SCENE = SceneSpec(
    seed=0,
    cubes={
        parse_location("center"): (Color.RED, Color.RED, Color.GREEN, Color.BLUE),
        parse_location("right"): (Color.GREEN, Color.BLUE),
    },
)
"""The thesis's scene: center holds red, red, green, blue; right holds green, blue."""


def scene_from_dict(data: Mapping[str, Any]) -> SceneSpec:
    """Build a :class:`SceneSpec` from the parsed YAML/JSON form, checking every field."""
    if not isinstance(data, Mapping):
        raise SceneError(
            f"a scene must be a mapping with keys 'seed' and 'cubes', got {type(data).__name__}"
        )
    unknown = set(data) - {"seed", "cubes"}
    if unknown:
        raise SceneError(f"unknown scene key(s) {sorted(unknown)}; allowed: 'seed', 'cubes'")
    seed = check_seed(data.get("seed", 0))
    raw = data.get("cubes", {}) or {}
    if not isinstance(raw, Mapping):
        raise SceneError("scene 'cubes' must map locations to lists of colours")
    cubes: dict[Location, tuple[Color, ...]] = {}
    for key, value in raw.items():
        loc = parse_location(key)
        if loc in cubes:
            raise SceneError(f"location {loc.value!r} is listed twice in the scene")
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list | tuple):
            raise SceneError(f"cubes at {loc.value!r} must be a list of colours, got {value!r}")
        colors = tuple(parse_color(v) for v in value)
        limit = MAX_STACK_HEIGHT if isinstance(loc, Plate) else MAX_CUBES_PER_ZONE
        if len(colors) > limit:
            kind = "a plate stack" if isinstance(loc, Plate) else "a surface zone"
            raise SceneError(f"{len(colors)} cubes at {loc.value!r}: {kind} holds at most {limit}")
        if colors:
            cubes[loc] = colors
    # keep a canonical location order so that ids do not depend on key order quirks
    ordered = {loc: cubes[loc] for loc in sorted(cubes, key=_file_order(raw, cubes))}
    return SceneSpec(seed=seed, cubes=ordered)


def _file_order(raw: Mapping[str, Any], cubes: Mapping[Location, Any]):
    order = [parse_location(k) for k in raw]
    return lambda loc: order.index(loc)


def load_scene(path: str | Path) -> SceneSpec:
    """Read a scene from a ``.yaml``, ``.yml`` or ``.json`` file."""
    p = Path(path)
    try:
        raw = read_limited(p, MAX_SCENE_FILE_BYTES, f"scene file {str(p)!r}")
    except OSError as exc:
        raise SceneError(f"cannot read scene file {str(p)!r}: {exc.strerror}") from None
    except FileTooLargeError as exc:
        raise SceneError(str(exc)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(
            f"scene file {str(p)!r} is not valid UTF-8 (byte 0x{raw[exc.start]:02x} at offset "
            f"{exc.start}); save it as UTF-8"
        ) from None
    try:
        data = json.loads(text) if p.suffix == ".json" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as exc:
        raise SceneError(f"scene file {str(p)!r} is not valid YAML/JSON: {exc}") from None
    except (RecursionError, ValueError) as exc:  # absurd nesting or number literals
        raise SceneError(
            f"scene file {str(p)!r} cannot be read ({type(exc).__name__}); a scene is a "
            "mapping of 'seed' and 'cubes' (see docs/architecture.md)"
        ) from None
    return scene_from_dict(data or {})


def location_names() -> list[str]:
    """All location names, for help texts."""
    return [loc.value for loc in ALL_LOCATIONS]


__all__ = [
    "CubeSpec",
    "SceneSpec",
    "DEFAULT_SCENE",
    "scene_from_dict",
    "load_scene",
    "choices",
    "location_names",
]
