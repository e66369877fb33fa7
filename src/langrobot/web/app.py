"""The dashboard's HTTP API and page (FastAPI); it reads and writes the cell only through Redis.

``create_app(conn, settings)`` builds the application. Everything the page shows
comes from the keys of docs/redis.md (the live tree, events, records, moves, the
scene map, camera frames); everything it does goes through the same streams as
``langrobot submit`` and ``langrobot stop``. So the dashboard works beside
separate planner and executor services, and any number of browsers (and
dashboard processes) can watch one cell.

Previews: ``POST /api/preview`` plans an instruction in this process with the
chosen planner (or checks a hand-written plan), on the scene map and move history
the executor published, and stores the result under ``P preview:<id>`` for an
hour. ``POST /api/execute`` queues exactly that plan for the executor, which
validates it again on the cell as it is when the plan's turn comes. A preview
taken before another run ended is refused (409): the scene it was planned on is
gone.

Security (docs/dashboard.md): with a token every request must carry it (header
``Authorization: Bearer``, or the cookie the page gets from ``/?token=``); POSTs
must be JSON and same-origin; on loopback the Host header must name loopback (no
DNS rebinding). The page never inserts text from a record or an instruction as
HTML.
"""

from __future__ import annotations

import json
import logging
import re
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from langrobot import __version__
from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.bus.connection import Connection
from langrobot.bus.frames import camera_frame, camera_info, watch_camera
from langrobot.errors import PlanningError
from langrobot.planning.words.typos import Correction
from langrobot.plans.limits import (
    DEFAULT_LIMITS,
    MAX_INSTRUCTION_CHARS,
    InputLimitError,
    JsonLimits,
    check_instruction,
    loads_json,
)
from langrobot.plans.validator import validate_plan
from langrobot.runtime import JSON, InstructionPlanner, PlanResult
from langrobot.web import asking
from langrobot.web.guard import TOKEN_COOKIE, guard_problem
from langrobot.web.picture import NoPicture, predicted_png
from langrobot.web.present import EventText
from langrobot.web.views_api import add_view_routes
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec
from langrobot.world.scene_map import state_from_scene_map
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)

MAX_PLAN_BYTES = DEFAULT_LIMITS.max_bytes
"""Largest hand-written plan (bytes of JSON), as everywhere (``langrobot.plans.limits``)."""
MAX_BODY_BYTES = MAX_PLAN_BYTES + 64 * 1024
"""Largest request body (bytes): one plan and an instruction."""
PREVIEW_TTL_S = 3600
"""How long a preview can be executed (seconds)."""
VIEWS = ("overhead", "perspective")
"""The camera views the page shows (``langrobot.cell.views.View``)."""
EVENTS_PAGE = 200
"""Most events one ``/api/live`` answer carries."""
_ID = re.compile(r"^\d{13}-[0-9a-f]{10}$")
_ENTRY = re.compile(r"^\d{1,20}-\d{1,20}$")


class AsciiJSONResponse(JSONResponse):
    """JSON with every non-ASCII character escaped: text that holds half a character (a
    lone surrogate, as an old record may) still makes a valid answer instead of a 500."""

    def render(self, content: Any) -> bytes:
        return json.dumps(
            content, ensure_ascii=True, allow_nan=False, separators=(",", ":")
        ).encode("ascii")


class ApiError(Exception):
    """An error answered as ``{"error": message}`` with an HTTP status."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


@dataclass
class Settings:
    """How one dashboard process is set up (``langrobot serve`` fills it from its options)."""

    planners: Mapping[str, Callable[[], InstructionPlanner]]
    """Planner name -> factory; the first is the default choice."""
    token: str | None = None
    """Required on every request when set (always set on a non-loopback address)."""
    loopback: bool = True
    """Bound to a loopback address: the Host header must be loopback too."""
    recording_dirs: tuple[Path, ...] = ()
    """Recordings are served only from inside these directories."""
    in_process_executor: bool = False
    """Whether this process runs the cell's executor (shown by ``/api/info``)."""
    scene: SceneSpec | None = None
    """The cell's scene, for the preview's picture of the predicted result (None: none)."""


BODY_LIMITS = JsonLimits(
    max_bytes=MAX_BODY_BYTES,
    max_depth=DEFAULT_LIMITS.max_depth + 1,
    max_number_chars=DEFAULT_LIMITS.max_number_chars,
)
"""A request body holds one plan one level down (``{"plan": {...}}``)."""


def parse_body(raw: bytes) -> JSON:
    """A request body as a JSON object, under the plan limits (size, depth, numbers, UTF-8)."""
    if len(raw) > MAX_BODY_BYTES:
        raise ApiError(
            413, f"request body of {len(raw)} bytes is over the limit of {MAX_BODY_BYTES}"
        )
    try:
        data = loads_json(raw, BODY_LIMITS, what="the request body")
    except InputLimitError as exc:
        raise ApiError(400, str(exc)) from None
    if not isinstance(data, dict):
        raise ApiError(400, "the request body must be a JSON object")
    return data


async def read_body(request: Request) -> bytes:
    """The request body, read chunk by chunk and refused (413) as soon as it passes
    :data:`MAX_BODY_BYTES`: a chunked body has no Content-Length to check beforehand."""
    chunks: list[bytes] = []
    size = 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY_BYTES:
            raise ApiError(413, f"the request body is over the limit of {MAX_BODY_BYTES:,} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


def checked_instruction(value: Any) -> str:
    """A usable instruction (:func:`langrobot.plans.limits.check_instruction`), else 422."""
    try:
        text = check_instruction(value).strip()
    except InputLimitError as exc:
        raise ApiError(422, str(exc)) from None
    if any(ord(ch) < 32 and ch not in "\t\n\r" for ch in text):
        raise ApiError(422, "the instruction contains control characters")
    return text


def plan_safely(
    planner: InstructionPlanner, instruction: str, scene_map: JSON | None, history: list[JSON]
) -> PlanResult:
    """``planner.plan(...)``; a planner that raises (an LLM server down, a bug) gives a
    refusal saying why, as the planner service does: nothing can move."""
    t0 = time.perf_counter()
    try:
        return planner.plan(instruction, scene_map, history)
    except PlanningError as exc:
        reason = str(exc)
    except Exception as exc:  # noqa: BLE001 - a planner bug must not take the view down
        log.exception("planner raised")
        reason = f"the planner failed: {type(exc).__name__}: {exc}"
    return PlanResult.refusal(
        reason, planner=type(planner).__name__, seconds=time.perf_counter() - t0
    )


def _check_id(value: Any, what: str = "job") -> str:
    if not isinstance(value, str) or not _ID.match(value):
        raise ApiError(
            422, f"{what} id {str(value)[:40]!r} is not of the form <13 digits>-<10 hex>"
        )
    return value


def _plan_steps(plan: JSON) -> list[str]:
    """Step names as the tree builder gives them (``"<n> <Behaviour>(<params>)"``)."""
    out = []
    for i, step in enumerate(plan.get("children") or [], start=1):
        if not isinstance(step, dict):
            continue
        params = ", ".join(f"{k}={v}" for k, v in step.items() if k != "behaviour")
        out.append(f"{i} {step.get('behaviour')}({params})")
    return out


def _record_summary(job_id: str, record: JSON) -> JSON:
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


class Dashboard:
    """The state behind the API: the connection, the planners, previews."""

    def __init__(self, conn: Connection, settings: Settings) -> None:
        if not settings.planners:
            raise ValueError("the dashboard needs at least one planner")
        self.conn = conn
        self.settings = settings
        self._idle: dict[str, list[InstructionPlanner]] = {}
        """Planners not planning now, by name; a preview borrows one (or makes one)."""
        self._idle_lock = threading.Lock()
        """Held only to take or give back a planner, never while one plans."""
        self.event_text = EventText()
        """Events as lines a person reads (remembers step starts for durations)."""

    # --- reading the cell -------------------------------------------------------------

    def scene_map(self) -> JSON | None:
        return client.scene_map(self.conn)

    def state(self) -> WorldState:
        sm = self.scene_map()
        return state_from_scene_map(sm) if sm else WorldState.from_scene(DEFAULT_SCENE)

    def records_position(self) -> str:
        last = self.conn.client.xrevrange(self.conn.keys.records, count=1)
        return last[0][0] if last else "0-0"

    # --- previews ------------------------------------------------------------------------

    @contextmanager
    def borrowed_planner(self, name: str) -> Iterator[InstructionPlanner]:
        """A planner of this name for one preview alone: an idle one, or a new one when
        every one is busy (a slow LLM answer for one browser never holds up another)."""
        factories = self.settings.planners
        if name not in factories:
            raise ApiError(
                422, f"unknown planner {name!r}; the planners are: {', '.join(factories)}"
            )
        with self._idle_lock:
            idle = self._idle.setdefault(name, [])
            planner = idle.pop() if idle else None
        if planner is None:
            planner = factories[name]()
        try:
            yield planner
        finally:
            with self._idle_lock:
                self._idle[name].append(planner)

    def preview(self, body: JSON) -> JSON:
        position = self.records_position()
        name: str | None = None
        if "plan" in body:
            result, instruction = self._manual(body)
        else:
            instruction = checked_instruction(body.get("instruction"))
            name = body.get("planner") or next(iter(self.settings.planners))
            if not isinstance(name, str):
                raise ApiError(422, "'planner' must be a string")
            with self.borrowed_planner(name) as planner:
                result = plan_safely(
                    planner, instruction, self.scene_map(), client.history(self.conn)
                )
        return self.show(result, instruction, position, planner=name)

    def store(
        self, result: PlanResult, instruction: str | None, position: str, **extra: Any
    ) -> str:
        """Store ``result`` as a preview planned at records ``position``; its id."""
        preview_id = m.new_id()
        stored = {
            "instruction": instruction,
            "result": m.result_to_json(result),
            "records_position": position,
            "created": time.time(),
            **extra,
        }
        self.conn.client.set(self.conn.keys.preview(preview_id), m.dumps(stored), ex=PREVIEW_TTL_S)
        return preview_id

    def show(
        self,
        result: PlanResult,
        instruction: str | None,
        position: str,
        *,
        planner: str | None = None,
        answers_job: str | None = None,
        question_job: str | None = None,
    ) -> JSON:
        """Store ``result`` as a preview and describe it for the page (with its question's
        choices, each planned: ``web/asking.py``)."""
        extra = {"planner": planner, "answers_job": answers_job, "question_job": question_job}
        preview_id = self.store(result, instruction, position, **extra)
        validation = result.validation or {}
        executable = not result.refused and bool(validation.get("ok"))
        return {
            "preview": preview_id,
            "instruction": instruction,
            "planner": result.planner,
            "planning": result.planning,
            # misspelt words the planner read ("read 'gren' as 'green'")
            "readings": [
                Correction(c["word"], c["read_as"]).describe()
                for c in (result.planning or {}).get("corrections") or []
            ],
            "program": result.program,
            "plan": result.plan,
            "steps": _plan_steps(result.plan),
            "refused": result.refused,
            "validation": validation,
            "executable": executable,
            "running": client.current(self.conn),
            "question": asking.question_payload(
                self, result, instruction, position, planner, question_job
            ),
            "answers_job": answers_job,
        }

    def _manual(self, body: JSON) -> tuple[PlanResult, str | None]:
        plan = body.get("plan")
        if isinstance(plan, str):
            parsed, reason = m.parse_plan_text(plan)
            if parsed is None:
                raise ApiError(422, f"malformed plan: {reason}")
            plan = parsed
        if not isinstance(plan, dict):
            raise ApiError(
                422,
                'malformed plan: a plan is a JSON object {"children": [...]} or {"warning": ...}',
            )
        if len(m.dumps(plan)) > MAX_PLAN_BYTES:
            raise ApiError(413, f"the plan is over the limit of {MAX_PLAN_BYTES} bytes")
        instruction = body.get("instruction")
        if instruction is not None:
            instruction = checked_instruction(instruction)
        validation = validate_plan(plan, self.state())
        if not validation.ok and validation.predicted is None:  # not even a well-formed plan
            raise ApiError(422, f"malformed plan: {validation.message}")
        result = PlanResult.of(plan, planner="manual", attempts=0, validation=validation.to_dict())
        return result, instruction

    def execute(self, body: JSON) -> JSON:
        preview_id = _check_id(body.get("preview"), "preview")
        stored = m.loads(self.conn.client.get(self.conn.keys.preview(preview_id)))
        if not isinstance(stored, dict):
            raise ApiError(404, f"preview {preview_id} is unknown or expired; preview again")
        result = m.result_from_json(stored["result"])
        if result.refused:
            raise ApiError(422, f"nothing to execute: {result.plan.get('warning')}")
        if not (result.validation or {}).get("ok"):
            raise ApiError(422, "nothing to execute: the plan did not pass the validator")
        if stored.get("records_position") != self.records_position():
            raise ApiError(
                409, "the cell changed since this preview (another run ended); preview again"
            )
        claim = self.conn.keys.preview(preview_id) + ":job"
        if not self.conn.client.set(claim, "pending", nx=True, ex=PREVIEW_TTL_S):
            done = self.conn.client.get(claim)
            raise ApiError(409, f"preview {preview_id} was already executed (job {done})")
        if stored.get("answers_job"):  # the answer to a held job goes to that job
            self.conn.client.set(claim, stored["answers_job"], ex=PREVIEW_TTL_S)
            return asking.execute_answer(self, stored)
        instruction = stored.get("instruction") or "(hand-written plan)"
        job_id = client.submit_planned(self.conn, instruction, result, client="dashboard")
        self.conn.client.set(claim, job_id, ex=PREVIEW_TTL_S)
        return {"job": job_id}

    # --- live state ----------------------------------------------------------------------

    def live(self, after: str | None, watch: bool) -> JSON:
        c, k = self.conn.client, self.conn.keys
        if watch:
            watch_camera(self.conn)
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
                    "text": self.event_text(f.get("id") or "", data),
                    "step": data.get("step"),
                }
            )
        current = client.current(self.conn)
        cameras = {
            view: {"seq": meta.get("seq"), "sim_time": meta.get("sim_time")}
            for view, meta in camera_info(self.conn).items()
            if view in VIEWS
        }
        return {
            "current": current,
            "job": client.job(self.conn, current) if current else None,
            "tree": client.tree(self.conn),
            "events": events,
            "last_event": events[-1]["entry"] if events else after,
            "records_position": self.records_position(),
            "executor": m.loads(c.get(k.executor_lock)),
            "cameras": cameras,
        }

    def records(self, count: int) -> list[JSON]:
        items = self.conn.client.xrevrange(self.conn.keys.records, count=count)
        out = []
        for _, f in items:
            try:
                record = m.loads(f.get("record")) or {}
            except ValueError as exc:
                log.warning("skipping run record %s: %s", f.get("id", "?"), exc)
                continue
            out.append(_record_summary(f.get("id", ""), record))
        return out

    def record(self, job_id: str) -> JSON:
        try:
            record = client.get_record(self.conn, _check_id(job_id))
        except ValueError as exc:  # stored by something else, or an older version
            raise ApiError(422, f"the run record of job {job_id} cannot be read: {exc}") from None
        if record is None:
            raise ApiError(404, f"no run record for job {job_id}")
        return record

    def recording_path(self, job_id: str) -> Path:
        rec = self.record(job_id).get("recording")
        if not isinstance(rec, dict) or not rec.get("file"):
            raise ApiError(404, f"job {job_id} has no recording")
        path = Path(str(rec["file"])).resolve()
        allowed = [d.resolve() for d in self.settings.recording_dirs]
        if not any(path.is_relative_to(d) for d in allowed):
            raise ApiError(
                404,
                f"the recording of job {job_id} is not in a directory this dashboard serves "
                "(langrobot serve --record-dir DIR)",
            )
        if path.suffix.lower() not in (".mp4", ".gif") or not path.is_file():
            raise ApiError(404, f"the recording of job {job_id} is missing")
        return path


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

    @app.middleware("http")
    async def guard(request: Request, call_next):
        problem = guard_problem(
            request,
            token=settings.token,
            loopback=settings.loopback,
            max_body_bytes=MAX_BODY_BYTES,
        )
        if problem is not None:
            status, message = problem
            return AsciiJSONResponse({"error": message}, status_code=status)
        response = await call_next(request)
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Referrer-Policy"] = "no-referrer"
        response.headers["Content-Security-Policy"] = (
            "default-src 'self'; img-src 'self' blob:; media-src 'self'; "
            "script-src 'self'; style-src 'self'; frame-ancestors 'none'"
        )
        token = request.query_params.get("token")
        if settings.token and token and request.url.path == "/":
            response.set_cookie(TOKEN_COOKIE, token, httponly=True, samesite="strict")
        return response

    @app.get("/", response_class=HTMLResponse)
    def index() -> HTMLResponse:
        return HTMLResponse((static / "index.html").read_text(encoding="utf-8"))

    @app.get("/favicon.ico", include_in_schema=False)
    def favicon() -> Response:
        return Response(status_code=204)

    app.mount("/static", StaticFiles(directory=str(static)), name="static")
    asking.add_routes(app, dash)

    @app.get("/api/info")
    def info() -> JSON:
        return {
            "version": __version__,
            "redis": conn.display_url,
            "prefix": conn.prefix,
            "planners": list(settings.planners),
            "views": list(VIEWS),
            "in_process_executor": settings.in_process_executor,
            "limits": {
                "instruction_chars": MAX_INSTRUCTION_CHARS,
                "plan_bytes": MAX_PLAN_BYTES,
                "body_bytes": MAX_BODY_BYTES,
            },
        }

    @app.post("/api/preview")
    async def preview(request: Request) -> JSON:
        body = parse_body(await read_body(request))
        return await _threaded(dash.preview, body)

    @app.post("/api/execute")
    async def execute(request: Request) -> JSON:
        body = parse_body(await read_body(request))
        return await _threaded(dash.execute, body)

    @app.post("/api/stop")
    async def stop(request: Request) -> JSON:
        body = parse_body(await read_body(request) or b"{}")
        job = body.get("job")
        if job is not None:
            _check_id(job)
        return {"job": client.request_stop(conn, job)}

    @app.get("/api/live")
    def live(after: str | None = None, watch: int = 0) -> JSON:
        if after is not None and not _ENTRY.match(after):
            raise ApiError(422, "'after' must be an events stream id like 1700000000000-0")
        return dash.live(after, bool(watch))

    @app.get("/api/scene")
    def scene() -> JSON:
        return {"scene_map": dash.scene_map(), "final": dash.state().final()}

    @app.get("/api/moves")
    def moves(count: int = 100) -> list[JSON]:
        if not 1 <= count <= 1000:
            raise ApiError(422, "'count' must be between 1 and 1000")
        return client.moves(conn, count)

    @app.get("/api/records")
    def records(count: int = 20) -> list[JSON]:
        if not 1 <= count <= 200:
            raise ApiError(422, "'count' must be between 1 and 200")
        return dash.records(count)

    @app.get("/api/records/{job_id}")
    def record(job_id: str) -> JSON:
        return dash.record(job_id)

    @app.get("/api/records/{job_id}/recording")
    def recording(job_id: str) -> FileResponse:
        path = dash.recording_path(job_id)
        media = "video/mp4" if path.suffix.lower() == ".mp4" else "image/gif"
        return FileResponse(path, media_type=media)

    @app.get("/api/jobs/{job_id}")
    def job(job_id: str) -> JSON:
        found = client.job(conn, _check_id(job_id))
        if not found:
            raise ApiError(404, f"no job {job_id}")
        return found

    @app.get("/api/preview/{preview_id}/picture")
    def preview_picture(preview_id: str) -> Response:
        stored = m.loads(conn.client.get(conn.keys.preview(_check_id(preview_id, "preview"))))
        if not stored:
            raise ApiError(404, f"preview {preview_id} is unknown or expired; preview again")
        result = m.result_from_json(stored["result"])
        try:
            png = predicted_png(settings.scene, client.scene_map(conn), result.plan)
        except NoPicture as exc:
            raise ApiError(404, str(exc)) from None
        return Response(png, media_type="image/png", headers={"Cache-Control": "no-store"})

    @app.get("/api/camera/{view}")
    def camera(view: str) -> Response:
        if view not in VIEWS:
            raise ApiError(404, f"unknown view {view[:40]!r}; the views are: {', '.join(VIEWS)}")
        watch_camera(conn)
        frame = camera_frame(conn, view)
        if frame is None:
            raise ApiError(404, f"no {view} frame yet (is an executor running for this cell?)")
        meta, jpeg = frame
        return Response(
            jpeg,
            media_type="image/jpeg",
            headers={
                "Cache-Control": "no-store",
                "X-Frame-Seq": str(meta.get("seq")),
                "X-Sim-Time": str(meta.get("sim_time")),
            },
        )

    add_view_routes(app, dash)  # pace, blackboard, frames, replay (web/views_api.py)
    return app


async def _threaded(fn: Callable[[JSON], JSON], body: JSON) -> JSON:
    from starlette.concurrency import run_in_threadpool

    return await run_in_threadpool(fn, body)
