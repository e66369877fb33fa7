"""The goal solver's model of the cell: places, abstract states, the goal test and the bound.

A :class:`GoalModel` is built once per (goal, world state). It turns the world state into
an abstract state over *labels*: a cube the goal names by id keeps its id, every other cube
is known by its colour only (two green cubes are interchangeable, so the search does not
tell them apart). Places are the four plates, each surface zone a condition names, and one
**buffer** that stands for all the other zones (which zone a set-aside cube goes to does not
change the number of moves; the plan writer picks one).

The cell's rules, as the world model applies them (:mod:`langrobot.world.effects`):
only the top of a pile is picked; a plate holds one stack of at most ``MAX_STACK_HEIGHT``
cubes; a zone holds up to ``MAX_CUBES_PER_ZONE`` cubes side by side (a cube put in a zone
starts a pile of its own); a cube on the suction cup is put down before anything else.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from enum import StrEnum

from langrobot.planning.compiling.goal_places import PlaceSpec, Summary, cycles
from langrobot.planning.program.goals import (
    ColorCountGoal,
    ContentsGoal,
    Goal,
    KeepGoal,
    OnlyColorsGoal,
    Others,
    PlaceCondition,
    SortedGoal,
    StackGoal,
    is_cube_id,
    item_color,
)
from langrobot.world.locations import Color, Location, Plate, Zone, plate_for
from langrobot.world.scene import MAX_CUBES_PER_ZONE, MAX_STACK_HEIGHT
from langrobot.world.state import WorldState

PLATES: tuple[Plate, ...] = (Plate.RED, Plate.GREEN, Plate.BLUE, Plate.STORAGE)

Pile = tuple[str, ...]
Entry = tuple[str, ...] | tuple[Pile, ...]
"""A plate: its labels bottom -> top. A zone or the buffer: its piles, sorted."""
State = tuple[Entry, ...]
Move = tuple[str, int, int]
"""(label, from place, to place)."""


class PlaceKind(StrEnum):
    """What a place of the model is."""

    PLATE = "plate"
    """One of the four plates: one stack."""
    ZONE = "zone"
    """A surface zone a goal condition names."""
    BUFFER = "buffer"
    """Every surface zone no condition names, as one place."""


@dataclass(frozen=True)
class Place:
    """A place of the model."""

    kind: PlaceKind
    location: Location | None
    """The plate or zone (None for the buffer)."""
    zones: tuple[Zone, ...]
    """The surface zones it covers (the buffer: several)."""
    capacity: int
    receives: bool
    """Cubes may be put here."""
    gives: bool
    """Cubes may be taken from here."""

    @property
    def name(self) -> str:
        return self.location.value if self.location is not None else "a free zone"


# --- the model ---------------------------------------------------------------------------


@dataclass
class GoalModel:
    """Places, labels and rules for one goal on one starting state."""

    places: tuple[Place, ...]
    specs: tuple[PlaceSpec | None, ...]
    colors: dict[str, str]
    """Label -> colour."""
    allowed: dict[str, frozenset[int] | None]
    """Label -> the places a sorted condition lets it end on (None: anywhere)."""
    kept: frozenset[str]
    """Labels (cube ids) that must not move."""
    start: State
    held: str | None
    label_of: dict[str, str]
    """Cube id -> label."""
    buffer: int | None
    """Index of the buffer place, if there is one."""
    _cache: dict[tuple[int, Entry], tuple[list[str], list[str], list[tuple[str, object]]]] = field(
        default_factory=dict, repr=False
    )
    _summaries: dict[tuple[int, Entry], Summary | None] = field(default_factory=dict, repr=False)
    forced: dict[str, int] = field(default_factory=dict)
    """Label -> the one plate it can end on (a sorted rule, or every cube of its colour is
    needed on that plate)."""

    def index_of(self, loc: Location) -> int:
        for i, p in enumerate(self.places):
            if p.location == loc or (loc in p.zones):
                return i
        raise KeyError(loc)

    # --- reading a state -------------------------------------------------------------

    def labels_at(self, state: State, i: int) -> list[str]:
        entry = state[i]
        if self.places[i].kind == PlaceKind.PLATE:
            return list(entry)  # type: ignore[arg-type]
        return [lb for pile in entry for lb in pile]  # type: ignore[union-attr]

    def _place_info(
        self, i: int, entry: Entry
    ) -> tuple[list[str], list[str], list[tuple[str, object]]]:
        """(may stay, must leave, still needed) for one place's contents, remembered: the
        same contents recur in many states."""
        key = (i, entry)
        info = self._cache.get(key)
        if info is None:
            keep, leave = self._fine_entry(i, entry, set())
            spec = self.specs[i]
            needs = spec.needs(keep, self.colors) if spec is not None else []
            info = self._cache[key] = (keep, leave, needs)
        return info

    def _summary(self, i: int, entry: Entry) -> Summary | None:
        """The bound's counts for one place's contents (None when it still needs a cube by
        id: then the bound looks at every place together)."""
        key = (i, entry)
        if key in self._summaries:
            return self._summaries[key]
        _, leave, needs = self._place_info(i, entry)
        out: Summary | None = None
        if all(kind != "id" for kind, _ in needs):
            leave_colors: Counter[str] = Counter(self.colors[lb] for lb in leave)
            need_colors: Counter[str] = Counter(what for kind, what in needs if kind == "col")  # type: ignore[misc]
            plate = self.places[i].kind == PlaceKind.PLATE and bool(leave)
            twice = sum(1 for lb in leave if self.forced.get(lb) == i) if plate else 0
            target = self.forced.get(leave[0]) if plate else None
            out = Summary(
                len(leave),
                dict(leave_colors),
                dict(need_colors),
                sum(1 for kind, _ in needs if kind == "any"),
                twice,
                target if target != i else None,
                plate,
            )
        self._summaries[key] = out
        return out

    def _fast_bound(self, state: State, held: str | None) -> int | None:
        """:meth:`bound` from the remembered per-place counts, when no cube is needed by id."""
        moving = 1 if held is not None else 0
        moving_color: dict[str, int] = {}
        if held is not None:
            moving_color[self.colors[held]] = 1
        per_color: dict[str, int] = {}
        any_need = twice = 0
        edges: dict[int, int] = {}
        dirty: set[int] = set()
        for i, entry in enumerate(state):
            summary = self._summary(i, entry)
            if summary is None:
                return None
            moving += summary.leaving
            for c, n in summary.leave_colors.items():
                moving_color[c] = moving_color.get(c, 0) + n
            for c, n in summary.need_colors.items():
                per_color[c] = per_color.get(c, 0) + n
            any_need += summary.any_need
            twice += summary.twice
            if summary.dirty:
                dirty.add(i)
                if summary.target is not None:
                    edges[i] = summary.target
        if edges:
            twice += cycles({i: j for i, j in edges.items() if j in dirty})
        extra = sum(max(0, n - moving_color.get(c, 0)) for c, n in per_color.items())
        spare = sum(max(0, n - per_color.get(c, 0)) for c, n in moving_color.items())
        return moving + extra + max(0, any_need - spare) + twice

    def _fine(self, state: State, i: int, needed_ids: set[str]) -> tuple[list[str], list[str]]:
        """(labels that may stay, labels that must leave) at place ``i``."""
        return self._fine_entry(i, state[i], needed_ids)

    def _fine_entry(
        self, i: int, entry: Entry, needed_ids: set[str]
    ) -> tuple[list[str], list[str]]:
        spec = self.specs[i]
        tracker = spec.tracker(self.colors) if spec is not None else None
        keep: list[str] = []
        leave: list[str] = []
        piles = [entry] if self.places[i].kind == PlaceKind.PLATE else list(entry)
        for pile in piles:
            blocked = False
            for label in pile:  # type: ignore[union-attr]
                allowed = self.allowed.get(label)
                good = (
                    not blocked
                    and (allowed is None or i in allowed)
                    and label not in needed_ids
                    and (tracker is None or tracker.admit(label))
                )
                if good:
                    keep.append(label)
                else:
                    blocked = True
                    leave.append(label)
        return keep, leave

    def is_goal(self, state: State) -> bool:
        for i, spec in enumerate(self.specs):
            labels = self.labels_at(state, i)
            if spec is not None and not spec.complete(labels, self.colors):
                return False
            for label in labels:
                allowed = self.allowed.get(label)
                if allowed is not None and i not in allowed:
                    return False
        return True

    def bound(self, state: State, held: str | None = None) -> int:
        """A lower bound on the moves still needed (admissible).

        Every cube that must leave its place moves at least once; every position a place
        still needs is filled by a cube that moves; a needed cube that must first leave the
        very plate it is needed on moves twice.
        """
        fast = self._fast_bound(state, held)
        if fast is not None:
            return fast
        wanted_ids: dict[str, int] = {}
        needs_all: list[tuple[int, tuple[str, object]]] = []
        first = [self._place_info(i, entry) for i, entry in enumerate(state)]
        for i, (_, _, needs) in enumerate(first):
            for need in needs:
                needs_all.append((i, need))
                if need[0] == "id":
                    wanted_ids[need[1]] = i  # type: ignore[index]
        moving: Counter[str] = Counter()
        twice = 0
        wanted = set(wanted_ids)
        edges: dict[int, int] = {}
        dirty: set[int] = set()
        for i, place in enumerate(self.places):
            keep, leave, _ = first[i]
            if wanted and wanted.intersection(keep):
                _, leave = self._fine(state, i, wanted)
            for label in leave:
                moving[label] += 1
            if place.kind != PlaceKind.PLATE or not leave:
                continue
            dirty.add(i)
            for label in leave:
                if self.forced.get(label, wanted_ids.get(label)) == i:
                    twice += 1  # it must leave the plate it has to end on
            target = self.forced.get(leave[0], wanted_ids.get(leave[0]))
            if target is not None and target != i:
                edges[i] = target
        twice += cycles({i: j for i, j in edges.items() if j in dirty})
        if held is not None:
            moving[held] += 1
        for label in wanted_ids:
            if moving[label] == 0:
                moving[label] += 1
        per_color: Counter[str] = Counter()
        any_need = 0
        for _, (kind, what) in needs_all:
            if kind == "id":
                per_color[self.colors[what]] += 1  # type: ignore[index]
            elif kind == "col":
                per_color[what] += 1  # type: ignore[index]
            else:
                any_need += 1
        moving_color: Counter[str] = Counter()
        for label, n in moving.items():
            moving_color[self.colors[label]] += n
        extra = sum(max(0, per_color[c] - moving_color[c]) for c in per_color)
        spare = sum(max(0, moving_color[c] - per_color[c]) for c in moving_color)
        extra += max(0, any_need - spare)
        return sum(moving.values()) + extra + twice

    # --- moves -------------------------------------------------------------------------

    def _count(self, state: State, i: int) -> int:
        if self.places[i].kind == PlaceKind.PLATE:
            return len(state[i])
        return sum(len(p) for p in state[i])  # type: ignore[misc]

    def destinations(self, state: State, source: int | None) -> Iterator[int]:
        for j, place in enumerate(self.places):
            if j == source or not place.receives:
                continue
            if self._count(state, j) < place.capacity:
                yield j

    def tops(self, state: State, i: int) -> list[str]:
        place = self.places[i]
        if not place.gives:
            return []
        if place.kind == PlaceKind.PLATE:
            return [state[i][-1]] if state[i] else []  # type: ignore[list-item]
        return sorted({pile[-1] for pile in state[i]})  # type: ignore[index]

    def apply(self, state: State, move: Move, *, held: bool = False) -> State:
        label, src, dst = move
        out = list(state)
        if not held:
            out[src] = self._taken(state, src, label)
        if self.places[dst].kind == PlaceKind.PLATE:
            out[dst] = (*state[dst], label)  # type: ignore[misc]
        else:
            out[dst] = tuple(sorted((*state[dst], (label,))))  # type: ignore[arg-type]
        return tuple(out)

    def _taken(self, state: State, i: int, label: str) -> Entry:
        if self.places[i].kind == PlaceKind.PLATE:
            return state[i][:-1]
        piles = list(state[i])
        for k, pile in enumerate(piles):
            if pile[-1] == label:  # type: ignore[index]
                rest = pile[:-1]  # type: ignore[index]
                if rest:
                    piles[k] = rest
                else:
                    del piles[k]
                return tuple(sorted(piles))  # type: ignore[arg-type]
        raise ValueError(f"{label} is not on top at {self.places[i].name}")

    def successors(self, state: State, last: tuple[str, int] | None) -> Iterator[Move]:
        """Every legal move; never the cube just put down again (one move would do)."""
        for i in range(len(self.places)):
            for label in self.tops(state, i):
                if label in self.kept or (last is not None and last == (label, i)):
                    continue
                for j in self.destinations(state, i):
                    if i == self.buffer and j == self.buffer:
                        continue
                    yield (label, i, j)


# --- building the model --------------------------------------------------------------------


def named_ids(goal: Goal) -> set[str]:
    out: set[str] = set()
    for c in goal.conditions:
        if isinstance(c, StackGoal | ContentsGoal):
            out.update(i for i in c.cubes if is_cube_id(i))
        elif isinstance(c, SortedGoal | KeepGoal):
            out.update(c.cubes)
    return out


def _spec_for(goal: Goal, loc: Location) -> PlaceSpec | None:
    exact: tuple[str, ...] | None = None
    multi: list[Counter[str]] = []
    only: list[tuple[frozenset[str], bool]] = []
    counts: list[tuple[str | None, int]] = []
    for c in goal.conditions:
        if not isinstance(c, PlaceCondition) or c.at != loc:
            continue
        if isinstance(c, StackGoal):
            exact = c.cubes
        elif isinstance(c, ContentsGoal):
            multi.append(Counter(c.cubes))
        elif isinstance(c, OnlyColorsGoal):
            only.append((frozenset(x.value for x in c.colors), c.at_least_one))
        elif isinstance(c, ColorCountGoal):
            counts.append((c.color.value if c.color else None, c.count))
    if exact is None and not multi and not only and not counts:
        return None
    return PlaceSpec(exact, tuple(multi), tuple(only), tuple(counts))


def _sorted_rule(
    goal: Goal, label: str, color: str, plates: dict[Plate, int]
) -> frozenset[int] | None:
    rule: frozenset[int] | None = None
    for c in goal.conditions:
        if not isinstance(c, SortedGoal):
            continue
        chosen = label in c.cubes or color in c.colors or (not c.cubes and not c.colors)
        if not chosen:
            continue
        own = plates[plate_for(color)]
        where = (
            frozenset(v for v in plates.values() if v != own) if c.mismatched else frozenset({own})
        )
        rule = where if rule is None else rule & where
    return rule


def _forced(model: GoalModel, supply: Counter[str]) -> dict[str, int]:
    """Labels that can end on one plate only."""
    demand: dict[str, list[tuple[int, int]]] = {}
    id_place: dict[str, int] = {}
    for i, spec in enumerate(model.specs):
        if spec is None:
            continue
        for color in (c.value for c in Color):
            n = spec.required(color)
            if n:
                demand.setdefault(color, []).append((i, n))
        for items in ([spec.exact] if spec.exact else []) + [list(m) for m in spec.multi]:
            id_place.update((item, i) for item in items if is_cube_id(item))
    out: dict[str, int] = {}
    for label, color in model.colors.items():
        allowed = model.allowed.get(label)
        if allowed is not None and len(allowed) == 1:
            out[label] = next(iter(allowed))
        elif label in id_place:
            out[label] = id_place[label]
        elif len(demand.get(color, [])) == 1 and demand[color][0][1] == supply[color]:
            out[label] = demand[color][0][0]
    return {k: v for k, v in out.items() if model.places[v].kind == PlaceKind.PLATE}


def build_model(goal: Goal, world: WorldState) -> GoalModel:
    """The model of ``goal`` on ``world`` (which is not changed)."""
    ids = named_ids(goal)
    label_of = {cid: (cid if cid in ids else cube.color.value) for cid, cube in world.cubes.items()}
    colors = {label: world.color_of(cid).value for cid, label in label_of.items()}
    for cid in ids:  # a named cube the cell does not have still needs a colour
        colors.setdefault(cid, item_color(cid).value)
    keep_places: set[Location] = set()
    kept: set[str] = set()
    for c in goal.conditions:
        if isinstance(c, KeepGoal):
            keep_places.update(c.places)
            kept.update(c.cubes)
    named: set[Location] = {c.at for c in goal.conditions if isinstance(c, PlaceCondition)}
    for c in goal.conditions:
        if isinstance(c, SortedGoal):
            named.update(PLATES if c.mismatched else ())
            sel = set(c.colors) | {world.color_of(x) for x in c.cubes if x in world.cubes}
            named.update(plate_for(col) for col in (sel or set(Color)))
    places: list[Place] = []
    for plate in PLATES:
        free = goal.others == Others.FREE or plate in named
        fixed = plate in keep_places
        places.append(
            Place(PlaceKind.PLATE, plate, (), MAX_STACK_HEIGHT, free and not fixed, not fixed)
        )
    spare: list[Zone] = []
    for zone in Zone:
        if zone in named or zone in keep_places:
            fixed = zone in keep_places
            places.append(
                Place(PlaceKind.ZONE, zone, (zone,), MAX_CUBES_PER_ZONE, not fixed, not fixed)
            )
        else:
            spare.append(zone)
    buffer = None
    if spare:
        buffer = len(places)
        places.append(
            Place(PlaceKind.BUFFER, None, tuple(spare), MAX_CUBES_PER_ZONE * len(spare), True, True)
        )
    model = GoalModel(
        places=tuple(places),
        specs=tuple(
            _spec_for(goal, p.location) if p.location is not None else None for p in places
        ),
        colors=colors,
        allowed={},
        kept=frozenset(kept),
        start=(),
        held=label_of[world.held] if world.held else None,
        label_of=label_of,
        buffer=buffer,
    )
    plate_index = {p: i for i, p in enumerate(PLATES)}
    model.allowed = {
        label: _sorted_rule(goal, label, colors[label], plate_index) for label in set(colors)
    }
    model.forced = _forced(model, Counter(c.color.value for c in world.cubes.values()))
    entries: list[list] = [[] for _ in places]
    for pile in world.piles:
        if not pile.cubes:
            continue
        i = model.index_of(pile.location)
        labels = tuple(label_of[c] for c in pile.cubes)
        if places[i].kind == PlaceKind.PLATE:
            entries[i].extend(labels)
        else:
            entries[i].append(labels)
    model.start = tuple(
        tuple(e) if places[i].kind == PlaceKind.PLATE else tuple(sorted(e))
        for i, e in enumerate(entries)
    )
    return model
