"""The memory merge and the scene map file, on observations written out by hand."""

from __future__ import annotations

import json

import pytest

from langrobot.errors import PerceptionError
from langrobot.perception import (
    Observation,
    ScanResult,
    SeenCube,
    SeenPlate,
    load_scene_map,
    merge,
    save_scene_map,
    scene_map_dict,
)
from langrobot.world.effects import SkillFailure, pick, select_target, targeted_search
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Color, Location, Plate, Zone, parse_location
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState


def seen(
    color: str, where: str, height: int = 1, xy: tuple[float, float] | None = None
) -> SeenCube:
    loc: Location = parse_location(where)
    x, y = xy if xy is not None else L.center_of(loc)
    z = L.cube_center_z(loc, height - 1)
    return SeenCube(Color(color), (x, y, z), z + L.cube_size / 2, (0.0, 0.0), loc, height, 200)


def plates() -> list[SeenPlate]:
    top = L.table_top_z + L.plate_thickness
    return [SeenPlate(p, (*L.center_of(p), top), (0.0, 0.0), 7000) for p in Plate]


def memory(cubes: dict, seed: int = 0) -> WorldState:
    return WorldState.from_scene(scene_from_dict({"seed": seed, "cubes": cubes}), L)


def surface_xy(state: WorldState, cube_id: str) -> tuple[float, float]:
    return state.pile_of(cube_id).xy


def test_agreeing_observation_keeps_every_id_and_moves_piles_to_the_perceived_xy():
    mem = memory({"storage area": ["blue", "red", "green"], "center": ["red"]})
    x, y = surface_xy(mem, "red-2")
    obs = Observation(
        [
            seen("green", "storage area", 3, (1.052, 0.398)),
            seen("red", "center", 1, (x + 0.004, y)),
        ],
        plates(),
    )
    state, notes = merge(obs, mem, L)
    assert notes == []
    assert state.stack(Plate.STORAGE) == ["blue-1", "red-1", "green-1"]
    assert state.plate_pile(Plate.STORAGE).xy == (1.052, 0.398)
    assert surface_xy(state, "red-2") == (x + 0.004, y)
    assert mem.stack(Plate.STORAGE) == ["blue-1", "red-1", "green-1"]  # memory untouched


def test_a_different_top_colour_is_reported_and_the_observation_wins():
    mem = memory({"storage area": ["green", "blue"]})
    state, notes = merge(Observation([seen("red", "storage area", 2)], plates()), mem, L)
    assert notes[0] == (
        "storage area: remembered top blue-1 (blue) but saw a red cube on top of a stack of 2"
    )
    assert state.final()["storage area"] == ["green", "red"]
    assert state.stack(Plate.STORAGE)[0] == "green-1"
    assert select_target(state, "red", "storage") == state.stack(Plate.STORAGE)[1]
    assert "blue-1" in state.cubes and state.pile_of("blue-1") is None


def test_a_cube_gone_from_a_stack_reappearing_elsewhere_keeps_its_id():
    mem = memory({"red plane": ["green", "blue"], "center": ["red"]})
    x, y = surface_xy(mem, "red-1")
    obs = Observation(
        [seen("green", "red plane", 1), seen("red", "center", 1, (x, y)), seen("blue", "top", 1)],
        plates(),
    )
    state, notes = merge(obs, mem, L)
    assert state.stack(Plate.RED) == ["green-1"]
    assert state.stack(Zone.TOP) == ["blue-1"]
    assert (
        "red plane: remembered a stack of 2 (green-1, blue-1), saw a stack of 1: blue-1 not seen"
        in notes
    )
    assert any("top" in n and "taken to be blue-1" in n for n in notes)


def test_a_new_cube_on_a_remembered_stack_is_named_after_the_highest_number():
    mem = memory({"blue plane": ["red", "red"], "left": ["green"]})
    x, y = surface_xy(mem, "green-1")
    obs = Observation([seen("red", "blue plane", 3), seen("green", "left", 1, (x, y))], plates())
    state, notes = merge(obs, mem, L)
    assert state.stack(Plate.BLUE) == ["red-1", "red-2", "red-3"]
    assert any("named red-3" in n for n in notes)


def test_a_remembered_pile_that_is_not_seen_is_gone():
    mem = memory({"center": ["red", "green"]})
    green_xy = surface_xy(mem, "green-1")
    state, notes = merge(Observation([seen("green", "center", 1, green_xy)], plates()), mem, L)
    assert state.final()["center"] == ["green"]
    assert any(n.startswith("center: remembered red-1") and "not seen" in n for n in notes)
    with pytest.raises(SkillFailure, match="no red cube"):
        select_target(state, "red", "any")


def test_a_stack_taller_than_the_memory_can_explain_is_refused():
    mem = memory({"green plane": ["red"]})
    with pytest.raises(PerceptionError, match="green plane: saw a stack of 3.*1 cube"):
        merge(Observation([seen("blue", "green plane", 3)], plates()), mem, L)
    with pytest.raises(PerceptionError, match="memory has no pile there"):
        merge(Observation([seen("blue", "top", 2)], plates()), mem, L)


def test_without_memory_ids_follow_the_observation_order():
    obs = Observation(
        [
            seen("red", "red plane"),
            seen("blue", "storage area"),
            seen("red", "left", 1, (1.40, 0.45)),
            seen("red", "center", 1, (1.35, 0.0)),
        ],
        plates(),
    )
    state, notes = merge(obs, None, L)
    assert notes == []
    assert [state.stack(loc) for loc in (Plate.RED, Plate.STORAGE, Zone.LEFT, Zone.CENTER)] == [
        ["red-1"],
        ["blue-1"],
        ["red-2"],
        ["red-3"],
    ]
    # empty plates become empty piles at the perceived plate centre
    assert state.plate_pile(Plate.GREEN).cubes == []


def test_the_tool_and_the_sequence_are_kept_from_memory():
    mem = memory({"center": ["red", "green"]})
    targeted_search(mem, "red", "center")
    pick(mem)
    mem.color_order, mem.stack_index = [Color.GREEN], 0
    green_xy = surface_xy(mem, "green-1")
    state, notes = merge(Observation([seen("green", "center", 1, green_xy)], plates()), mem, L)
    assert notes == []
    assert state.held == "red-1" and state.held_from is Zone.CENTER
    assert state.color_order == [Color.GREEN]


def test_scene_map_json_form_and_file_round_trip(tmp_path):
    mem = memory({"storage area": ["blue", "red"], "center": ["green"]})
    green_xy = surface_xy(mem, "green-1")
    obs = Observation(
        [seen("red", "storage area", 2), seen("green", "center", 1, green_xy)], plates()
    )
    state, notes = merge(obs, mem, L)
    form = scene_map_dict(state, obs.plates, L)
    by_id = {e["id"]: e for e in form["scene_map"]}
    assert by_id["green-1"]["source"] == "surface" and "stack_index" not in by_id["green-1"]
    assert by_id["blue-1"] | {"position": None} == {
        "id": "blue-1",
        "color": "blue",
        "position": None,
        "location": "storage area",
        "source": "stack",
        "stack_plane": "storage area",
        "stack_index": 0,
        "exposed": False,
    }
    assert by_id["red-1"]["stack_index"] == 1 and by_id["red-1"]["exposed"]
    assert by_id["red-1"]["position"][2] == pytest.approx(L.cube_center_z(Plate.STORAGE, 1))
    assert set(form["plane_pos"]) == {"red", "green", "blue", "yellow", "storage area"}
    assert form["plane_pos"]["yellow"] == form["plane_pos"]["storage area"]
    assert form["color_pos_dict"]["red"] == [by_id["red-1"]["position"]]
    assert form["color_pos_dict"]["blue"] == []

    path = tmp_path / "maps" / "scene_map.json"
    save_scene_map(path, ScanResult(state=state, scene_map=form, discrepancies=notes, detected=6))
    data = json.loads(path.read_text())
    assert data["scene_map"] == json.loads(json.dumps(form["scene_map"]))
    back = load_scene_map(path)
    assert back.final() == state.final()
    assert back.stack(Plate.STORAGE) == state.stack(Plate.STORAGE)


def test_loading_a_bad_scene_map_says_what_is_wrong(tmp_path):
    with pytest.raises(PerceptionError, match="cannot read"):
        load_scene_map(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(PerceptionError, match="not valid JSON"):
        load_scene_map(bad)
    bad.write_text(json.dumps({"scene_map": []}))
    with pytest.raises(PerceptionError, match="no 'state'"):
        load_scene_map(bad)
    bad.write_text(
        json.dumps(
            {"state": {"cubes": {}, "piles": [{"location": "moon", "xy": [0, 0], "cubes": []}]}}
        )
    )
    with pytest.raises(PerceptionError, match="malformed"):
        load_scene_map(bad)


def test_a_cube_fallen_beside_a_plate_stack_does_not_take_the_stacks_place():
    mem = memory({"red plane": ["red", "green", "blue"]})
    cx, cy = L.center_of(Plate.RED)
    # the blue top fell next to the stack, nearer to where the memory has the pile
    obs = Observation(
        [
            seen("blue", "red plane", 1, (cx + 0.002, cy)),
            seen("green", "red plane", 2, (cx + 0.03, cy)),
        ],
        plates(),
    )
    state, notes = merge(obs, mem, L)
    piles = [p for p in state.piles if p.location == Plate.RED and p.cubes]
    assert sorted(p.cubes for p in piles) == [["blue-1"], ["red-1", "green-1"]]


def test_the_uncovered_part_of_a_cube_under_an_off_centre_top_is_not_a_new_stack():
    mem = memory({"red plane": ["red", "green", "blue"]})
    cx, cy = L.center_of(Plate.RED)
    obs = Observation(
        [
            seen("blue", "red plane", 3, (cx, cy + 0.02)),
            seen("green", "red plane", 2, (cx, cy - 0.02)),
        ],
        plates(),
    )
    state, notes = merge(obs, mem, L)
    assert [p.cubes for p in state.piles if p.location == Plate.RED and p.cubes] == [
        ["red-1", "green-1", "blue-1"]
    ]
    assert any("partly covered cube under the stack's top" in n for n in notes)
