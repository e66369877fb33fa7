"""What each skill does to the world state, for every value the registry allows."""

from __future__ import annotations

import math

import pytest
from world_helpers import hand_state, state_of

from langrobot.plans.registry import load_registry
from langrobot.world.effects import (
    SEARCH_ORDER,
    FailureReason,
    SearchZone,
    SkillFailure,
    apply_step,
    pick,
    place,
    resolve_destination,
    search_locations,
    select_target,
    stacking_advance,
    stacking_init,
    targeted_search,
)
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for
from langrobot.world.placement import MIN_CLEARANCE
from langrobot.world.state import Pile, WorldState

REGISTRY = load_registry()
ZONES = REGISTRY.skill("TargetedSearch").params["zone"].allowed_values
TARGETS = REGISTRY.skill("PlaceCube").params["target_loc"].allowed_values

# a red cube exposed everywhere: one per zone, a red top on every plate stack
EVERYWHERE = {
    "red plane": ["green", "red"],
    "green plane": ["blue", "red"],
    "blue plane": ["red"],
    "storage area": ["green", "green", "red"],
    "left": ["red"],
    "right": ["red"],
    "top": ["red"],
    "bottom": ["red"],
    "center": ["red", "blue"],
}


@pytest.mark.parametrize("zone", ZONES)
def test_search_selects_an_exposed_cube_of_the_colour_in_every_zone(zone):
    state = state_of(EVERYWHERE, seed=3)
    cube = targeted_search(state, "red", zone)
    assert state.selected == cube
    assert state.color_of(cube) is Color.RED
    pile = state.pile_of(cube)
    assert pile.top == cube
    assert pile.location in search_locations(SearchZone(zone))
    # the documented rule: the first location of SEARCH_ORDER that has one
    holders = {p.location for c, p in state.exposed() if state.color_of(c) is Color.RED}
    allowed = [
        loc for loc in SEARCH_ORDER if loc in holders and loc in search_locations(SearchZone(zone))
    ]
    assert pile.location == allowed[0]


def test_search_zone_coverage():
    assert set(search_locations(SearchZone.ANY)) == set(Zone)
    assert set(search_locations(SearchZone.STACK)) == set(COLOR_PLATES)
    assert search_locations(SearchZone.STORAGE) == (Plate.STORAGE,)
    for z in Zone:
        assert search_locations(SearchZone(z.value)) == (z,)
    for p in Plate:  # langrobot's addition: a plate name is the top of that plate
        assert search_locations(SearchZone(p.value)) == (p,)
    assert set(search_locations(None)) == set(Zone)


def test_a_plate_search_takes_that_plates_top_even_when_an_earlier_plate_matches():
    # green tops both the green and the blue plate: 'stack' always takes the green plate's,
    # 'blue plane' names the other one
    state = state_of({"green plane": ["green"], "blue plane": ["red", "green"]})
    assert state.location_of(select_target(state, "green", "stack")) is Plate.GREEN
    cube = select_target(state, "green", "blue plane")
    assert state.location_of(cube) is Plate.BLUE and state.stack(Plate.BLUE)[-1] == cube
    with pytest.raises(SkillFailure, match="no red cube is exposed in red plane"):
        select_target(state, "red", "red plane")


@pytest.mark.parametrize("zone", list(Zone))
def test_a_zone_destination_is_a_seeded_free_spot_in_that_zone(zone):
    def run() -> list[tuple[float, float]]:
        state = state_of({"storage area": ["red", "green", "blue"]}, seed=4)
        spots = []
        for _ in range(3):
            targeted_search(state, None, "storage area")
            pick(state)
            dest = place(state, zone.value)
            assert dest.location is zone and dest.level == 0
            spots.append(dest.xy)
        assert [m.destination for m in state.moves] == [zone] * 3
        return spots

    first = run()
    assert run() == first  # the same seed gives the same spots
    for i, a in enumerate(first):
        for b in first[i + 1 :]:
            assert math.dist(a, b) >= MIN_CLEARANCE


def test_a_zone_destination_draws_from_the_same_counter_as_random():
    state = state_of({"storage area": ["red", "green"]}, seed=9)
    targeted_search(state, None, "storage")
    pick(state)
    place(state, "random")
    assert state.random_placements == 1
    targeted_search(state, None, "storage")
    pick(state)
    place(state, "left")
    assert state.random_placements == 2


def test_a_full_zone_refuses_the_placement_and_keeps_the_state():
    state = state_of({"storage area": ["red"]}, seed=1)
    # occupy the left zone with a grid of stand-in piles closer together than the clearance
    x0, x1, y0, y1 = state.layout.bounds_of(Zone.LEFT)
    grid = [(x0 + i * (x1 - x0) / 8, y0 + j * (y1 - y0) / 8) for i in range(9) for j in range(9)]
    targeted_search(state, None, "storage")
    held = pick(state)
    state.piles += [Pile(Zone.LEFT, xy, ["stand-in"]) for xy in grid]
    piles = [(p.location, p.xy, list(p.cubes)) for p in state.piles]
    with pytest.raises(SkillFailure, match="no free spot is left in the left zone") as err:
        place(state, "left")
    assert err.value.reason is FailureReason.PLACE_INVALID
    assert state.held == held and state.moves == [] and state.random_placements == 0
    assert [(p.location, p.xy, list(p.cubes)) for p in state.piles] == piles
    assert place(state, "right").location is Zone.RIGHT  # another zone still has room


def test_selection_prefers_the_search_order_over_distance():
    # the red cube in left is nearer to the base than the one in center; center comes first
    state = hand_state([("left", (1.30, 0.45), ["red-1"]), ("center", (1.60, 0.0), ["red-2"])])
    assert math.hypot(1.30, 0.45) < 1.60
    assert select_target(state, "red", "any") == "red-2"


def test_selection_within_a_location_takes_the_nearest_to_the_base_then_the_lowest_id():
    state = hand_state(
        [
            ("center", (1.55, 0.05), ["red-3"]),
            ("center", (1.35, 0.10), ["red-9"]),
            ("center", (1.35, -0.10), ["red-4"]),  # same distance as red-9
        ]
    )
    assert select_target(state, "red", "center") == "red-4"
    state.piles[2].cubes = []
    state.piles.pop(2)
    assert select_target(state, "red", "center") == "red-9"


def test_without_colour_the_search_takes_any_colour_or_the_sequence_colour(default_state):
    first = select_target(default_state, None, "any")
    assert default_state.location_of(first) is Zone.CENTER
    stacking_init(default_state, ["blue", "green"], "storage area")
    assert default_state.color_of(select_target(default_state, None, "right")) is Color.BLUE
    stacking_advance(default_state)
    assert default_state.color_of(select_target(default_state, None, "right")) is Color.GREEN


def test_pick_lifts_the_selected_top_and_remembers_where_from():
    state = state_of({"storage area": ["blue", "red"], "center": ["green"]})
    cube = targeted_search(state, "red", "storage")
    assert pick(state) == cube
    assert state.held == cube and state.held_from is Plate.STORAGE and state.selected is None
    assert state.location_of(cube) is None
    assert [state.color_of(c) for c in state.stack(Plate.STORAGE)] == [Color.BLUE]
    # the plate keeps its (now shorter) pile; an emptied surface pile disappears
    state.held = None
    n_piles = len(state.piles)
    targeted_search(state, "green", "center")
    pick(state)
    assert len(state.piles) == n_piles - 1
    assert state.plate_pile(Plate.STORAGE) is not None


def _hold(state: WorldState, color: str, zone: str) -> str:
    targeted_search(state, color, zone)
    return pick(state)


@pytest.mark.parametrize("target", TARGETS)
def test_place_puts_the_held_cube_where_the_target_says(target):
    state = state_of(
        {
            "red plane": ["red"],
            "storage area": ["blue", "green"],
            "center": ["blue", "green"],
            "left": ["red"],
        },
        seed=5,
    )
    held = _hold(state, "green", "center")
    before = {loc: list(state.stack(loc)) for loc in (*Plate, *Zone)}
    occupied = state.occupied_xy()
    dest = resolve_destination(state, target)
    placed = place(state, target)
    assert placed == dest
    assert state.held is None and state.location_of(held) == dest.location
    pile = state.pile_of(held)
    assert pile.top == held and pile.cubes.index(held) == dest.level
    if target in {p.value for p in Plate}:
        assert dest.location is Plate(target)
        assert state.stack(Plate(target)) == before[Plate(target)] + [held]
    elif target == "sort_planes":
        assert dest.location is plate_for(Color.GREEN)
        assert state.stack(Plate.GREEN) == before[Plate.GREEN] + [held]
    elif target.endswith(" cube"):
        color = Color(target.split()[0])
        assert dest.on_cube is not None and state.color_of(dest.on_cube) is color
        assert pile.cubes[-2] == dest.on_cube and dest.level == len(pile.cubes) - 1
    else:
        assert target == "random" or target in {z.value for z in Zone}
        assert isinstance(dest.location, Zone) and dest.level == 0
        if target != "random":
            assert dest.location is Zone(target)  # a free spot in that very zone
        assert all(math.dist(dest.xy, xy) >= MIN_CLEARANCE for xy in occupied)
        x0, x1, y0, y1 = state.layout.bounds_of(dest.location)
        assert x0 < dest.xy[0] < x1 and y0 < dest.xy[1] < y1
    src = Zone.CENTER
    if dest.location != src:
        assert state.moves[-1].to_dict() == {
            "cube": held,
            "color": "green",
            "from": "center",
            "to": dest.location.value,
        }
    else:
        assert state.moves == []


def test_colour_cube_stacks_on_the_exposed_cube_chosen_by_the_selection_rule():
    state = state_of({"red plane": ["blue"], "left": ["blue"], "center": ["blue", "green"]}, seed=2)
    _hold(state, "green", "center")
    dest = place(state, "blue cube")
    assert dest.location is Zone.CENTER  # center comes first in SEARCH_ORDER
    blue_center = [c for c in state.stack(Zone.CENTER) if state.color_of(c) is Color.BLUE]
    assert dest.on_cube in blue_center


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_random_placements_are_seeded_and_never_overlap(seed):
    def run() -> list[tuple[float, float]]:
        state = state_of(
            {"storage area": ["red", "green", "blue", "red", "green", "blue"]}, seed=seed
        )
        spots = []
        for _ in range(6):
            targeted_search(state, None, "storage")
            pick(state)
            spots.append(place(state, "random").xy)
        return spots

    first = run()
    assert run() == first
    for i, a in enumerate(first):
        for b in first[i + 1 :]:
            assert math.dist(a, b) >= MIN_CLEARANCE


def test_random_spots_differ_between_seeds():
    spots = set()
    for seed in range(4):
        state = state_of({"center": ["red"]}, seed=seed)
        _hold(state, "red", "center")
        spots.add(resolve_destination(state, "random").xy)
    assert len(spots) == 4


def test_stacking_init_place_without_target_uses_the_sequence_target(default_state):
    apply_step(
        default_state,
        {
            "behaviour": "StackingInit",
            "stack_color_order": ["blue", "red"],
            "target_loc": "storage area",
        },
    )
    assert default_state.color_order == [Color.BLUE, Color.RED] and default_state.stack_index == 0
    apply_step(default_state, {"behaviour": "TargetedSearch"})
    apply_step(default_state, {"behaviour": "PickUpCube"})
    dest = apply_step(default_state, {"behaviour": "PlaceCube"})
    assert dest.location is Plate.STORAGE
    apply_step(default_state, {"behaviour": "StackingAdvance"})
    assert default_state.stack_index == 1
    apply_step(default_state, {"behaviour": "TargetedSearch"})
    apply_step(default_state, {"behaviour": "PickUpCube"})
    apply_step(default_state, {"behaviour": "PlaceCube"})
    assert default_state.final()["storage area"] == ["blue", "red"]


def test_scan_clears_the_selection(default_state):
    targeted_search(default_state, "red", "center")
    apply_step(default_state, {"behaviour": "ScanSearchArea"})
    assert default_state.selected is None


def test_state_json_round_trip_keeps_piles_and_the_tool():
    state = state_of(EVERYWHERE, seed=9)
    _hold(state, "red", "storage")
    back = WorldState.from_dict(state.to_dict())
    assert back.final() == state.final()
    assert back.held == state.held and back.held_from == state.held_from
    assert [p.xy for p in back.piles if p.cubes] == [p.xy for p in state.piles if p.cubes]


def test_copy_is_independent(default_state):
    twin = default_state.copy()
    _hold(twin, "red", "center")
    assert default_state.held is None
    assert len(default_state.stack(Zone.CENTER)) == 4 and len(twin.stack(Zone.CENTER)) == 3
