"""The steps of ground truth by support, each on given poses (no simulation needed)."""

from __future__ import annotations

import numpy as np
import pytest

from langrobot.cell.support import Chains, one_pile, plate_stack, rest_of
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Plate, Zone

S = L.cube_size
ON_PLATE = L.table_top_z + L.plate_thickness + S / 2
ON_TABLE = L.table_top_z + S / 2


def at(x: float, y: float, z: float) -> np.ndarray:
    return np.array([x, y, z])


def rest(pos: dict[str, np.ndarray], cid: str, tilt: dict[str, float] | None = None):
    tilt = tilt or {}
    return rest_of(cid, list(pos), pos, {c: tilt.get(c, 0.0) for c in pos}, L)


def test_what_one_cube_rests_on():
    px, py = L.center_of(Plate.RED)
    zx, zy = L.center_of(Zone.CENTER)
    pos = {
        "on-plate": at(px, py, ON_PLATE),
        "on-cube": at(px + 0.01, py, ON_PLATE + S),
        "in-zone": at(zx, zy, ON_TABLE),
        "floor": at(zx, zy, L.table_top_z - 0.1),
        "air": at(zx + 0.1, zy, ON_TABLE + 0.05),
    }
    assert rest(pos, "on-plate") == ("location", "red plane")
    assert rest(pos, "on-cube") == ("cube", "on-plate")
    assert rest(pos, "in-zone") == ("location", "center")
    assert rest(pos, "floor") == ("loose", "on the floor")
    kind, why = rest(pos, "air")
    assert kind == "loose" and "leaning or bridged" in why
    assert rest(pos, "in-zone", tilt={"in-zone": 30.0}) == ("loose", "tilted 30 deg")


def test_a_cube_on_the_table_inside_a_plates_cell_is_beside_the_plate():
    px, py = L.center_of(Plate.BLUE)
    corner = L.plate_size / 2 + 0.01  # inside the plate's grid cell, outside its footprint
    pos = {"c": at(px + corner, py + corner, ON_TABLE)}
    assert L.location_at(px + corner, py + corner) is Plate.BLUE
    assert rest(pos, "c") == ("loose", "on the table beside the blue plane")


def test_chains_find_their_bottom_and_levels_and_a_loop_has_none():
    chains = Chains(base={"a": "red plane"}, below={"b": "a", "c": "b", "x": "y", "y": "x"})
    assert [chains.root(c) for c in "abc"] == ["a", "a", "a"]
    assert [chains.level(c) for c in "abc"] == [0, 1, 2]
    assert chains.root("x") is None and chains.root("y") is None


def test_two_cubes_on_one_keep_the_first_and_the_rest_of_the_other_chain_is_beside():
    chains = Chains(base={"a": "center"}, below={"b": "a", "c": "a", "d": "c"})
    kept, loose = one_pile("a", ["a", "b", "c", "d"], chains)
    assert kept == ["a", "b"]
    assert loose == {"c": "beside the stack on a", "d": "beside the stack on c"}


@pytest.mark.parametrize(("b_offset", "nearest"), [(0.0, "b"), (0.06, "a")])
def test_a_plate_keeps_its_tallest_pile_and_the_nearest_on_a_tie(b_offset, nearest):
    cx, cy = L.center_of(Plate.GREEN)
    pos = {"a": at(cx + 0.04, cy, ON_PLATE), "b": at(cx + b_offset, cy, ON_PLATE)}
    tall = {"a": ["a", "a2"], "b": ["b"]}
    stack, loose = plate_stack(Plate.GREEN, ["b", "a"], tall, pos, L)
    assert stack == ["a", "a2"] and loose == {"b": "on the green plane beside its stack"}
    tie = {"a": ["a"], "b": ["b"]}
    stack, loose = plate_stack(Plate.GREEN, ["a", "b"], tie, pos, L)
    assert stack == [nearest] and set(loose) == {"a", "b"} - {nearest}
