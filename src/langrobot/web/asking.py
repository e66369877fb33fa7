"""The dashboard's questions: a refusal's choices as buttons, each with its predicted result.

A previewed instruction whose refusal carries a question (docs/asking.md), or a job held
on its question by the planner service (a ``langrobot submit`` from a script, docs/redis.md
"Questions"), is shown as a preview with its choices. Each choice is planned here, through
the validator, and stored as a preview of its own, so the page shows its predicted final
state and picture beside it. A click (``POST /api/answer``) plans that choice again on
the cell as it is now and shows it as the preview; Execute then queues it, or, for a
held job, answers the job over Redis (the first answer wins; the planner service plans
the answer again in queue order).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from fastapi import FastAPI, Request

from langrobot.bus import client, questions
from langrobot.bus import messages as m
from langrobot.planning.choosing import choice_problem, plan_choice
from langrobot.runtime import JSON, PlanResult, Question
from langrobot.web.inputs import ApiError, check_id, parse_body, read_body, threaded

if TYPE_CHECKING:
    from langrobot.web.dashboard import Dashboard

WAITING_SHOWN = 20
"""Most held jobs ``/api/questions`` lists (the oldest first)."""


def planner_name(dash: Dashboard, wanted: Any) -> str:
    """``wanted`` when this dashboard has that planner, else its default one."""
    names = list(dash.settings.planners)
    return wanted if isinstance(wanted, str) and wanted in names else names[0]


def question_payload(
    dash: Dashboard,
    result: PlanResult,
    instruction: str | None,
    position: str,
    planner: str | None,
    job: str | None = None,
) -> JSON | None:
    """The question ``result`` carries, each choice planned and stored as a preview
    (``preview``: its id, for the picture; ``predicted_final``; ``ok``); None when it
    carries none or is itself an answer."""
    question = result.question
    if question is None or "asked" in result.planning:
        return None
    name = planner_name(dash, planner)
    scene_map = dash.scene_map()
    history = client.history(dash.conn)
    choices = []
    with dash.borrowed_planner(name) as borrowed:
        for n, choice in enumerate(question.choices, start=1):
            planned = plan_choice(borrowed, dash.settings.scene, question, n, scene_map, history)
            validation = planned.validation or {}
            ok = not planned.refused and bool(validation.get("ok"))
            choices.append(
                {
                    "n": n,
                    "label": choice.label,
                    "effect": list(choice.effect),
                    "instruction": choice.instruction,
                    "ok": ok,
                    "preview": dash.store(planned, instruction, position, planner=name),
                    "predicted_final": validation.get("predicted_final") if ok else None,
                    "refusal": planned.plan.get("warning"),
                }
            )
    return {"kind": question.kind.value, "text": question.text, "job": job, "choices": choices}


def answer(dash: Dashboard, body: JSON) -> JSON:
    """``POST /api/answer {preview, choice}``: choice N of the question previewed as
    ``preview``, planned again and shown as a preview (Execute runs it)."""
    preview_id = check_id(body.get("preview"), "preview")
    stored = m.loads(dash.conn.client.get(dash.conn.keys.preview(preview_id)))
    if not isinstance(stored, dict):
        raise ApiError(404, f"preview {preview_id} is unknown or expired; preview again")
    question = m.result_from_json(stored["result"]).question
    if question is None:
        raise ApiError(422, f"preview {preview_id} asks no question")
    n = body.get("choice")
    if not isinstance(n, int) or isinstance(n, bool):
        raise ApiError(422, "'choice' must be a choice's number")
    problem = choice_problem(question, n)
    if problem is not None:
        raise ApiError(422, problem)
    job = stored.get("question_job")
    if job is not None and questions.waiting(dash.conn, job) is None:
        raise ApiError(409, f"job {job} waits for no answer any more (answered elsewhere?)")
    name = planner_name(dash, stored.get("planner"))
    position = dash.records_position()
    with dash.borrowed_planner(name) as planner:
        planned = plan_choice(
            planner,
            dash.settings.scene,
            question,
            n,
            dash.scene_map(),
            client.history(dash.conn),
        )
    return dash.show(planned, stored.get("instruction"), position, planner=name, answers_job=job)


def waiting(dash: Dashboard) -> list[JSON]:
    """``GET /api/questions``: the jobs that wait for an answer (submitted by a script)."""
    out = []
    for job in dash.conn.client.zrange(dash.conn.keys.asking, 0, WAITING_SHOWN - 1):
        held = questions.waiting(dash.conn, job)
        if held is None:
            continue
        question = Question.from_dict(held["question"])
        out.append(
            {
                "job": job,
                "instruction": held.get("instruction"),
                "text": question.text,
                "choices": len(question.choices),
            }
        )
    return out


def show_waiting(dash: Dashboard, body: JSON) -> JSON:
    """``POST /api/questions/show {job}``: a held job's refusal and question as a
    preview with its choices (answering it then answers the job)."""
    job = check_id(body.get("job"))
    held = questions.waiting(dash.conn, job)
    if held is None:
        raise ApiError(404, f"job {job} waits for no answer")
    result = m.result_from_json(held.get("result") or {})
    return dash.show(
        result,
        held.get("instruction"),
        dash.records_position(),
        planner=held.get("planner"),
        question_job=job,
    )


def execute_answer(dash: Dashboard, stored: JSON) -> JSON:
    """Execute of a preview that answers a held job: the answer goes to the job over
    Redis (the first answer wins); the planner service plans it again and queues it."""
    job = stored["answers_job"]
    asked = (stored["result"].get("planning") or {}).get("asked") or {}
    try:
        questions.answer(dash.conn, job, int(asked.get("answer", 0)), client="dashboard")
    except questions.AnswerRefused as exc:
        raise ApiError(409, str(exc)) from None
    return {"job": job}


def add_routes(app: FastAPI, dash: Dashboard) -> None:
    """The question routes of the dashboard."""

    @app.post("/api/answer")
    async def answer_route(request: Request) -> JSON:
        body = parse_body(await read_body(request))
        return await threaded(lambda b: answer(dash, b), body)

    @app.get("/api/questions")
    def waiting_route() -> list[JSON]:
        return waiting(dash)

    @app.post("/api/questions/show")
    async def show_route(request: Request) -> JSON:
        body = parse_body(await read_body(request))
        return await threaded(lambda b: show_waiting(dash, b), body)
