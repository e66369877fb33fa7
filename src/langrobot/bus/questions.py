"""A planner's question on a job: held until someone answers; the first answer wins.

A job submitted with ``ask`` (``langrobot submit``) whose plan is a refusal carrying a
question (docs/asking.md) is not sent to the executor. The planner service *holds* it:
``P question:<id>`` keeps the question with the refusal, the job's status becomes
``needs_answer`` (and the job joins ``P asking``), and waiting clients are woken (``P reply:<id>``, ``P notify``). Any
client may then answer (:func:`answer`): one Lua script checks that the job still waits,
sets ``P answer:<id>`` only if no answer is set yet (``SET NX``) and queues an ``answer``
entry on the instructions stream, all at once; a second answer is refused with the one
that won. The planner service plans the answer in queue order
(:func:`langrobot.planning.choosing.plan_choice`) and publishes that plan under the
same job id. Keys and messages: docs/redis.md "Questions".
"""

from __future__ import annotations

import time
import uuid
from typing import Any

from langrobot.bus import messages as m
from langrobot.bus.connection import Connection
from langrobot.bus.keys import Keys
from langrobot.bus.service import JOB_TTL_S, REPLY_TTL_S, ensure_groups
from langrobot.errors import BusError
from langrobot.planning.choosing import choice_problem
from langrobot.plans.limits import InputLimitError, check_instruction
from langrobot.runtime import JSON, PlanResult, Question


class AnswerRefused(BusError):
    """The answer was not taken: no such question, already answered, or not a choice."""


_ANSWER_LUA = """
local won = redis.call('GET', KEYS[2])
if won then return {'answered', won} end
local status = redis.call('HGET', KEYS[1], 'status')
if status ~= 'needs_answer' then return {'status', status or ''} end
if not redis.call('SET', KEYS[2], ARGV[1], 'NX', 'EX', ARGV[3]) then
  return {'answered', redis.call('GET', KEYS[2])}
end
redis.call('HSET', KEYS[1], 'status', 'queued', 'answered_at', ARGV[4])
redis.call('ZREM', KEYS[4], ARGV[2])
redis.call('XADD', KEYS[3], '*', 'id', ARGV[2], 'kind', 'answer', 'answer', ARGV[1])
return {'ok', ''}
"""
"""KEYS: job hash, answer key, instructions stream, the waiting jobs; ARGV: answer JSON,
job id, TTL, time."""


def hold(
    pipe: Any,
    keys: Keys,
    job_id: str,
    instruction: str,
    result: PlanResult,
    planner: str | None,
) -> None:
    """Queue on ``pipe`` (a transaction) what holds job ``job_id`` on its question:
    ``P question:<id>``, the job's status, the waiting client's wake-up, the notice."""
    question = result.question
    assert question is not None
    data = {
        "id": job_id,
        "instruction": instruction,
        "question": question.to_dict(),
        "result": m.result_to_json(result),
        "planner": planner,
        "asked_at": round(time.time(), 6),
    }
    pipe.set(keys.question(job_id), m.dumps(data), ex=JOB_TTL_S)
    pipe.hset(
        keys.job(job_id),
        mapping={"status": m.JobStatus.NEEDS_ANSWER.value, "asked_at": f"{time.time():.6f}"},
    )
    pipe.zadd(keys.asking, {job_id: time.time()})
    pipe.rpush(keys.reply(job_id), m.JobStatus.NEEDS_ANSWER.value)
    pipe.expire(keys.reply(job_id), REPLY_TTL_S)
    pipe.publish(keys.notify, m.dumps({"type": "question", "id": job_id}))


def held(conn: Connection, job_id: str) -> JSON | None:
    """The question job ``job_id`` was held on (``{id, instruction, question, result,
    planner, asked_at}``), or None; it stays readable after the answer."""
    return m.loads(conn.client.get(conn.keys.question(job_id)))


def waiting(conn: Connection, job_id: str) -> JSON | None:
    """:func:`held`, while the job still waits for its answer; else None."""
    status = conn.client.hget(conn.keys.job(job_id), "status")
    return held(conn, job_id) if status == m.JobStatus.NEEDS_ANSWER.value else None


def answered(conn: Connection, job_id: str) -> JSON | None:
    """The answer that won (``{answer, client, token, at}``), or None."""
    return m.loads(conn.client.get(conn.keys.answer(job_id)))


def pending_record(data: JSON) -> JSON:
    """What ``submit`` prints for a job that waits for its answer: its id, status
    ``needs_answer``, the instruction, the question and the planner's refusal."""
    result = data.get("result") or {}
    return {
        "id": data["id"],
        "status": m.JobStatus.NEEDS_ANSWER.value,
        "instruction": data.get("instruction"),
        "question": data["question"],
        "plan": result.get("plan"),
        "planner": result.get("planner"),
        "planning": result.get("planning"),
    }


def answer(conn: Connection, job_id: str, reply: int | str, *, client: str | None = None) -> JSON:
    """Answer job ``job_id``'s question with choice ``reply`` (from 1) or a typed
    instruction; returns the answer stored. Raises :class:`AnswerRefused` when the job
    waits for no answer, another answer won, or ``reply`` is not one of the choices
    (the message lists the valid ones)."""
    data = held(conn, job_id)
    if data is None:
        status = conn.client.hget(conn.keys.job(job_id), "status")
        if status is None:
            raise AnswerRefused(f"there is no job {job_id!r} under prefix {conn.prefix!r}")
        raise AnswerRefused(f"job {job_id} asked no question (its status is {status!r})")
    question = Question.from_dict(data["question"])
    if isinstance(reply, int):
        problem = choice_problem(question, reply)
        if problem is not None:
            raise AnswerRefused(f"job {job_id}: {problem}")
    else:
        try:
            reply = check_instruction(reply.strip())
        except InputLimitError as exc:
            raise AnswerRefused(f"job {job_id}: the typed answer is refused: {exc}") from None
        if not reply:
            raise AnswerRefused(f"job {job_id}: the answer is empty")
    given = {
        "answer": reply,
        "client": client or "",
        "token": uuid.uuid4().hex,
        "at": round(time.time(), 6),
    }
    ensure_groups(conn)
    k = conn.keys
    outcome, detail = conn.client.eval(
        _ANSWER_LUA,
        4,
        k.job(job_id),
        k.answer(job_id),
        k.instructions,
        k.asking,
        m.dumps(given),
        job_id,
        JOB_TTL_S,
        f"{time.time():.6f}",
    )
    if outcome == "ok":
        return given
    if outcome == "answered":
        won = m.loads(detail) or {}
        by = f" by {won['client']}" if won.get("client") else ""
        raise AnswerRefused(
            f"job {job_id} was already answered{by}: {_said(question, won.get('answer'))} "
            "(the first answer wins)"
        )
    raise AnswerRefused(f"job {job_id} waits for no answer (its status is {detail!r})")


def _said(question: Question, reply: Any) -> str:
    if isinstance(reply, int) and 1 <= reply <= len(question.choices):
        return f"choice {reply} ({question.choices[reply - 1].label})"
    return repr(reply)
