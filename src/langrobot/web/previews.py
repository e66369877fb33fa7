"""The dashboard's previews: an instruction planned (or a hand-written plan checked)
before anything moves, and the picture of its predicted result.

``POST /api/preview`` plans an instruction in this process with the chosen planner (or
checks a hand-written plan), on the scene map and move history the executor published,
and stores the result as a preview (``Dashboard.store``, ``P preview:<id>`` for an
hour); ``web/running.py`` executes it. ``GET /api/preview/<id>/picture`` renders the
cell as the plan leaves it (``web/picture.py``).
"""

from __future__ import annotations

import logging
import time
from typing import TYPE_CHECKING

from fastapi import FastAPI, Request
from fastapi.responses import Response

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.errors import PlanningError
from langrobot.plans.validator import validate_plan
from langrobot.runtime import JSON, InstructionPlanner, PlanResult
from langrobot.web.inputs import (
    MAX_PLAN_BYTES,
    ApiError,
    check_id,
    checked_instruction,
    parse_body,
    read_body,
    threaded,
)
from langrobot.web.picture import NoPicture, predicted_png

if TYPE_CHECKING:
    from langrobot.web.dashboard import Dashboard

log = logging.getLogger(__name__)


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


def preview(dash: Dashboard, body: JSON) -> JSON:
    """``POST /api/preview {instruction, planner}`` or ``{plan, instruction}``: the
    result, stored and described (``Dashboard.show``)."""
    position = dash.records_position()
    name: str | None = None
    if "plan" in body:
        result, instruction = manual(dash, body)
    else:
        instruction = checked_instruction(body.get("instruction"))
        name = body.get("planner") or next(iter(dash.settings.planners))
        if not isinstance(name, str):
            raise ApiError(422, "'planner' must be a string")
        with dash.borrowed_planner(name) as planner:
            result = plan_safely(planner, instruction, dash.scene_map(), client.history(dash.conn))
    return dash.show(result, instruction, position, planner=name)


def manual(dash: Dashboard, body: JSON) -> tuple[PlanResult, str | None]:
    """A hand-written plan (a JSON object or its text) checked on the cell as it is."""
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
    validation = validate_plan(plan, dash.state())
    if not validation.ok and validation.predicted is None:  # not even a well-formed plan
        raise ApiError(422, f"malformed plan: {validation.message}")
    result = PlanResult.of(plan, planner="manual", attempts=0, validation=validation.to_dict())
    return result, instruction


def add_routes(app: FastAPI, dash: Dashboard) -> None:
    """``POST /api/preview`` and ``GET /api/preview/<id>/picture``."""
    conn, settings = dash.conn, dash.settings

    @app.post("/api/preview")
    async def preview_route(request: Request) -> JSON:
        body = parse_body(await read_body(request))
        return await threaded(lambda b: preview(dash, b), body)

    @app.get("/api/preview/{preview_id}/picture")
    def preview_picture(preview_id: str) -> Response:
        stored = dash.stored(check_id(preview_id, "preview"))
        if not stored:
            raise ApiError(404, f"preview {preview_id} is unknown or expired; preview again")
        result = m.result_from_json(stored["result"])
        try:
            png = predicted_png(settings.scene, client.scene_map(conn), result.plan)
        except NoPicture as exc:
            raise ApiError(404, str(exc)) from None
        return Response(png, media_type="image/png", headers={"Cache-Control": "no-store"})
