"""Pick and place with real physics: accuracy over 30 seeded moves, stacks of six."""

from __future__ import annotations

import numpy as np

from langrobot.cell.interface import OpStatus
from langrobot.cell.scripted import move_cube, random_moves
from langrobot.cell.sim import MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Plate, Zone
from langrobot.world.scene import scene_from_dict

MIXED = scene_from_dict(
    {
        "seed": 8,
        "cubes": {
            "center": ["red", "green", "blue"],
            "right": ["blue", "red"],
            "bottom": ["green"],
            "storage area": ["red", "blue"],
        },
    }
)


def test_thirty_random_moves_end_within_5mm() -> None:
    cell = MujocoCell(MIXED)
    outcomes = random_moves(cell, 30, seed=3)
    assert len(outcomes) == 30
    for o in outcomes:
        assert o.pick.status is OpStatus.SUCCEEDED, o
        assert o.place is not None and o.place.status is OpStatus.SUCCEEDED, o
        assert o.error < 0.005, o
        assert o.slip < 0.001, o
    assert {o.dest for o in outcomes} & {p.value for p in Plate}
    assert any(o.dest not in {p.value for p in Plate} for o in outcomes)
    # every cube is still on the grid, every move is in the record
    final = cell.ground_truth_final()
    assert "off_table" not in final and "held" not in final
    assert sum(len(v) for v in final.values()) == len(MIXED.cube_specs())
    moves = cell.ground_truth_moves()
    assert len(moves) == 30
    assert [(m["cube"], m["from"], m["to"]) for m in moves] == [
        (o.cube, o.source, o.dest) for o in outcomes
    ]
    cell.close()


def _stands_still(cell: MujocoCell, seconds: float = 10.0) -> float:
    p0 = cell.cube_poses()
    cell.idle(seconds)
    p1 = cell.cube_poses()
    return max(float(np.linalg.norm(p1[k][0] - p0[k][0])) for k in p0)


def test_initial_stack_of_six_stands_still() -> None:
    scene = scene_from_dict({"seed": 0, "cubes": {"green plane": ["red", "green", "blue"] * 2}})
    with MujocoCell(scene) as cell:
        assert _stands_still(cell) < 0.002
        assert cell.ground_truth_final()["green plane"] == ["red", "green", "blue"] * 2


def test_stack_of_six_built_by_the_arm_stands_still() -> None:
    scene = scene_from_dict(
        {"seed": 2, "cubes": {"center": ["red", "green", "blue"], "left": ["blue", "green", "red"]}}
    )
    with MujocoCell(scene) as cell:
        order = ["red-1", "green-1", "blue-1", "blue-2", "green-2", "red-2"]
        for cid in order:
            o = move_cube(cell, cid, Plate.STORAGE)
            assert o.error < 0.005, o
        assert cell.cube_locations()[Plate.STORAGE] == order
        assert cell.go_home().run().status is OpStatus.SUCCEEDED
        assert _stands_still(cell) < 0.002


def test_sort_default_scene_onto_colour_plates() -> None:
    from langrobot.world.locations import Color, plate_for
    from langrobot.world.scene import DEFAULT_SCENE

    with MujocoCell(DEFAULT_SCENE) as cell:
        for cid, color in cell.cube_colors().items():
            o = move_cube(cell, cid, plate_for(Color(color)))
            assert o.error < 0.005, o
        assert cell.go_home().run().status is OpStatus.SUCCEEDED
        final = cell.ground_truth_final()
        assert final["red plane"] == ["red", "red"]
        assert final["green plane"] == ["green", "green"]
        assert final["blue plane"] == ["blue", "blue"]
        assert all(final[z] == [] for z in ("left", "right", "top", "bottom", "center"))
        assert len(cell.ground_truth_moves()) == 6


def test_off_centre_pick_keeps_the_offset() -> None:
    """A pick 8 mm off the cube's centre still grips; the cube keeps that offset on the cup."""
    with MujocoCell(MIXED) as cell:
        p, _ = cell.cube_poses()["green-2"]
        assert (
            cell.pick(float(p[0]) + 0.008, float(p[1]) - 0.008).run().status is OpStatus.SUCCEEDED
        )
        x, y = L.center_of(Zone.TOP)
        assert cell.place(x, y, L.table_top_z).run().status is OpStatus.SUCCEEDED
        q, _ = cell.cube_poses()["green-2"]
        np.testing.assert_allclose(q[:2], [x - 0.008, y + 0.008], atol=0.001)
