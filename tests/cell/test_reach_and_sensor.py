"""The arm reaches every zone and plate corner; the proximity sensor matches the geometry."""

from __future__ import annotations

import numpy as np
import pytest

from langrobot.cell.interface import OpStatus
from langrobot.cell.sim import MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import ALL_LOCATIONS, Plate
from langrobot.world.scene import SceneSpec


@pytest.fixture(scope="module")
def empty() -> MujocoCell:
    c = MujocoCell(SceneSpec(seed=0, cubes={}))
    yield c
    c.close()


def _corners(loc) -> list[tuple[float, float]]:
    """Corners of a plate (5 mm inside its edge) or of the area where cube centres may lie."""
    cx, cy = L.center_of(loc)
    h = L.plate_size / 2 - 0.005 if isinstance(loc, Plate) else L.cell_size / 2 - L.surface_margin()
    return [(cx + sx * h, cy + sy * h) for sx in (-1, 1) for sy in (-1, 1)]


@pytest.mark.parametrize("loc", ALL_LOCATIONS, ids=lambda loc: loc.value)
def test_reach_corners_at_travel_and_place_height(empty: MujocoCell, loc) -> None:
    surface = L.support_z(loc)
    for x, y in _corners(loc):
        for z in (empty.travel_z, surface + L.cube_size + 0.003):
            res = empty.move_tool(x, y, z).run()
            assert res.status is OpStatus.SUCCEEDED, res
            p, r = empty.tool_site_pose()
            np.testing.assert_allclose(p, [x, y, z], atol=1e-4)
            np.testing.assert_allclose(r[:, 2], [0, 0, -1], atol=1e-4)
            reading = empty.proximity()
            assert reading is not None and abs(reading - (z - surface)) < 0.001


def test_proximity_over_a_cube_and_out_of_range(empty: MujocoCell) -> None:
    from langrobot.world.scene import scene_from_dict

    scene = scene_from_dict({"seed": 1, "cubes": {"red plane": ["red", "blue"]}})
    with MujocoCell(scene) as cell:
        x, y = L.center_of(Plate.RED)
        top = L.cube_center_z(Plate.RED, 1) + L.cube_size / 2
        for z in (cell.travel_z, top + 0.05, top + 0.004):
            assert cell.move_tool(x, y, z).run().status is OpStatus.SUCCEEDED
            assert abs(cell.proximity() - (z - top)) < 0.001
        # pointing at the floor from high above: beyond the sensor's 1 m range
        assert cell.move_tool(0.3, -1.3, 1.45).run().status is OpStatus.SUCCEEDED
        assert cell.proximity() is None


def test_arm_follows_the_planned_trajectory(empty: MujocoCell) -> None:
    op = empty.move_tool(2.0, 0.55, 0.5)
    worst = 0.0
    while not op.advance(0.02).done:
        worst = max(worst, float(np.abs(empty.joint_positions() - empty.commanded_q()).max()))
    assert worst < 1e-4
