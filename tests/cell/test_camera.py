"""Overhead camera: orientation, intrinsics, depth, pixel <-> world."""

from __future__ import annotations

import numpy as np

from langrobot.cell.sim import MujocoCell
from langrobot.world.layout import DEFAULT_LAYOUT as L
from langrobot.world.locations import ALL_LOCATIONS, Plate
from langrobot.world.scene import DEFAULT_SCENE


def test_frame_shapes_and_types(cell: MujocoCell) -> None:
    cell.reset(DEFAULT_SCENE)
    f = cell.capture()
    w, h = cell.render_size
    assert f.rgb.shape == (h, w, 3) and f.rgb.dtype == np.uint8
    assert f.depth.shape == (h, w) and f.depth.dtype == np.float32
    np.testing.assert_allclose(f.cam_rot @ f.cam_rot.T, np.eye(3), atol=1e-9)


def test_image_top_is_far_side_and_left_is_plus_y(cell: MujocoCell) -> None:
    cell.reset(DEFAULT_SCENE)
    f = cell.capture()
    u, v, _ = f.world_to_pixel(np.array([L.grid_center[0] + 0.4, L.grid_center[1], L.table_top_z]))
    assert v < f.cy - 50 and abs(u - f.cx) < 1  # +x is up in the image
    u, v, _ = f.world_to_pixel(np.array([L.grid_center[0], L.grid_center[1] + 0.4, L.table_top_z]))
    assert u < f.cx - 50 and abs(v - f.cy) < 1  # +y is left
    # the red plate (far, left) appears reddish in the top-left quadrant
    x, y = L.center_of(Plate.RED)
    u, v, _ = f.world_to_pixel(np.array([x, y, L.table_top_z]))
    assert u < f.cx and v < f.cy
    r, g, b = (int(c) for c in f.rgb[round(v), round(u)])
    assert r > g + 40 and r > b + 40


def test_whole_grid_in_view(cell: MujocoCell) -> None:
    cell.reset(DEFAULT_SCENE)
    f = cell.capture()
    h, w = f.depth.shape
    for loc in ALL_LOCATIONS:
        xmin, xmax, ymin, ymax = L.bounds_of(loc)
        for x in (xmin, xmax):
            for y in (ymin, ymax):
                u, v, _ = f.world_to_pixel(np.array([x, y, L.table_top_z]))
                assert 0 <= u < w and 0 <= v < h


def test_depth_and_pixel_to_world_hit_cube_tops(cell: MujocoCell) -> None:
    cell.reset(DEFAULT_SCENE)
    f = cell.capture()
    for pos, _quat in cell.cube_poses().values():
        top = pos + np.array([0.0, 0.0, L.cube_size / 2])
        u, v, d = f.world_to_pixel(top)
        measured = float(f.depth[round(v), round(u)])
        assert abs(measured - d) < 2e-3
        back = f.pixel_to_world(round(u), round(v), measured)
        assert np.linalg.norm(back[:2] - top[:2]) < 0.004
        assert abs(back[2] - top[2]) < 2e-3
    # bare table
    u, v, _ = f.world_to_pixel(np.array([*L.center_of(ALL_LOCATIONS[4]), L.table_top_z]))
    p = f.pixel_to_world(round(u), round(v), float(f.depth[round(v), round(u)]))
    assert abs(p[2] - L.table_top_z) < 2e-3


def test_point_cloud_matches_pixel_to_world(cell: MujocoCell) -> None:
    cell.reset(DEFAULT_SCENE)
    f = cell.capture()
    pc = f.point_cloud()
    for u, v in ((0, 0), (100, 300), (479, 479)):
        np.testing.assert_allclose(
            pc[v, u], f.pixel_to_world(u, v, float(f.depth[v, u])), atol=1e-9
        )


def test_arm_at_home_is_out_of_view(cell: MujocoCell) -> None:
    cell.reset(DEFAULT_SCENE)
    f = cell.capture()
    # nothing in the image is higher than the top of a cube: the arm is not seen
    assert float(f.point_cloud()[..., 2].max()) < L.table_top_z + L.cube_size + 0.002


def test_default_cell_builds_from_other_scene() -> None:
    from langrobot.world.scene import scene_from_dict

    s = scene_from_dict({"seed": 3, "cubes": {"storage area": ["blue", "red"], "left": ["green"]}})
    with MujocoCell(s, render_size=(320, 240)) as c:
        f = c.capture()
        assert f.rgb.shape == (240, 320, 3)
        assert c.ground_truth_final()["storage area"] == ["blue", "red"]


def test_the_start_up_check_renderer_serves_the_captures_of_its_thread() -> None:
    import threading

    c = MujocoCell(DEFAULT_SCENE)
    try:
        c.check_rendering()
        opened = c._renderer
        assert opened is not None
        here = c.capture()
        assert c._renderer is opened  # no second OpenGL context
        frames = []
        worker = threading.Thread(target=lambda: frames.append(c.capture()))
        worker.start()
        worker.join()
        # a capture from another thread gets a renderer of its own, the same picture
        assert c._renderer is not opened
        assert np.array_equal(frames[0].rgb, here.rgb)
        assert np.array_equal(frames[0].depth, here.depth)
    finally:
        c.close()
