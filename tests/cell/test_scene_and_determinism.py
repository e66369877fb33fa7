"""Seeded scenes: same seed -> identical simulation; other seeds -> other, valid scenes."""

from __future__ import annotations

import numpy as np

from langrobot.cell.scripted import move_cube
from langrobot.cell.sim import MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import Plate, Zone
from langrobot.world.placement import MIN_CLEARANCE
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict

BUSY = scene_from_dict(
    {
        "seed": 4,
        "cubes": {
            "center": ["red", "green", "blue", "red"],
            "left": ["blue", "green"],
            "top": ["red"],
            "blue plane": ["green", "red", "blue"],
        },
    }
)


def _poses(cell: MujocoCell) -> np.ndarray:
    return np.array([np.concatenate(v) for _, v in sorted(cell.cube_poses().items())])


def test_same_seed_identical_after_reset_and_after_pick_place() -> None:
    a = MujocoCell(BUSY)
    b = MujocoCell(BUSY)
    assert np.array_equal(_poses(a), _poses(b))
    for c in (a, b):
        move_cube(c, "blue-3", Plate.RED)
    assert a.time() == b.time()
    assert np.array_equal(_poses(a), _poses(b))
    assert np.array_equal(a.data.qpos, b.data.qpos)
    # reset on the same object reproduces the fresh start, and the same run again
    p_after = _poses(a)
    a.reset(BUSY)
    assert np.array_equal(_poses(a), _poses(MujocoCell(BUSY)))
    move_cube(a, "blue-3", Plate.RED)
    assert np.array_equal(_poses(a), p_after)
    a.close()
    b.close()


def test_reset_to_another_scene_rebuilds() -> None:
    c = MujocoCell(DEFAULT_SCENE)
    c.reset(BUSY)
    assert len(c.cube_poses()) == len(BUSY.cube_specs())
    assert np.array_equal(_poses(c), _poses(MujocoCell(BUSY)))
    c.reset(DEFAULT_SCENE)
    assert c.ground_truth_final()["center"].__len__() == 4
    c.close()


def _check_valid(cell: MujocoCell) -> None:
    specs = {s.id: s for s in cell.scene.cube_specs()}
    poses = cell.cube_poses()
    surface = []
    for cid, (pos, quat) in poses.items():
        spec = specs[cid]
        assert L.location_at(float(pos[0]), float(pos[1])) == spec.location
        if isinstance(spec.location, Zone):
            xmin, xmax, ymin, ymax = L.bounds_of(spec.location)
            h = L.cube_size / 2
            assert xmin + h < pos[0] < xmax - h and ymin + h < pos[1] < ymax - h
            assert abs(pos[2] - L.cube_center_z(spec.location, 0)) < 1e-3
            surface.append(pos[:2])
        else:
            assert abs(pos[2] - L.cube_center_z(spec.location, spec.level)) < 2e-3
            np.testing.assert_allclose(pos[:2], L.center_of(spec.location), atol=1e-3)
        assert abs(abs(quat[0]) - 1.0) < 1e-4  # upright, unrotated
    for i in range(len(surface)):
        for j in range(i + 1, len(surface)):
            assert np.linalg.norm(surface[i] - surface[j]) >= MIN_CLEARANCE - 1e-3
    assert cell.ground_truth_moves() == []


def test_different_seeds_different_but_valid_scenes() -> None:
    cell = MujocoCell(BUSY)
    seen = []
    for seed in (0, 1, 2, 3, 17):
        cell.reset(BUSY.with_seed(seed))
        _check_valid(cell)
        seen.append(_poses(cell))
        final = cell.ground_truth_final()
        assert final["blue plane"] == ["green", "red", "blue"]
        assert sorted(final["center"]) == ["blue", "green", "red", "red"]
    for i in range(len(seen)):
        for j in range(i + 1, len(seen)):
            assert not np.allclose(seen[i], seen[j])
    cell.close()


def test_sensing_and_capturing_do_not_perturb_the_simulation() -> None:
    quiet = MujocoCell(BUSY)
    busy = MujocoCell(BUSY, render_size=(160, 160))
    for c, look in ((quiet, False), (busy, True)):
        pos, _ = c.cube_poses()["blue-3"]
        op = c.pick(float(pos[0]), float(pos[1]))
        while not op.advance(0.05).done:
            if look:
                c.capture()
                c.proximity()
                c.holding()
                c.ground_truth_final()
    assert quiet.time() == busy.time()
    assert np.array_equal(_poses(quiet), _poses(busy))
    quiet.close()
    busy.close()
