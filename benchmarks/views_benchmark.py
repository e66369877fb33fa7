"""What the operator's views cost: camera frames for dashboards and run recordings.

    python benchmarks/views_benchmark.py [--runs 5]

Measures, on the MuJoCo cell and an embedded Redis of its own:

- one dashboard frame (both views rendered, JPEG-encoded, stored in Redis);
- a run of "Pick up green cube and place it on red plane" (the cell reset before
  each) without views, with the frame feed but nobody watching, watched (4 Hz), and
  recorded to MP4 and to GIF (10 frames per simulated second).

Figures go in docs/dashboard.md.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer  # noqa: E402
from langrobot.bus.frames import FrameFeed, WatchedExecutor, watch_camera  # noqa: E402
from langrobot.pipeline import cell_views, default_executor  # noqa: E402
from langrobot.web.recording import RecordingExecutor  # noqa: E402
from langrobot.world.scene import DEFAULT_SCENE  # noqa: E402

PLAN = {
    "children": [
        {"behaviour": "ScanSearchArea"},
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "center"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
    ]
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="lr-views-"))
    conn = Connection(BusConfig(url=None, redis_dir=str(tmp / "redis")), role="bench").open()
    sim = default_executor(DEFAULT_SCENE)
    views = cell_views(sim)
    feed = FrameFeed(conn, views, max_hz=4)
    try:
        frame_ms = []
        for _ in range(20):
            t = time.perf_counter()
            feed.publish()
            frame_ms.append((time.perf_counter() - t) * 1000)
        print(f"one frame (2 views + JPEG + SET): median {statistics.median(frame_ms[2:]):.1f} ms")

        def timed(executor, label: str, before=lambda: None) -> None:
            walls = []
            for _ in range(args.runs):
                sim.reset(DEFAULT_SCENE)
                before()
                t = time.perf_counter()
                record = executor.execute(PLAN)
                walls.append(time.perf_counter() - t)
                assert record["status"] == "succeeded", record["message"]
            extra = ""
            if isinstance(executor, RecordingExecutor) and executor.last:
                size = Path(executor.last["file"]).stat().st_size
                extra = f", {executor.last['frames']} frames, {size / 1024:.0f} KiB"
            print(
                f"{label:28s} median {statistics.median(walls):.2f} s "
                f"(min {min(walls):.2f}, sim {record['execution']['sim_seconds']:.1f} s{extra})"
            )

        timed(sim, "plain")
        timed(
            WatchedExecutor(sim, feed),
            "frame feed, nobody watching",
            lambda: conn.client.delete(conn.keys.camera_watch),
        )
        timed(
            WatchedExecutor(sim, feed), "frame feed, watched (4 Hz)", lambda: watch_camera(conn, 60)
        )
        timed(RecordingExecutor(sim, views, path=tmp / "run.mp4"), "recorded to MP4 (10 fps)")
        timed(RecordingExecutor(sim, views, path=tmp / "run.gif"), "recorded to GIF (10 fps)")
    finally:
        views.close()
        sim.cell.close()
        conn.close()
        server = EmbeddedServer(str(tmp / "redis"))
        if server.is_running():
            server.shutdown()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
