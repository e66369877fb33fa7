"""The dashboard's runs: Execute queues a stored preview for the executor, Stop asks
the running job to halt, and a job's state is read back.

``POST /api/execute`` queues exactly the previewed plan (through the same stream as
``langrobot submit``); the executor validates it again on the cell as it is when the
plan's turn comes. A preview taken before another run ended is refused (409): the
scene it was planned on is gone. A preview executes once. The answer to a job held on
its question goes to that job instead (``web/asking.py``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fastapi import FastAPI, Request

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.runtime import JSON
from langrobot.web import asking
from langrobot.web.dashboard import PREVIEW_TTL_S
from langrobot.web.inputs import ApiError, check_id, parse_body, read_body, threaded

if TYPE_CHECKING:
    from langrobot.web.dashboard import Dashboard


def execute(dash: Dashboard, body: JSON) -> JSON:
    """``POST /api/execute {preview}``: the preview's plan queued; ``{"job": id}``."""
    conn = dash.conn
    preview_id = check_id(body.get("preview"), "preview")
    stored = dash.stored(preview_id)
    if not isinstance(stored, dict):
        raise ApiError(404, f"preview {preview_id} is unknown or expired; preview again")
    result = m.result_from_json(stored["result"])
    if result.refused:
        raise ApiError(422, f"nothing to execute: {result.plan.get('warning')}")
    if not (result.validation or {}).get("ok"):
        raise ApiError(422, "nothing to execute: the plan did not pass the validator")
    if stored.get("records_position") != dash.records_position():
        raise ApiError(
            409, "the cell changed since this preview (another run ended); preview again"
        )
    claim = conn.keys.preview(preview_id) + ":job"
    if not conn.client.set(claim, "pending", nx=True, ex=PREVIEW_TTL_S):
        done = conn.client.get(claim)
        raise ApiError(409, f"preview {preview_id} was already executed (job {done})")
    if stored.get("answers_job"):  # the answer to a held job goes to that job
        conn.client.set(claim, stored["answers_job"], ex=PREVIEW_TTL_S)
        return asking.execute_answer(dash, stored)
    instruction = stored.get("instruction") or "(hand-written plan)"
    job_id = client.submit_planned(conn, instruction, result, client="dashboard")
    conn.client.set(claim, job_id, ex=PREVIEW_TTL_S)
    return {"job": job_id}


def add_routes(app: FastAPI, dash: Dashboard) -> None:
    """``POST /api/execute``, ``POST /api/stop`` and ``GET /api/jobs/<id>``."""
    conn = dash.conn

    @app.post("/api/execute")
    async def execute_route(request: Request) -> JSON:
        body = parse_body(await read_body(request))
        return await threaded(lambda b: execute(dash, b), body)

    @app.post("/api/stop")
    async def stop(request: Request) -> JSON:
        body = parse_body(await read_body(request) or b"{}")
        job = body.get("job")
        if job is not None:
            check_id(job)
        return {"job": client.request_stop(conn, job)}

    @app.get("/api/jobs/{job_id}")
    def job(job_id: str) -> JSON:
        found = client.job(conn, check_id(job_id))
        if not found:
            raise ApiError(404, f"no job {job_id}")
        return found
