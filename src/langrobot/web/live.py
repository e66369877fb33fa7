"""What the dashboard shows of the cell as it is: the live state the page polls (the
current job, the live tree, new events as lines, camera frame numbers), the scene, the
moves, and the latest camera image of each view."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from fastapi import FastAPI
from fastapi.responses import Response

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.bus.frames import camera_frame, camera_info, watch_camera
from langrobot.runtime import JSON
from langrobot.web.inputs import ApiError

if TYPE_CHECKING:
    from langrobot.web.dashboard import Dashboard

VIEWS = ("overhead", "perspective")
"""The camera views the page shows (``langrobot.cell.views.View``)."""

EVENTS_PAGE = 200
"""Most events one ``/api/live`` answer carries."""
_ENTRY = re.compile(r"^\d{1,20}-\d{1,20}$")


def check_view(view: str) -> None:
    """Raise a 404 naming the views when ``view`` is not one of them."""
    if view not in VIEWS:
        raise ApiError(404, f"unknown view {view[:40]!r}; the views are: {', '.join(VIEWS)}")


def frame_response(meta: JSON, jpeg: bytes) -> Response:
    """A camera frame as a JPEG response that is never cached, with its sequence number
    and simulated time in headers."""
    return Response(
        jpeg,
        media_type="image/jpeg",
        headers={
            "Cache-Control": "no-store",
            "X-Frame-Seq": str(meta.get("seq")),
            "X-Sim-Time": str(meta.get("sim_time")),
        },
    )


def live(dash: Dashboard, after: str | None, watch: bool) -> JSON:
    """``GET /api/live``: the events after stream entry ``after`` (else the last 100),
    the current job and tree; ``watch`` keeps the executor publishing camera frames."""
    conn = dash.conn
    c, k = conn.client, conn.keys
    if watch:
        watch_camera(conn)
    if after:
        items = c.xrange(k.events, min=f"({after}", count=EVENTS_PAGE)
    else:
        items = list(reversed(c.xrevrange(k.events, count=100)))
    events = []
    for entry, f in items:
        try:
            data = m.loads(f.get("data")) or {}
        except ValueError:
            data = {}
        if not isinstance(data, dict):
            data = {}
        data["type"] = f.get("type")
        events.append(
            {
                "entry": entry,
                "job": f.get("id"),
                "type": f.get("type"),
                "text": dash.event_text(f.get("id") or "", data),
                "step": data.get("step"),
            }
        )
    current = client.current(conn)
    cameras = {
        view: {"seq": meta.get("seq"), "sim_time": meta.get("sim_time")}
        for view, meta in camera_info(conn).items()
        if view in VIEWS
    }
    return {
        "current": current,
        "job": client.job(conn, current) if current else None,
        "tree": client.tree(conn),
        "events": events,
        "last_event": events[-1]["entry"] if events else after,
        "records_position": dash.records_position(),
        "executor": m.loads(c.get(k.executor_lock)),
        "cameras": cameras,
    }


def add_routes(app: FastAPI, dash: Dashboard) -> None:
    """``GET /api/live``, ``/api/scene``, ``/api/moves`` and ``/api/camera/<view>``."""
    conn = dash.conn

    @app.get("/api/live")
    def live_route(after: str | None = None, watch: int = 0) -> JSON:
        if after is not None and not _ENTRY.match(after):
            raise ApiError(422, "'after' must be an events stream id like 1700000000000-0")
        return live(dash, after, bool(watch))

    @app.get("/api/scene")
    def scene() -> JSON:
        return {"scene_map": dash.scene_map(), "final": dash.state().final()}

    @app.get("/api/moves")
    def moves(count: int = 100) -> list[JSON]:
        if not 1 <= count <= 1000:
            raise ApiError(422, "'count' must be between 1 and 1000")
        return client.moves(conn, count)

    @app.get("/api/camera/{view}")
    def camera(view: str) -> Response:
        check_view(view)
        watch_camera(conn)
        frame = camera_frame(conn, view)
        if frame is None:
            raise ApiError(404, f"no {view} frame yet (is an executor running for this cell?)")
        meta, jpeg = frame
        return frame_response(meta, jpeg)
