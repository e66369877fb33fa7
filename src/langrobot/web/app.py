"""The dashboard's HTTP API and page (FastAPI); it reads and writes the cell only through Redis.

``create_app(conn, settings)`` builds the application from the modules beside this
one, each the routes of one concept: ``previews.py`` (plan or check before anything
moves), ``running.py`` (Execute, Stop, jobs), ``live.py`` (the live state, scene,
moves, camera images), ``records.py`` (past runs and their recordings), ``asking.py``
(a question's choices), ``views_api.py`` (pacing, the blackboard, frames, replay).
The state they share is ``dashboard.py``; what a request may carry and how it is
refused is ``inputs.py``; the checks every request passes are ``guard.py``.

Everything the page shows comes from the keys of docs/redis.md (the live tree, events,
records, moves, the scene map, camera frames); everything it does goes through the
same streams as ``langrobot submit`` and ``langrobot stop``. So the dashboard works
beside separate planner and executor services, and any number of browsers (and
dashboard processes) can watch one cell.

Security (docs/dashboard.md): with a token every request must carry it (header
``Authorization: Bearer``, or the cookie the page gets from ``/?token=``); POSTs
must be JSON and same-origin; on loopback the Host header must name loopback (no
DNS rebinding). The page never inserts text from a record or an instruction as
HTML.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from fastapi import FastAPI, Request
from fastapi.responses import HTMLResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from langrobot import __version__
from langrobot.bus.connection import Connection
from langrobot.plans.limits import MAX_INSTRUCTION_CHARS
from langrobot.runtime import JSON
from langrobot.web import asking, live, previews, records, running
from langrobot.web.dashboard import Dashboard, Settings
from langrobot.web.guard import TOKEN_COOKIE, add_guard
from langrobot.web.inputs import MAX_BODY_BYTES, MAX_PLAN_BYTES, ApiError, AsciiJSONResponse
from langrobot.web.views_api import add_view_routes

__all__ = [
    "MAX_BODY_BYTES",
    "MAX_INSTRUCTION_CHARS",
    "MAX_PLAN_BYTES",
    "TOKEN_COOKIE",
    "Settings",
    "create_app",
]


def _static_dir() -> Path:
    return Path(str(resources.files("langrobot.web") / "static"))


def create_app(conn: Connection, settings: Settings) -> FastAPI:
    """The dashboard application on one bus connection."""
    dash = Dashboard(conn, settings)
    app = FastAPI(
        title="langrobot dashboard",
        version=__version__,
        docs_url=None,
        redoc_url=None,
        default_response_class=AsciiJSONResponse,
    )
    app.state.dashboard = dash
    static = _static_dir()

    @app.exception_handler(ApiError)
    async def api_error(_request: Request, exc: ApiError) -> JSONResponse:
        return AsciiJSONResponse({"error": exc.message}, status_code=exc.status)

    add_guard(app, token=settings.token, loopback=settings.loopback)

    @app.get("/", response_class=HTMLResponse)
    def index() -> HTMLResponse:
        return HTMLResponse((static / "index.html").read_text(encoding="utf-8"))

    @app.get("/favicon.ico", include_in_schema=False)
    def favicon() -> Response:
        return Response(status_code=204)

    app.mount("/static", StaticFiles(directory=str(static)), name="static")

    @app.get("/api/info")
    def info() -> JSON:
        return {
            "version": __version__,
            "redis": conn.display_url,
            "prefix": conn.prefix,
            "planners": list(settings.planners),
            "views": list(live.VIEWS),
            "in_process_executor": settings.in_process_executor,
            "limits": {
                "instruction_chars": MAX_INSTRUCTION_CHARS,
                "plan_bytes": MAX_PLAN_BYTES,
                "body_bytes": MAX_BODY_BYTES,
            },
        }

    asking.add_routes(app, dash)  # /api/answer, /api/questions
    previews.add_routes(app, dash)  # /api/preview, its picture
    running.add_routes(app, dash)  # /api/execute, /api/stop, /api/jobs
    live.add_routes(app, dash)  # /api/live, /api/scene, /api/moves, /api/camera
    records.add_routes(app, dash)  # /api/records, a record, its recording
    add_view_routes(app, dash)  # pace, blackboard, frames, replay (web/views_api.py)
    return app
