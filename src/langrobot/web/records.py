"""The dashboard's past runs: the records list, one run record, and its recording.

Run records are the cell's ``P records`` stream (docs/redis.md). A recording is served
only from inside the directories the dashboard was given (``langrobot serve
--record-dir``) and only as MP4 or GIF.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING

from fastapi import FastAPI
from fastapi.responses import FileResponse

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.bus.connection import Connection
from langrobot.runtime import JSON
from langrobot.web.inputs import ApiError, check_id

if TYPE_CHECKING:
    from langrobot.web.dashboard import Dashboard

log = logging.getLogger(__name__)


def record_summary(job_id: str, record: JSON) -> JSON:
    """One row of the runs table."""
    ex = record.get("execution") or {}
    rec = record.get("recording") or None
    return {
        "id": job_id,
        "instruction": record.get("instruction"),
        "status": record.get("status"),
        "message": record.get("message"),
        "planner": (record.get("planner") or {}).get("name"),
        "moves": len(record.get("moves") or []),
        "sim_seconds": ex.get("sim_seconds"),
        "wall_seconds": ex.get("wall_seconds"),
        "recording": bool(rec),
    }


def records(conn: Connection, count: int) -> list[JSON]:
    """The newest ``count`` runs, newest first (a record that cannot be read is skipped)."""
    items = conn.client.xrevrange(conn.keys.records, count=count)
    out = []
    for _, f in items:
        try:
            record = m.loads(f.get("record")) or {}
        except ValueError as exc:
            log.warning("skipping run record %s: %s", f.get("id", "?"), exc)
            continue
        out.append(record_summary(f.get("id", ""), record))
    return out


def record(conn: Connection, job_id: str) -> JSON:
    """The run record of ``job_id``; 404 when there is none, 422 when it cannot be read."""
    try:
        found = client.get_record(conn, check_id(job_id))
    except ValueError as exc:  # stored by something else, or an older version
        raise ApiError(422, f"the run record of job {job_id} cannot be read: {exc}") from None
    if found is None:
        raise ApiError(404, f"no run record for job {job_id}")
    return found


def recording_path(conn: Connection, job_id: str, recording_dirs: tuple[Path, ...]) -> Path:
    """The file of ``job_id``'s recording, when it is inside ``recording_dirs``, else 404."""
    rec = record(conn, job_id).get("recording")
    if not isinstance(rec, dict) or not rec.get("file"):
        raise ApiError(404, f"job {job_id} has no recording")
    path = Path(str(rec["file"])).resolve()
    allowed = [d.resolve() for d in recording_dirs]
    if not any(path.is_relative_to(d) for d in allowed):
        raise ApiError(
            404,
            f"the recording of job {job_id} is not in a directory this dashboard serves "
            "(langrobot serve --record-dir DIR)",
        )
    if path.suffix.lower() not in (".mp4", ".gif") or not path.is_file():
        raise ApiError(404, f"the recording of job {job_id} is missing")
    return path


def add_routes(app: FastAPI, dash: Dashboard) -> None:
    """``GET /api/records``, ``/api/records/<id>`` and ``/api/records/<id>/recording``."""
    conn, settings = dash.conn, dash.settings

    @app.get("/api/records")
    def records_route(count: int = 20) -> list[JSON]:
        if not 1 <= count <= 200:
            raise ApiError(422, "'count' must be between 1 and 200")
        return records(conn, count)

    @app.get("/api/records/{job_id}")
    def record_route(job_id: str) -> JSON:
        return record(conn, job_id)

    @app.get("/api/records/{job_id}/recording")
    def recording(job_id: str) -> FileResponse:
        path = recording_path(conn, job_id, settings.recording_dirs)
        media = "video/mp4" if path.suffix.lower() == ".mp4" else "image/gif"
        return FileResponse(path, media_type=media)
