"""Recordings (MP4 through imageio-ffmpeg, GIF through Pillow) and camera frames for dashboards,
on the real MuJoCo cell and a real embedded Redis."""

from __future__ import annotations

import io
import math

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image
from web_support import delete_prefix, open_conn

from langrobot.bus.frames import FrameFeed, WatchedExecutor, camera_frame, watch_camera
from langrobot.cell.views import CellViews
from langrobot.record import RunRecord
from langrobot.web.recording import (
    Recorder,
    RecordingError,
    RecordingExecutor,
    overlay,
    running_step,
)

SHORT_PLAN = {
    "children": [
        {"behaviour": "TargetedSearch", "target_color": "blue", "zone": "right"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "blue plane"},
    ]
}


@pytest.fixture
def views(cell):
    v = CellViews(cell)
    yield v
    v.close()


def expected_frames(record: dict, fps: float) -> int:
    return math.floor(record["execution"]["sim_seconds"] * fps + 1e-6) + 1


def test_mp4_recording_has_one_frame_per_tenth_of_simulated_second(make_executor, views, tmp_path):
    ex = make_executor()
    out = tmp_path / "run.mp4"
    record = RecordingExecutor(ex, views, path=out, fps=10).execute(SHORT_PLAN)
    assert record["status"] == "succeeded"
    RunRecord.from_json(record)  # the typed record knows the field
    rec = record["recording"]
    assert rec["format"] == "mp4" and rec["file"] == str(out)
    assert rec["frames"] == expected_frames(record, 10) > 20
    frames = iio.imread(out, index=None, plugin="pyav") if _has_pyav() else _ffmpeg_frames(out)
    assert len(frames) == rec["frames"]
    assert frames[0].shape == (240, 320, 3)
    change = max(abs(f.astype(int) - frames[0].astype(int)).mean() for f in frames)
    assert change > 2  # the arm moved through the picture


def test_gif_recording_decodes_and_lasts_the_simulated_time(make_executor, views, tmp_path):
    ex = make_executor()
    out = tmp_path / "run.gif"
    record = RecordingExecutor(ex, views, path=out, fps=5).execute(SHORT_PLAN)
    rec = record["recording"]
    assert rec["frames"] == expected_frames(record, 5)
    with Image.open(out) as im:
        total = 0
        for i in range(im.n_frames):
            im.seek(i)
            total += im.info["duration"]
            im.convert("RGB")
        assert 1 < im.n_frames <= rec["frames"]  # repeated frames are merged ...
    assert total == rec["frames"] * 200  # ... into longer ones


def test_a_rejected_plan_leaves_no_recording(make_executor, views, tmp_path):
    ex = make_executor()
    out = tmp_path / "nothing.mp4"
    record = RecordingExecutor(ex, views, path=out).execute({"warning": "no"})
    assert record["status"] == "rejected" and record.get("recording") is None
    assert not out.exists()


def test_bad_recording_files_are_refused(views, tmp_path):
    with pytest.raises(RecordingError, match=r"\.mp4 or \.gif"):
        Recorder(tmp_path / "run.avi", views)
    with pytest.raises(RecordingError, match="no such directory"):
        Recorder(tmp_path / "missing" / "run.mp4", views)
    with pytest.raises(RecordingError, match="the views are: overhead, perspective"):
        Recorder(tmp_path / "run.gif", views, view="ceiling")


def test_frames_are_rendered_only_while_someone_watches(
    make_executor, views, web_redis_dir, fresh_prefix
):
    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        feed = FrameFeed(conn, views, max_hz=50, watch_poll_s=0.0)
        ex = WatchedExecutor(make_executor(), feed)
        record = ex.execute(SHORT_PLAN)
        assert record["execution"]["ticks"] > 20
        assert feed.published == 0  # nobody watched: nothing rendered
        assert camera_frame(conn, "perspective") is None

        watch_camera(conn)
        record = ex.execute(
            {
                "children": [
                    {"behaviour": "TargetedSearch", "target_color": "blue", "zone": "stack"},
                    {"behaviour": "PickUpCube"},
                    {"behaviour": "PlaceCube", "target_loc": "storage area"},
                ]
            }
        )
        assert record["status"] == "succeeded", record["message"]
        watched = feed.published
        # several frames while watched, bounded by the rate (50 Hz) over the run's wall time,
        # plus the one at the end
        assert 3 <= watched <= record["execution"]["wall_seconds"] * 50 + 2
        meta, jpeg = camera_frame(conn, "overhead")
        assert meta["seq"] == feed.published
        assert Image.open(io.BytesIO(jpeg)).size == (240, 240)
    finally:
        delete_prefix(conn)
        conn.close()


def _has_pyav() -> bool:
    try:
        import av  # noqa: F401
    except ImportError:
        return False
    return True


def _ffmpeg_frames(path) -> list:
    return list(iio.imiter(path, plugin="FFMPEG"))


def test_frames_carry_the_simulated_time_and_the_running_step(make_executor, views, tmp_path):
    ex = make_executor()
    out = tmp_path / "run.mp4"
    recorder_steps = []
    executor = RecordingExecutor(ex, views, path=out, fps=10)
    record = executor.execute(SHORT_PLAN)
    assert record["status"] == "succeeded"
    frames = iio.imread(out, index=None, plugin="pyav") if _has_pyav() else _ffmpeg_frames(out)
    raw = views.render("perspective").astype(int)
    last = frames[-1].astype(int)
    h = last.shape[0]
    band = slice(h - 14, h)  # the overlay's dark band with white text
    assert last[band].mean() < raw[band].mean() - 30
    assert last[band].max() > 200  # the text
    assert abs(last[: h // 2] - raw[: h // 2]).mean() < 3  # the picture itself untouched
    mid = frames[len(frames) // 2].astype(int)
    iio.imwrite(tmp_path / "mid.png", frames[len(frames) // 2])
    # mid-run the caption names the running step too: far more text than "t = 8.4 s"
    assert (mid[band] > 200).sum() > 2 * (last[band] > 200).sum()
    recorder_steps.append(
        running_step(
            {
                "nodes": [
                    {"name": "plan", "status": "RUNNING"},
                    {
                        "name": "1 TargetedSearch(target_color=blue, zone=right)",
                        "status": "SUCCESS",
                    },
                    {"name": "3 PlaceCube(target_loc=blue plane)", "status": "RUNNING"},
                ]
            }
        )
    )
    assert recorder_steps == ["3 PlaceCube(blue plane)"]
    assert running_step({"nodes": [{"name": "plan", "status": "SUCCESS"}]}) is None


def test_overlay_writes_on_a_copy():
    image = np.full((480, 640, 3), 200, np.uint8)
    drawn = overlay(image, "t =  12.3 s   step 4 PlaceCube(red plane)")
    assert (image == 200).all()  # the source image is not changed
    assert drawn.shape == image.shape and drawn[-20:].min() < 100 and drawn[:400].min() == 200
