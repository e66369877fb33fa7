"""The dashboard's routes for watching a run: pacing, the blackboard panel, camera
frames newer than the page's, and the replay of a finished run from its record.

Kept apart from :mod:`langrobot.web.app` (which builds the application and calls
:func:`add_view_routes`); the page's side is ``static/pacing.js``, ``board.js``,
``camera.js`` and ``replay.js``. Everything goes through Redis as the rest of the
dashboard does: the pace is the cell's ``P pace`` key, which the executor follows
from its next tick (docs/execution.md "Pacing").
"""

from __future__ import annotations

import io
import threading
from collections import OrderedDict
from collections.abc import Callable
from typing import TYPE_CHECKING

from fastapi import FastAPI, Request
from fastapi.responses import Response

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.bus.frames import camera_frame, watch_camera
from langrobot.runtime import JSON, Pace
from langrobot.web.board import board_summary, running_step
from langrobot.web.inputs import ApiError, parse_body, read_body
from langrobot.web.live import check_view, frame_response
from langrobot.web.records import record as run_record
from langrobot.web.replay import replay_of, start_scene, state_after

if TYPE_CHECKING:
    from langrobot.web.dashboard import Dashboard

MAX_SPEED = 1000.0
PICTURES_KEPT = 64
"""Replay pictures kept in memory (PNG bytes, a few tens of KiB each)."""
PICTURE_SIZE = (480, 360)


def pace_json(pace: Pace) -> JSON:
    return {**pace.to_dict(), "text": pace.describe()}


def new_pace(current: Pace, body: JSON, error: Callable[[str], Exception]) -> Pace:
    """``current`` with what ``body`` changes: ``speed`` (a number from 0.01 to 1000, or
    null / "max" for as fast as possible) and ``paused`` (true or false)."""
    speed, paused = current.speed, current.paused
    if "speed" in body:
        value = body["speed"]
        if value is None or value == "max":
            speed = None
        elif (
            isinstance(value, int | float)
            and not isinstance(value, bool)
            and 0.01 <= value <= MAX_SPEED
        ):
            speed = float(value)
        else:
            raise error(
                "'speed' is a factor of real time from 0.01 to 1000 (1: real time), "
                'or null or "max" for as fast as possible'
            )
    if "paused" in body:
        if not isinstance(body["paused"], bool):
            raise error("'paused' must be true or false")
        paused = body["paused"]
    unknown = set(body) - {"speed", "paused"}
    if unknown:
        raise error(f"unknown field(s) {sorted(unknown)}; a pace has 'speed' and 'paused'")
    return Pace(speed=speed, paused=paused)


class ReplayPictures:
    """PNG pictures of replay frames, rendered on demand and kept (the last few)."""

    def __init__(self) -> None:
        self._png: OrderedDict[tuple[str, int], bytes] = OrderedDict()
        self._lock = threading.Lock()

    def png(self, job_id: str, record: JSON, steps_done: int) -> bytes | None:
        key = (job_id, steps_done)
        with self._lock:
            if key in self._png:
                self._png.move_to_end(key)
                return self._png[key]
        scene = start_scene(record)
        state = state_after(record, steps_done)
        if scene is None or state is None:
            return None
        from PIL import Image

        from langrobot.cell.prediction import predicted_picture

        width, height = PICTURE_SIZE
        rgb = predicted_picture(scene, state, width=width, height=height)
        out = io.BytesIO()
        Image.fromarray(rgb).save(out, format="PNG")
        png = out.getvalue()
        with self._lock:
            self._png[key] = png
            while len(self._png) > PICTURES_KEPT:
                self._png.popitem(last=False)
        return png


def _seq(meta_text: str | None) -> int:
    try:
        meta = m.loads(meta_text)
    except ValueError:
        return 0
    seq = meta.get("seq") if isinstance(meta, dict) else None
    return seq if isinstance(seq, int) else 0


def add_view_routes(app: FastAPI, dash: Dashboard) -> None:
    """Add ``/api/pace``, ``/api/board``, ``/api/frames/<view>`` and the replay routes
    (called by :func:`langrobot.web.app.create_app`)."""
    conn = dash.conn
    pictures = ReplayPictures()

    async def read_json(request: Request) -> JSON:
        return parse_body(await read_body(request))

    @app.get("/api/pace")
    def get_pace() -> JSON:
        return pace_json(client.pace(conn))

    @app.post("/api/pace")
    async def post_pace(request: Request) -> JSON:
        body = await read_json(request)
        pace = new_pace(client.pace(conn), body, lambda text: ApiError(422, text))
        return pace_json(client.set_pace(conn, pace))

    @app.get("/api/board")
    def board() -> JSON:
        """The blackboard panel of the running tree (or the last one), and the pace."""
        tree = client.tree(conn)
        return {
            "job": (tree or {}).get("id"),
            "tick": (tree or {}).get("tick"),
            "board": board_summary(client.blackboard(conn), running_step(tree)),
            "pace": pace_json(client.pace(conn)),
        }

    @app.get("/api/frames/{view}")
    def frame(view: str, after: int = 0) -> Response:
        """The latest frame of ``view`` if it is newer than ``after`` (its ``seq``), else
        204: a page polling fast downloads each image once and never an older one."""
        check_view(view)
        watch_camera(conn)
        if _seq(conn.client.hget(conn.keys.camera_info, view)) <= after:  # nothing newer
            return Response(status_code=204, headers={"Cache-Control": "no-store"})
        found = camera_frame(conn, view)
        if found is None or int(found[0].get("seq") or 0) <= after:
            return Response(status_code=204, headers={"Cache-Control": "no-store"})
        meta, jpeg = found
        return frame_response(meta, jpeg)

    @app.get("/api/records/{job_id}/replay")
    def replay(job_id: str) -> JSON:
        return replay_of(run_record(conn, job_id))

    @app.get("/api/records/{job_id}/replay/picture")
    def replay_picture(job_id: str, steps: int = 0) -> Response:
        """The cell as the first ``steps`` steps of the run's plan leave it (PNG)."""
        record = run_record(conn, job_id)
        if not 0 <= steps <= 1000:
            raise ApiError(422, "'steps' must be between 0 and 1000")
        png = pictures.png(job_id, record, steps)
        if png is None:
            raise ApiError(404, f"no picture of job {job_id} after {steps} steps")
        return Response(png, media_type="image/png", headers={"Cache-Control": "no-store"})
