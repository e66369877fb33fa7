"""Scene files, the grid layout and seeded placement."""

from __future__ import annotations

import json

import pytest

from langrobot.errors import SceneError
from langrobot.world.layout import DEFAULT_LAYOUT, GRID
from langrobot.world.locations import ALL_LOCATIONS, Color, Plate, Zone, parse_location
from langrobot.world.placement import MIN_CLEARANCE, initial_positions
from langrobot.world.scene import DEFAULT_SCENE, load_scene, scene_from_dict


def test_default_scene_is_the_thesis_scene_with_stable_ids():
    ids = [(c.id, c.location.value) for c in DEFAULT_SCENE.cube_specs()]
    assert ids == [
        ("red-1", "center"),
        ("red-2", "center"),
        ("green-1", "center"),
        ("blue-1", "center"),
        ("green-2", "right"),
        ("blue-2", "right"),
    ]


def test_scene_file_yaml_and_json_agree(tmp_path):
    data = {"seed": 7, "cubes": {"centre": ["red", "g"], "storage plane": ["blue", "red"]}}
    (tmp_path / "s.json").write_text(json.dumps(data))
    (tmp_path / "s.yaml").write_text(
        "seed: 7\ncubes:\n  centre: [red, g]\n  storage plane: [blue, red]\n"
    )
    a, b = load_scene(tmp_path / "s.json"), load_scene(tmp_path / "s.yaml")
    assert a == b
    assert a.cubes[Zone.CENTER] == (Color.RED, Color.GREEN)
    assert a.cubes[Plate.STORAGE] == (Color.BLUE, Color.RED)


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        ({"cubes": {"kitchen": ["red"]}}, "unknown location 'kitchen'; allowed: 'red plane'"),
        (
            {"cubes": {"left": ["purple"]}},
            "unknown cube colour 'purple'; allowed: 'red', 'green' or 'blue'",
        ),
        ({"seed": -1}, "non-negative integer"),
        ({"cubes": {"left": ["red"] * 7}}, "holds at most 6"),
        ({"cubes": {"red plane": ["red"] * 7}}, "holds at most 6"),
        ({"colour": 1}, "unknown scene key"),
    ],
)
def test_bad_scene_files_say_what_is_allowed(data, needle):
    with pytest.raises(SceneError) as exc:
        scene_from_dict(data)
    assert needle in str(exc.value)


def test_layout_maps_every_cell_centre_back_to_its_location():
    for loc in ALL_LOCATIONS:
        x, y = DEFAULT_LAYOUT.center_of(loc)
        assert DEFAULT_LAYOUT.location_at(x, y) == loc
    # image orientation: far row is +x, left column is +y
    assert DEFAULT_LAYOUT.center_of(Plate.RED)[0] > DEFAULT_LAYOUT.center_of(Plate.STORAGE)[0]
    assert DEFAULT_LAYOUT.center_of(Zone.LEFT)[1] > DEFAULT_LAYOUT.center_of(Zone.RIGHT)[1]
    assert DEFAULT_LAYOUT.location_at(0.0, 0.0) is None
    assert len(set(GRID.values())) == 9


def test_synonyms_resolve():
    assert parse_location("Yellow Plate") == Plate.STORAGE
    assert parse_location("storage") == Plate.STORAGE
    assert parse_location("center zone") == Zone.CENTER
    assert parse_location("green stack") == Plate.GREEN


@pytest.mark.parametrize("seed", range(20))
def test_seeded_positions_are_reproducible_inside_zones_and_apart(seed):
    scene = scene_from_dict(
        {"seed": seed, "cubes": {"center": ["red"] * 4, "left": ["blue"] * 6, "top": ["green"]}}
    )
    a, b = initial_positions(scene, DEFAULT_LAYOUT), initial_positions(scene, DEFAULT_LAYOUT)
    assert a == b
    for spec in scene.cube_specs():
        xmin, xmax, ymin, ymax = DEFAULT_LAYOUT.bounds_of(spec.location)
        x, y = a[spec.id]
        assert xmin < x < xmax and ymin < y < ymax
    pts = list(a.values())
    for i, p in enumerate(pts):
        for q in pts[i + 1 :]:
            assert (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 >= MIN_CLEARANCE**2 - 1e-9


def test_different_seeds_give_different_positions():
    a = initial_positions(DEFAULT_SCENE.with_seed(1), DEFAULT_LAYOUT)
    b = initial_positions(DEFAULT_SCENE.with_seed(2), DEFAULT_LAYOUT)
    assert a != b
