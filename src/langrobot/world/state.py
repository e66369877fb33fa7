"""The symbolic world state: cubes, piles (stacks) per location, what the tool holds.

Pure Python: no MuJoCo, no Redis. The skills' effects on this state live in
:mod:`langrobot.world.effects`; the validator, the compiler, the executor's
target selection and the benchmark checkers all use the same state and effects.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from langrobot.world.layout import DEFAULT_LAYOUT, CellLayout
from langrobot.world.locations import ALL_LOCATIONS, Color, Location, Plate, parse_location
from langrobot.world.placement import initial_positions
from langrobot.world.scene import SceneSpec


@dataclass(frozen=True)
class Cube:
    """A cube: stable id (``red-1``) and colour."""

    id: str
    color: Color


@dataclass
class Pile:
    """Cubes standing on each other at one spot, bottom -> top.

    A plate carries at most one pile (its stack); a surface zone can carry several
    piles side by side (usually single cubes).
    """

    location: Location
    xy: tuple[float, float]
    cubes: list[str] = field(default_factory=list)

    @property
    def top(self) -> str | None:
        return self.cubes[-1] if self.cubes else None


@dataclass(frozen=True)
class Move:
    """One cube released somewhere other than where it was picked up (run record ``moves``)."""

    cube: str
    color: Color
    source: Location
    destination: Location

    def to_dict(self) -> dict[str, str]:
        return {
            "cube": self.cube,
            "color": self.color.value,
            "from": self.source.value,
            "to": self.destination.value,
        }


@dataclass
class WorldState:
    """Everything the world model knows: cubes, piles, the tool, and sequence bookkeeping."""

    cubes: Mapping[str, Cube]
    """Id -> cube, read-only (a ``MappingProxyType``): copies share it safely. Code that
    adds or forgets cubes (the perception merge) assigns a new mapping."""
    piles: list[Pile]
    seed: int = 0
    layout: CellLayout = DEFAULT_LAYOUT
    held: str | None = None
    """Id of the cube on the suction cup, if any."""
    held_from: Location | None = None
    """Where the held cube was picked up."""
    selected: str | None = None
    """Id of the cube the last TargetedSearch selected (``current_color_pos``)."""
    color_order: list[Color] | None = None
    """StackingInit's colour sequence (``color_order``)."""
    stack_index: int = 0
    """StackingAdvance's pointer into :attr:`color_order` (``stack_index``)."""
    stack_target_loc: str | None = None
    """StackingInit's destination, used by a PlaceCube without ``target_loc``."""
    random_placements: int = 0
    """How many ``random`` placements happened so far (seeds the next free-spot draw)."""
    moves: list[Move] = field(default_factory=list)

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "cubes" and not isinstance(value, MappingProxyType):
            value = MappingProxyType(dict(value))  # never mutated in place, so shared by copies
        object.__setattr__(self, name, value)

    # --- construction -------------------------------------------------------------

    @classmethod
    def from_scene(cls, scene: SceneSpec, layout: CellLayout = DEFAULT_LAYOUT) -> WorldState:
        """The state a scene file starts in (positions from the scene's seed)."""
        positions = initial_positions(scene, layout)
        cubes: dict[str, Cube] = {}
        piles: list[Pile] = []
        plate_piles: dict[Location, Pile] = {}
        for spec in scene.cube_specs():
            cubes[spec.id] = Cube(spec.id, spec.color)
            if isinstance(spec.location, Plate):
                pile = plate_piles.get(spec.location)
                if pile is None:
                    pile = Pile(spec.location, layout.center_of(spec.location))
                    plate_piles[spec.location] = pile
                    piles.append(pile)
                pile.cubes.append(spec.id)
            else:
                piles.append(Pile(spec.location, positions[spec.id], [spec.id]))
        return cls(cubes=cubes, piles=piles, seed=scene.seed, layout=layout)

    def copy(self) -> WorldState:
        """An independent copy (cheap: the compiler copies states while searching).

        Piles, moves and the colour order are copied; the read-only cube map is shared.
        """
        return WorldState(
            cubes=self.cubes,
            piles=[Pile(p.location, p.xy, list(p.cubes)) for p in self.piles],
            seed=self.seed,
            layout=self.layout,
            held=self.held,
            held_from=self.held_from,
            selected=self.selected,
            color_order=list(self.color_order) if self.color_order is not None else None,
            stack_index=self.stack_index,
            stack_target_loc=self.stack_target_loc,
            random_placements=self.random_placements,
            moves=list(self.moves),
        )

    # --- queries ------------------------------------------------------------------

    def color_of(self, cube_id: str) -> Color:
        return self.cubes[cube_id].color

    def pile_of(self, cube_id: str) -> Pile | None:
        for pile in self.piles:
            if cube_id in pile.cubes:
                return pile
        return None

    def location_of(self, cube_id: str) -> Location | None:
        """Where a cube rests, or None while it is held."""
        pile = self.pile_of(cube_id)
        return pile.location if pile else None

    def level_of(self, cube_id: str) -> int | None:
        pile = self.pile_of(cube_id)
        return pile.cubes.index(cube_id) if pile else None

    def plate_pile(self, plate: Plate) -> Pile | None:
        for pile in self.piles:
            if pile.location == plate:
                return pile
        return None

    def stack(self, loc: Location) -> list[str]:
        """Cube ids at a location: a plate's stack bottom -> top; a zone's cubes pile by pile."""
        return [c for pile in self.piles if pile.location == loc for c in pile.cubes]

    def exposed(self) -> list[tuple[str, Pile]]:
        """Every cube that can be picked (the top of each pile), with its pile."""
        return [(pile.top, pile) for pile in self.piles if pile.top is not None]

    def final(self) -> dict[str, list[str]]:
        """Colours per location in the run record's ``final`` form (all nine locations)."""
        return {
            loc.value: [self.color_of(c).value for c in self.stack(loc)] for loc in ALL_LOCATIONS
        }

    def occupied_xy(self) -> list[tuple[float, float]]:
        return [pile.xy for pile in self.piles if pile.cubes]

    # --- JSON -----------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """A JSON form: cubes, piles with positions, the tool, sequence bookkeeping."""
        return {
            "seed": self.seed,
            "cubes": {c.id: c.color.value for c in self.cubes.values()},
            "piles": [
                {"location": p.location.value, "xy": list(p.xy), "cubes": list(p.cubes)}
                for p in self.piles
                if p.cubes
            ],
            "held": self.held,
            "held_from": self.held_from.value if self.held_from else None,
            "random_placements": self.random_placements,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any], layout: CellLayout = DEFAULT_LAYOUT) -> WorldState:
        """Inverse of :meth:`to_dict`."""
        cubes = {cid: Cube(cid, Color(col)) for cid, col in data["cubes"].items()}
        piles = [
            Pile(
                parse_location(p["location"]),
                (float(p["xy"][0]), float(p["xy"][1])),
                list(p["cubes"]),
            )
            for p in data["piles"]
        ]
        held_from = data.get("held_from")
        return cls(
            cubes=cubes,
            piles=piles,
            seed=int(data.get("seed", 0)),
            layout=layout,
            held=data.get("held"),
            held_from=parse_location(held_from) if held_from else None,
            random_placements=int(data.get("random_placements", 0)),
        )
